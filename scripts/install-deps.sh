#!/usr/bin/env bash
# Installs the Debian packages barsim needs, only those missing. Idempotent.
# Usage: scripts/install-deps.sh [compile|build|test|runtime|dask]
#   compile  the toolchain and libraries that build the programs (docker/Dockerfile's build stage)
#   build    compile + Python, matplotlib, ffmpeg and Tk for the figures and the animation (scripts/main.sh)
#   test     build + GoogleTest, Google Benchmark, clang-format, Xvfb, the container tools and Dask (scripts/test.sh)
#   runtime  the shared libraries the programs load (docker/Dockerfile's runtime stage)
#   dask     Dask, for barsim campaign --dask (docker/Dockerfile's runtime stage with BARSIM_DASK=1)
set -euo pipefail

# Both middlewares are built into every program: Cyclone DDS and Fast DDS
# (whose types fastddsgen generates from idl/barsim.idl in the build;
# tinyxml2 reads its configuration's initial peers, runtime/transport/fastdds/peer_names.cpp);
# OpenSSL checks DDS Security's files and `barsim security init` makes them
# with the openssl command (runtime/transport/security.cpp, docs/security.md);
# barsim export --mcap compresses its chunks with zstd and checks them with
# zlib's crc32 (tools/mcap/mcap_writer.cpp, docs/tools.md).
compile_packages=(cmake ninja-build g++ pkg-config libeigen3-dev librandom123-dev libboost-dev libfmt-dev nlohmann-json3-dev
                  libtomlplusplus-dev libcli11-dev cyclonedds-dev cyclonedds-tools
                  libfastrtps-dev libfastcdr-dev fastddsgen libtinyxml2-dev libssl-dev openssl
                  libzstd-dev zlib1g-dev)
# barsim plot draws with matplotlib; barsim animate encodes with ffmpeg;
# barsim watch opens a Tk window (its test runs it under Xvfb).
figure_packages=(python3 python3-matplotlib ffmpeg python3-tk)
# ip and iptables: the tests' own network namespace (scripts/private-network.sh)
# and test_hosts' hosts with their packet loss; ccache: scripts/test.sh's
# compiler cache, shared by every clone; iceoryx: its RouDi daemon
# (iox-roudi), for bench/dds_benchmark.py --iceoryx (ddsperf on Cyclone's
# shared memory; no test needs it).
test_packages=(libgtest-dev libgmock-dev libbenchmark-dev clang-format xvfb iproute2 iptables ccache iceoryx)
# The container test (tests/integration/test_compose.py): podman serves the
# Docker API that the docker CLI and docker-compose talk to, dnsname resolves
# service names on its networks (as Docker's DNS does), debootstrap makes the
# base image.
container_packages=(podman runc golang-github-containernetworking-plugin-dnsname docker-compose debootstrap)
# barsim campaign --dask: Debian's Dask, its dask-scheduler and dask-worker
# and the client of tools/campaign/barsim_campaign_dask.py (test_campaign_dask
# starts a cluster on the loopback).
dask_packages=(python3-distributed)
runtime_packages=(libddsc0debian libfastrtps2.9 libfastcdr1 libtinyxml2-9 libfmt9 libtomlplusplus3 libssl3 openssl
                  libzstd1 zlib1g)

case "${1:-build}" in
  compile) wanted=("${compile_packages[@]}") ;;
  build) wanted=("${compile_packages[@]}" "${figure_packages[@]}") ;;
  test | all) wanted=("${compile_packages[@]}" "${figure_packages[@]}" "${test_packages[@]}" "${container_packages[@]}"
            "${dask_packages[@]}")
    # Any docker CLI will do (Docker's own, or Debian's docker.io).
    command -v docker > /dev/null || wanted+=(docker.io)
    # test_mcap reads the MCAP files with npm's readers (tests/mcap_reader):
    # any node with its npm will do (Debian's, or NodeSource's, which bundles
    # npm; Debian's npm package conflicts with that one).
    command -v node > /dev/null || wanted+=(nodejs)
    command -v npm > /dev/null || wanted+=(npm) ;;
  runtime) wanted=("${runtime_packages[@]}") ;;
  dask) wanted=("${dask_packages[@]}") ;;
  *) echo "usage: $0 [compile|build|test|runtime|dask]" >&2; exit 2 ;;
esac

missing=()
for package in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# A fresh container image has no package lists at all.
compgen -G "/var/lib/apt/lists/*_Packages" > /dev/null || "${sudo[@]}" apt-get update
if ! "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
  "${sudo[@]}" apt-get update
  "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
