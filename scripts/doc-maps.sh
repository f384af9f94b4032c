#!/usr/bin/env bash
# The stability maps of docs/analysis.md ("Four questions the companion
# leaves open") and the README, made again from the scenarios: each map's
# map.png is copied to docs/images/map-<name>.png. Usage:
#   scripts/doc-maps.sh [BIN_DIR]   (default build/release/bin)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/bin}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

map() {  # NAME SCENARIO ARGS...
  local name="$1" scenario="$2"
  shift 2
  "$bin/barsim" map "$scenario" "$@" --out "$out/$name" --quiet
  cp "$out/$name/map.png" "docs/images/map-$name.png"
  echo "doc-maps: docs/images/map-$name.png"
}

map pitch-integral scenarios/experiment.toml --x pitch_deg=-85:85:69 --y control.ki_z=0.05:12:60
map pitch-force scenarios/experiment.toml --x pitch_deg=-80:80:65 --y normal_force_ratio=-1.5:3:61
map pitch-force-ideal scenarios/symmetric-ideal.toml --x pitch_deg=-80:80:65 --y normal_force_ratio=-1.5:3:61
map cables scenarios/experiment.toml --x 'world.vehicle[1].cable_length=0.5:2.5:81' \
  --y 'world.vehicle[2].cable_length=0.5:2.5:81' --mark "1.2,1.45,the swapped pairing (each vehicle on the other's cable)"
map attitude-integral scenarios/experiment.toml --x control.k_r=0.2:6:59 --y control.ki_z=0.05:10:60
map attitude-integral-symmetric scenarios/symmetric.toml --x control.k_r=0.2:4:39 --y control.ki_z=0.05:6:60
