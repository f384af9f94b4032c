# Override for machines where the project's network is not wanted or not
# available (this project's CI, podman without a bridge): every service on the
# host network with the project's loopback DDS configuration of its
# middleware (127.0.0.1 only, no multicast), and the image built with host
# networking for apt.
#
#   docker-compose -f docker/docker-compose.yml -f docker/docker-compose.host.yml up --exit-code-from supervisor
#
# On the host network, runs that share a machine share the domain unless given
# their own BARSIM_DOMAIN; they stay apart either way, but processes without a
# BARSIM_RUN_ID refuse to guess which of two runs to join.
x-host: &host
  network_mode: host
  environment:
    BARSIM_DDS_CONFIG: loopback
  build:
    context: ..
    dockerfile: docker/Dockerfile
    network: host

services:
  recorder: *host
  agent1: *host
  agent2: *host
  plant: *host
  supervisor: *host
