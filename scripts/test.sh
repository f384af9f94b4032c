#!/usr/bin/env bash
# Checks the formatting and the layering of core/, builds everything with
# warnings as errors and runs every test (unit and integration) in
# parallel, then builds the programs and unit tests with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the unit tests and a lockstep run of the
# five processes under them. This is what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh test
bash scripts/check-format.sh
python3 scripts/check-layers.py
cmake --preset ci > /dev/null
cmake --build --preset ci
ctest --preset ci -j "$(nproc)"
# The sanitizer build: no benchmarks, no container test (ctest -L).
cmake --preset debug > /dev/null
cmake --build --preset debug
ctest --preset debug -j "$(nproc)" -L "unit|sanitizer"
