#!/usr/bin/env bash
# Runs a command in a network namespace of its own, whose only interface is
# a loopback 127.0.0.1 of its own: the DDS traffic of what it starts cannot
# meet another program's on this machine, and no other program's can reach
# it. scripts/test.sh runs the tests so: a test owns its DDS domain id within
# the suite, but another suite, a barsim run or any DDS program on the same
# domain elsewhere on the machine would otherwise join it (a CI run failed
# so: a recorder saw a second run, "supervisor 815@vm", on its test's domain).
# The command learns the namespace it was started from in
# BARSIM_OUTER_NETNS (test_isolation starts a stranger there).
# Needs root (unshare(CLONE_NEWNET)); without it, the command runs on the
# machine's loopback and this says so.
# Usage: scripts/private-network.sh COMMAND [ARG...]
set -euo pipefail

if [ -n "${BARSIM_OUTER_NETNS:-}" ]; then
  exec "$@"  # already in one
fi
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null || ! unshare --net true 2> /dev/null; then
  echo "private-network: cannot make a network namespace here (needs root, unshare and ip):" \
    "$1 runs on the machine's loopback, where other DDS programs on its domains would meet it" >&2
  exec "$@"
fi
# This shell stays in the outer namespace while the command runs, so the
# path below names that namespace for as long as the command lives.
BARSIM_OUTER_NETNS=/proc/$$/ns/net unshare --net -- bash -c 'ip link set lo up && exec "$@"' private-network "$@"
