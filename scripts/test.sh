#!/usr/bin/env bash
# Checks the formatting and the layering of core/, builds everything with
# warnings as errors and runs every test (unit and integration) in
# parallel, then builds the programs and unit tests with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the unit tests and a lockstep run of the
# five processes under them. This is what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh test
# A compiler cache shared by every clone on the machine (ccache, in
# ~/.cache/ccache unless CCACHE_DIR says otherwise): paths are taken relative
# to the clone, so a fresh clone compiles only what changed since the last
# run. Set CMAKE_CXX_COMPILER_LAUNCHER to something else (or empty) to opt out.
export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER-ccache}"
export CMAKE_C_COMPILER_LAUNCHER="${CMAKE_C_COMPILER_LAUNCHER-ccache}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
bash scripts/check-format.sh
python3 scripts/check-layers.py
cmake --preset ci > /dev/null
cmake --build --preset ci
# One job more than there are cores: the integration tests spend most of
# their time waiting on leases, timeouts and stopped processes (at -j2 on two
# cores they kept 0.8 of them busy), each test file in its own network
# namespace, each test on its own DDS domain.
ctest --preset ci -j "$(($(nproc) + 1))"
# The sanitizer build: no benchmarks, no container test (ctest -L).
cmake --preset debug > /dev/null
cmake --build --preset debug
ctest --preset debug -j "$(nproc)" -L "unit|sanitizer"
