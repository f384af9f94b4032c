#!/usr/bin/env bash
# Runs a command in a network namespace of its own, whose only interface is
# a loopback 127.0.0.1 of its own: the DDS traffic of what it starts cannot
# meet any other program's on this machine. ctest runs each integration test
# file so (tests/integration/CMakeLists.txt): a test owns its DDS domain id
# within the suite, yet CI runs twice failed when a process saw a second run
# on its test's domain while another file's test ran beside it (a recorder:
# "two runs on domain 128: ... (supervisor 815@vm) and ..."), and another
# copy of the suite or a barsim run elsewhere on the machine would use the
# same domains. The command learns the namespace it was started from in
# BARSIM_OUTER_NETNS (test_isolation starts strangers there).
# Needs root (unshare(CLONE_NEWNET)) and ip; without them the command runs on
# the machine's loopback and this says so.
# Usage: scripts/private-network.sh COMMAND [ARG...]
set -euo pipefail

if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null || ! unshare --net true 2> /dev/null; then
  echo "private-network: cannot make a network namespace here (needs root, unshare and ip):" \
    "$* runs on the machine's loopback, where other DDS programs on its domains would meet it" >&2
  exec "$@"
fi
# This shell stays in the outer namespace while the command runs, so the
# path below names that namespace for as long as the command lives.
BARSIM_OUTER_NETNS=/proc/$$/ns/net unshare --net -- bash -c 'ip link set lo up && exec "$@"' private-network "$@"
