#!/usr/bin/env bash
# Checks the formatting and the layering of core/, builds everything with
# warnings as errors and runs every test (unit and integration) in
# parallel, then builds the programs and unit tests with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the unit tests and a lockstep run of the
# five processes under them. This is what .ci/run calls.
# The tests run in a network namespace of their own
# (scripts/private-network.sh), so nothing else on the machine can share
# their DDS domains; the container test runs outside it, since building its
# image fetches Debian's packages, on the project's network or on domains no
# other test uses.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh test
bash scripts/check-format.sh
python3 scripts/check-layers.py
cmake --preset ci > /dev/null
cmake --build --preset ci
bash scripts/private-network.sh ctest --preset ci -j "$(nproc)" -LE container
ctest --preset ci -L container
# The sanitizer build: no benchmarks, no container test (ctest -L).
cmake --preset debug > /dev/null
cmake --build --preset debug
bash scripts/private-network.sh ctest --preset debug -j "$(nproc)" -L "unit|sanitizer"
