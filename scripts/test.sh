#!/usr/bin/env bash
# Builds everything with warnings as errors and runs every test (unit and
# integration), in parallel. This is what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh test
cmake --preset ci > /dev/null
cmake --build --preset ci
ctest --preset ci -j "$(nproc)"
