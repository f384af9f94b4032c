# barsim campaign on a Dask cluster of containers (docs/deployment.md,
# "Campaigns on a Dask cluster"): a Dask scheduler, N workers of one thread
# each, and a one-shot `campaign` service that prepares the campaign
# directory, has the workers compute its samples and merges them. From the
# repository root, with the campaign file and its scenario in campaigns/:
#
#   mkdir -p campaigns && cp my-campaign.toml my-scenario.toml campaigns/ && chmod a+rwx campaigns
#   BARSIM_CAMPAIGN=my-campaign.toml docker-compose -f docker/docker-compose.dask.yml up --build \
#       --scale worker=4 --exit-code-from campaign
#
# The exit status is barsim campaign's (0 when every sample is in
# campaigns/out/campaign.csv); the scheduler and the workers stop with it.
# Settings, from the environment or a .env file beside this file:
#   BARSIM_CAMPAIGN_DIR      the host directory mounted at /campaigns (../campaigns);
#                            the campaign service runs as uid 10001 and writes out/ there
#   BARSIM_CAMPAIGN          the campaign file in it (campaign.toml)
#   BARSIM_CAMPAIGN_OPTIONS  more options of barsim campaign, e.g. --resume
#   BARSIM_DASK_IMAGE        the image tag (barsim-dask:latest): docker/Dockerfile
#                            with BARSIM_DASK=1, barsim's image and Debian's Dask
# Only the campaign service reads and writes the directory: a task carries
# the texts of campaign.toml and scenario.toml to its worker and returns its
# rows, so workers on other machines (`dask worker tcp://HOST:8786` with this
# image, the port published) need no shared file system.

x-barsim-dask: &barsim-dask
  image: ${BARSIM_DASK_IMAGE:-barsim-dask:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:
      BARSIM_DASK: "1"
  restart: "no"
  stop_grace_period: 15s

services:
  scheduler:
    <<: *barsim-dask
    command: dask scheduler --host 0.0.0.0 --port 8786 --no-dashboard

  worker:
    <<: *barsim-dask
    command: dask worker tcp://scheduler:8786 --nthreads 1 --nworkers 1 --no-dashboard
    depends_on: [scheduler]

  campaign:
    <<: *barsim-dask
    command: barsim campaign /campaigns/${BARSIM_CAMPAIGN:-campaign.toml} --out /campaigns/out
             --dask tcp://scheduler:8786 --no-plots ${BARSIM_CAMPAIGN_OPTIONS:-}
    volumes:
      - ${BARSIM_CAMPAIGN_DIR:-../campaigns}:/campaigns
    depends_on: [scheduler, worker]
