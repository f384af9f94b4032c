# barsim as a docker-compose project: one service per process of a run, on
# the project's network, discovering each other by service name
# (config/cyclonedds-compose.xml). From the repository root:
#
#   docker-compose -f docker/docker-compose.yml up --build --exit-code-from supervisor
#
# The exit status is the supervisor's: 0 when the run completed, 1 when it
# failed or stopped (docs/docker.md has the others). The run directory
# (trajectory.csv, events.csv, summary.json) is written to the volume `run`.
# Settings, from the environment or a .env file beside this file:
#   BARSIM_SCENARIO  the scenario file on the host (../scenarios/experiment.toml)
#   BARSIM_DOMAIN    DDS domain id (0)
#   BARSIM_CLOCK     lockstep or realtime (lockstep)
#   BARSIM_IMAGE     the image tag (barsim:latest)
#   BARSIM_DDS         the middleware of every service, cyclone or fastdds
#                      (cyclone); set it in one service's environment to mix
#   BARSIM_DDS_CONFIG  the DDS configuration inside the containers: a name,
#                      compose (config/cyclonedds-compose.xml or
#                      config/fastdds-compose.xml, the service's middleware's),
#                      loopback or shm (docker-compose.host.yml,
#                      docker-compose.shm.yml), or a file's path in the image
#   BARSIM_RUN_ID    the run's id (default: the supervisor makes one and the
#                    others join the one run on the domain); give each project
#                    its own when several share a domain (docs/runtime.md)
# Swap a vehicle for a hardware bridge: docs/docker.md.

x-barsim: &barsim
  image: ${BARSIM_IMAGE:-barsim:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  environment:
    BARSIM_DDS: ${BARSIM_DDS:-cyclone}
    BARSIM_DDS_CONFIG: ${BARSIM_DDS_CONFIG:-compose}
    BARSIM_RUN_ID: ${BARSIM_RUN_ID:-}
  volumes:
    - ${BARSIM_SCENARIO:-../scenarios/experiment.toml}:/etc/barsim/scenario.toml:ro
  # Every program ends on its own when the run is over or has failed; the
  # supervisor leaves first (the others wait for it, docs/runtime.md), so
  # `up --exit-code-from supervisor` takes the run's status from it.
  restart: "no"
  stop_grace_period: 15s

services:
  recorder:
    <<: *barsim
    command: barsim-recorder /etc/barsim/scenario.toml --out /var/lib/barsim/run
             --domain ${BARSIM_DOMAIN:-0} --clock ${BARSIM_CLOCK:-lockstep}
    volumes:
      - ${BARSIM_SCENARIO:-../scenarios/experiment.toml}:/etc/barsim/scenario.toml:ro
      - run:/var/lib/barsim/run

  agent1:
    <<: *barsim
    command: barsim-uav-agent /etc/barsim/scenario.toml --vehicle 1
             --domain ${BARSIM_DOMAIN:-0} --clock ${BARSIM_CLOCK:-lockstep}

  agent2:
    <<: *barsim
    command: barsim-uav-agent /etc/barsim/scenario.toml --vehicle 2
             --domain ${BARSIM_DOMAIN:-0} --clock ${BARSIM_CLOCK:-lockstep}

  plant:
    <<: *barsim
    command: barsim-plant /etc/barsim/scenario.toml
             --domain ${BARSIM_DOMAIN:-0} --clock ${BARSIM_CLOCK:-lockstep}
    # Not needed for correctness (any start order works), but the plant's
    # "waiting for ..." lines are shorter this way.
    depends_on: [agent1, agent2, recorder]

  supervisor:
    <<: *barsim
    command: barsim-supervisor /etc/barsim/scenario.toml
             --domain ${BARSIM_DOMAIN:-0} --clock ${BARSIM_CLOCK:-lockstep}
    depends_on: [plant]

volumes:
  run:
