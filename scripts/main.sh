#!/usr/bin/env bash
# The main job: build barsim (Release) and replay the paper's Section VII
# experiment as a multi-process run (plant, two agents, supervisor, recorder
# over DDS on the loopback config), with its figures, its animation and its
# MCAP file.
# Writes the run directory to runs/experiment (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/experiment}"

bash scripts/install-deps.sh build
cmake --preset release -DBARSIM_BUILD_TESTS=OFF -DBARSIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build --preset release

./build/release/bin/barsim analyze scenarios/experiment.toml
echo
./build/release/bin/barsim run scenarios/experiment.toml --out "$out" --mcap  # run.mcap for Foxglove (docs/tools.md)
if command -v ffmpeg > /dev/null; then
  ./build/release/bin/barsim animate "$out"
else
  echo "main: no animation: ffmpeg is missing (scripts/install-deps.sh build installs it)"
fi
echo "main: results in $out (trajectory.csv, summary.json, figures, animation.mp4, run.mcap, logs/)"
