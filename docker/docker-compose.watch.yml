# Override: the recorder writes the run directory to a directory of the host
# (a bind mount) instead of the volume, so that `barsim watch` on the host
# follows the run while it is written (docs/animation.md), and the run
# directory stays on the host afterwards.
#
#   mkdir -p runs/compose && chmod a+rwx runs/compose    # the recorder runs as uid 10001
#   BARSIM_CLOCK=realtime docker compose -f docker/docker-compose.yml -f docker/docker-compose.watch.yml up --exit-code-from supervisor &
#   barsim watch runs/compose
#
# BARSIM_RUN_DIR chooses another host directory (relative to docker/).
services:
  recorder:
    volumes:
      - ${BARSIM_RUN_DIR:-../runs/compose}:/var/lib/barsim/run
