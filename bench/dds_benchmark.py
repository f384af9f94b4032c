#!/usr/bin/env python3
"""Measures, in one run and on the project's loopback Cyclone config:
  - ddsperf ping-pong round trips per second: one ping, one pong, in listener
    mode (ddsperf's default; the reference of the target below) and in waitset mode;
  - ddsperf with one ping and two pongs, samples of a SystemState's size (520 bytes):
    the DDS exchange of one lockstep step (the plant's state to both agents,
    both answers back) with nothing else, the ceiling for barsim;
  - barsim run lockstep steps per second on the experiment scenario (the
    plant's own measure, recorder and supervisor included), with every
    process on Cyclone, every process on Fast DDS (config/fastdds-loopback.xml),
    mixed: the plant and agent 1 on Fast DDS, the others on Cyclone, and
    secure: every process on Cyclone with DDS Security (barsim run --secure,
    docs/security.md);
and prints them and their ratios. Targets: Cyclone steps/s >= 0.5 x the
ddsperf (default mode) round-trip rate; Fast DDS steps/s >= 0.8 x Cyclone's.

The measurements are interleaved over --rounds rounds, so that the load on
the machine (a shared VM varies by +-15 % within minutes) affects all alike,
and the medians are compared; the spread of each is printed too.

Usage: bench/dds_benchmark.py [--bin build/release/bin] [--seconds 6] [--steps 20000] [--rounds 5]
"""
import argparse
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
CONFIG = SOURCE / "config" / "cyclonedds-loopback.xml"
CONFIGS = {"cyclone": CONFIG, "fastdds": SOURCE / "config" / "fastdds-loopback.xml"}
# The middlewares of barsim run: --dds, then --dds-for ROLE=IMPL.
SETUPS = {"cyclone": ("cyclone", []), "fastdds": ("fastdds", []),
          "mixed": ("cyclone", ["--dds-for", "plant=fastdds", "--dds-for", "agent1=fastdds"]),
          "secure": ("cyclone", ["--secure"])}
STATE_BYTES = 520  # sizeof(barsim_msg_SystemState)


def ddsperf_rounds(seconds, domain, mode, pongs=1, size=None, prefix=()):
    """Rounds per second of ddsperf ping against `pongs` ddsperf pongs: the
    ping sends the next sample once every pong has answered the last one.
    prefix: a command each ddsperf runs under (e.g. chrt -b 0)."""
    env = dict(os.environ, CYCLONEDDS_URI=CONFIG.as_uri())
    started = [subprocess.Popen([*prefix, "ddsperf", "-D", str(seconds + 4), "-i", str(domain), "pong", mode],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                                start_new_session=True) for _ in range(pongs)]
    try:
        time.sleep(0.5)
        ping = [*prefix, "ddsperf", "-D", str(seconds), "-i", str(domain), "ping"] + (["size", str(size)] if size else []) + [mode]
        result = subprocess.run(ping, capture_output=True, text=True, env=env, timeout=seconds + 30)
    finally:
        for pong in started:
            os.killpg(pong.pid, signal.SIGKILL)
            pong.wait()
    # Lines: "[<pid>] <t> <pong> size S mean ... cnt N", one per pong per second.
    counts = defaultdict(dict)
    for m in re.finditer(r"^\[\d+\] ([0-9.]+)\s+(\S+) size \d+ .*\bcnt (\d+)", result.stdout, re.MULTILINE):
        counts[m.group(1)][m.group(2)] = int(m.group(3))
    complete = [min(peers.values()) for _, peers in sorted(counts.items(), key=lambda kv: float(kv[0]))
                if len(peers) == pongs]
    if len(complete) < 3:
        raise SystemExit(f"ddsperf ping printed too little:\n{result.stdout}\n{result.stderr}")
    steady = complete[1:]  # the first second includes discovery
    return sum(steady) / len(steady)


def barsim_steps(binaries, steps, domain, setup="cyclone"):
    """Lockstep steps per second of barsim run (the plant's own measure, from
    its first state to its last), with the middlewares of SETUPS[setup]."""
    dds, mixed = SETUPS[setup]
    with tempfile.TemporaryDirectory(prefix="barsim-bench-") as out:
        duration = steps * 0.01
        result = subprocess.run([str(binaries / "barsim"), "run", str(SOURCE / "scenarios" / "experiment.toml"),
                                 "--out", out, "--domain", str(domain), "--dds", dds, "--dds-config",
                                 str(CONFIGS[dds]), *mixed, "--duration", str(duration), "--quiet", "--no-plots"],
                                capture_output=True, text=True, timeout=600, start_new_session=True)
        if result.returncode != 0:
            raise SystemExit(f"barsim run failed:\n{result.stdout}\n{result.stderr}")
        plant = (Path(out) / "logs" / "plant.log").read_text()
        match = re.search(r"in ([0-9.]+) s wall: ([0-9.]+) steps/s", plant)
        if not match:
            raise SystemExit(f"no rate in the plant's log:\n{plant}")
        return float(match.group(2))


def spread(values):
    return f"{statistics.median(values):8.0f}  (min {min(values):.0f}, max {max(values):.0f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--seconds", type=int, default=6, help="ddsperf run length per measurement")
    parser.add_argument("--steps", type=int, default=20000, help="barsim lockstep steps per round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--domain", type=int, default=150)
    args = parser.parse_args()

    listener, waitset, two_pongs = [], [], []
    steps = {setup: [] for setup in SETUPS}
    for r in range(args.rounds):
        domain = args.domain + (len(SETUPS) + 3) * r  # ddsperf, the setups, two pongs, waitset
        listener.append(ddsperf_rounds(args.seconds, domain, "listener"))
        for k, setup in enumerate(SETUPS):
            steps[setup].append(barsim_steps(Path(args.bin), args.steps, domain + 1 + k, setup))
        two_pongs.append(ddsperf_rounds(args.seconds, domain + 1 + len(SETUPS), "listener", pongs=2, size=STATE_BYTES))
        waitset.append(ddsperf_rounds(args.seconds, domain + 2 + len(SETUPS), "waitset"))
        print(f"round {r + 1}: ddsperf listener {listener[-1]:.0f} rt/s, waitset {waitset[-1]:.0f} rt/s, "
              f"two pongs {two_pongs[-1]:.0f} rounds/s; barsim " +
              ", ".join(f"{setup} {steps[setup][-1]:.0f}" for setup in SETUPS) + " steps/s", flush=True)
    rt, rate = statistics.median(listener), statistics.median(steps["cyclone"])
    print(f"medians of {args.rounds} rounds:")
    print(f"  ddsperf ping-pong (listener, default):        {spread(listener)} round trips/s")
    print(f"  ddsperf ping-pong (waitset):                  {spread(waitset)} round trips/s")
    print(f"  ddsperf one ping, two pongs, {STATE_BYTES} B (listener): {spread(two_pongs)} rounds/s")
    for setup in SETUPS:
        print(f"  barsim run lockstep, {setup:7} ({args.steps} steps): {spread(steps[setup])} steps/s")
    print(f"ratio steps / round trips: {rate / rt:.2f} (listener), {rate / statistics.median(waitset):.2f} (waitset); "
          f"target >= 0.50 (listener): {'met' if rate >= 0.5 * rt else 'NOT met'}")
    print(f"barsim / the same exchange in ddsperf (two pongs): {rate / statistics.median(two_pongs):.2f}")
    fast, mixed = statistics.median(steps["fastdds"]), statistics.median(steps["mixed"])
    print(f"Fast DDS / Cyclone: {fast / rate:.2f}, target >= 0.80: {'met' if fast >= 0.8 * rate else 'NOT met'}; "
          f"mixed (plant and agent 1 on Fast DDS) / Cyclone: {mixed / rate:.2f}")
    print(f"secure (DDS Security) / Cyclone: {statistics.median(steps['secure']) / rate:.2f}")


if __name__ == "__main__":
    sys.exit(main())
