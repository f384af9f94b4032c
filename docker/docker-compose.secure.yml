# DDS Security for the compose project (docs/security.md): every service
# gets the two CAs' certificates, the governance, and its own role's
# identity and permissions only, and runs with BARSIM_SECURITY. Make the
# identities first, then add this file:
#
#   barsim security init docker/security
#   sudo chown 10001 docker/security/*/key.pem   (the image's user reads its key)
#   docker-compose -f docker/docker-compose.yml -f docker/docker-compose.secure.yml up --build --exit-code-from supervisor
#
# BARSIM_SECURITY_DIR: where `barsim security init` wrote (./security, beside
# this file). The CAs' keys (its ca/) are not mounted anywhere. Security runs
# on Cyclone DDS only: leave BARSIM_DDS at cyclone.

services:
  recorder:
    environment:
      BARSIM_SECURITY: /etc/barsim/security
    volumes:
      - ${BARSIM_SECURITY_DIR:-./security}/identity_ca.pem:/etc/barsim/security/identity_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/permissions_ca.pem:/etc/barsim/security/permissions_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/governance.p7s:/etc/barsim/security/governance.p7s:ro
      - ${BARSIM_SECURITY_DIR:-./security}/recorder:/etc/barsim/security/recorder:ro
  agent1:
    environment:
      BARSIM_SECURITY: /etc/barsim/security
    volumes:
      - ${BARSIM_SECURITY_DIR:-./security}/identity_ca.pem:/etc/barsim/security/identity_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/permissions_ca.pem:/etc/barsim/security/permissions_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/governance.p7s:/etc/barsim/security/governance.p7s:ro
      - ${BARSIM_SECURITY_DIR:-./security}/agent1:/etc/barsim/security/agent1:ro
  agent2:
    environment:
      BARSIM_SECURITY: /etc/barsim/security
    volumes:
      - ${BARSIM_SECURITY_DIR:-./security}/identity_ca.pem:/etc/barsim/security/identity_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/permissions_ca.pem:/etc/barsim/security/permissions_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/governance.p7s:/etc/barsim/security/governance.p7s:ro
      - ${BARSIM_SECURITY_DIR:-./security}/agent2:/etc/barsim/security/agent2:ro
  plant:
    environment:
      BARSIM_SECURITY: /etc/barsim/security
    volumes:
      - ${BARSIM_SECURITY_DIR:-./security}/identity_ca.pem:/etc/barsim/security/identity_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/permissions_ca.pem:/etc/barsim/security/permissions_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/governance.p7s:/etc/barsim/security/governance.p7s:ro
      - ${BARSIM_SECURITY_DIR:-./security}/plant:/etc/barsim/security/plant:ro
  supervisor:
    environment:
      BARSIM_SECURITY: /etc/barsim/security
    volumes:
      - ${BARSIM_SECURITY_DIR:-./security}/identity_ca.pem:/etc/barsim/security/identity_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/permissions_ca.pem:/etc/barsim/security/permissions_ca.pem:ro
      - ${BARSIM_SECURITY_DIR:-./security}/governance.p7s:/etc/barsim/security/governance.p7s:ro
      - ${BARSIM_SECURITY_DIR:-./security}/supervisor:/etc/barsim/security/supervisor:ro
