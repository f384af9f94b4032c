#!/usr/bin/env bash
# Installs the MCAP readers of tests/integration/test_mcap.py (package.json,
# pinned by package-lock.json) with npm ci into DIR/node_modules, once: again
# only when package-lock.json changed. ctest runs it before test_mcap, outside
# the tests' network namespace, since npm fetches from its registry. Without
# node it installs nothing and says so (test_mcap then skips).
# Usage: tests/mcap_reader/install.sh DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dir="${1:?usage: $0 DIR}"
if ! command -v node > /dev/null; then
  echo "mcap_reader: node is missing (scripts/install-deps.sh test installs it): test_mcap will skip" >&2
  exit 0
fi
mkdir -p "$dir"
if cmp -s "$here/package-lock.json" "$dir/node_modules/.barsim-package-lock.json"; then
  exit 0
fi
cp "$here/package.json" "$here/package-lock.json" "$dir/"
(cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
cp "$here/package-lock.json" "$dir/node_modules/.barsim-package-lock.json"
echo "mcap_reader: installed $(cd "$dir" && npm ls --depth=0 --parseable | tail -n +2 | xargs -n1 basename | tr '\n' ' ')"
