# Override for one machine on shared memory (docs/docker.md, "Shared
# memory"): every service on Fast DDS with the project's shm configuration
# (config/fastdds-shm.xml: Fast DDS's shared-memory transport and data
# sharing, UDP on 127.0.0.1 beside them), on the host network as with
# docker-compose.host.yml, and in the host's IPC namespace, so that the
# containers share one /dev/shm:
#
#   docker-compose -f docker/docker-compose.yml -f docker/docker-compose.shm.yml up --build --exit-code-from supervisor
#
# The containers must share both: /dev/shm for the segments, and the host's
# addresses, from which Fast DDS tells which participants are on one host
# (to others it sends over UDP). They share the host's PID namespace too, so
# that a process sees which others still map a killed one's port before it
# takes a port number of its own (docs/runtime.md, "Shared memory"). BARSIM_DDS=cyclone in one service's
# environment puts it on Cyclone over the loopback's UDP (config/cyclonedds-shm.xml),
# as in a mixed barsim run. As on the host network, runs that share a machine
# share the domain unless given their own BARSIM_DOMAIN or BARSIM_RUN_ID.
x-shm: &shm
  network_mode: host
  ipc: host
  pid: host
  environment:
    BARSIM_DDS: ${BARSIM_DDS:-fastdds}
    BARSIM_DDS_CONFIG: shm
  build:
    context: ..
    dockerfile: docker/Dockerfile
    network: host

services:
  recorder: *shm
  agent1: *shm
  agent2: *shm
  plant: *shm
  supervisor: *shm
