# barsim's container image: a build stage with the toolchain, and a slim
# runtime stage with the programs and the shared libraries they load, run as
# an unprivileged user. Build from the repository root:
#   docker build -f docker/Dockerfile -t barsim:latest .
# docker/docker-compose.yml builds it the same way; docs/docker.md explains.
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
# On every image of both stages, so that old generations can be told apart
# and pruned (tests/integration/container_engine.py).
LABEL io.barsim.stage="build"
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh compile && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_INSTALL_PREFIX=/opt/barsim \
          -DBARSIM_BUILD_TESTS=OFF -DBARSIM_BUILD_BENCHMARKS=OFF \
 && cmake --build /build \
 && cmake --install /build --strip

FROM ${BASE_IMAGE} AS runtime
LABEL io.barsim.stage="runtime"
# BARSIM_DASK=1 adds Debian's Dask (dask-scheduler, dask-worker) for
# barsim campaign --dask (docker/docker-compose.dask.yml builds it so).
ARG BARSIM_DASK=
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh runtime && if [ -n "$BARSIM_DASK" ]; then bash /tmp/install-deps.sh dask; fi \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
# The run directory is a volume in docker-compose.yml; made here so that a
# new volume takes its owner from the image.
RUN groupadd --system --gid 10001 barsim \
 && useradd --system --uid 10001 --gid barsim --home-dir /var/lib/barsim --create-home --shell /usr/sbin/nologin barsim \
 && install -d -o barsim -g barsim /var/lib/barsim/run
COPY --from=build /opt/barsim /opt/barsim
# The programs find their DDS configurations (loopback, shm, compose) in /opt/barsim/share/barsim/config.
ENV PATH=/opt/barsim/bin:${PATH}
LABEL org.opencontainers.image.title="barsim" \
      org.opencontainers.image.description="Distributed simulator of a bar carried by two UAVs (plant, agents, supervisor, recorder over Cyclone DDS or Fast DDS)"
USER barsim
WORKDIR /var/lib/barsim
CMD ["barsim", "--help"]
