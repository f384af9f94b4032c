#!/usr/bin/env python3
"""Measures, in one run and on the project's loopback Cyclone config:
  - ddsperf ping-pong round trips per second (listener mode, ddsperf's
    default, and waitset mode, which is what barsim's nodes block on);
  - barsim run lockstep steps per second on the experiment scenario;
and prints both and their ratio. Target (issue 3): steps/s >= 0.5 x the
ddsperf (default mode) round-trip rate.

The measurements are interleaved over --rounds rounds (so that load on the
machine affects both alike) and the medians compared.

Usage: bench/dds_benchmark.py [--bin build/release/bin] [--seconds 6] [--steps 20000] [--rounds 3]
"""
import argparse
import os
import re
import statistics
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
CONFIG = SOURCE / "config" / "cyclonedds-loopback.xml"


def ddsperf_roundtrips(seconds, domain, mode):
    """Round trips per second of ddsperf ping against ddsperf pong."""
    env = dict(os.environ, CYCLONEDDS_URI=CONFIG.as_uri())
    pong = subprocess.Popen(["ddsperf", "-D", str(seconds + 4), "-i", str(domain), "pong", mode],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, start_new_session=True)
    try:
        time.sleep(0.5)
        ping = subprocess.run(["ddsperf", "-D", str(seconds), "-i", str(domain), "ping", mode],
                              capture_output=True, text=True, env=env, timeout=seconds + 30)
    finally:
        os.killpg(pong.pid, signal.SIGKILL)
        pong.wait()
    # Lines: "<pid> <t> <peer> size 12 mean ... cnt N", one per second; skip the first (discovery).
    counts = [int(m.group(1)) for m in re.finditer(r"\bcnt (\d+)", ping.stdout)]
    if len(counts) < 3:
        raise SystemExit(f"ddsperf ping printed too little:\n{ping.stdout}\n{ping.stderr}")
    steady = counts[1:]
    return sum(steady) / len(steady)


def barsim_steps(binaries, steps, domain):
    """Lockstep steps per second of barsim run (the plant's own measure, from
    its first state to its last)."""
    with tempfile.TemporaryDirectory(prefix="barsim-bench-") as out:
        duration = steps * 0.01
        result = subprocess.run([str(binaries / "barsim"), "run", str(SOURCE / "scenarios" / "experiment.toml"),
                                 "--out", out, "--domain", str(domain), "--dds-config", str(CONFIG),
                                 "--duration", str(duration), "--quiet"],
                                capture_output=True, text=True, timeout=600, start_new_session=True)
        if result.returncode != 0:
            raise SystemExit(f"barsim run failed:\n{result.stdout}\n{result.stderr}")
        plant = (Path(out) / "logs" / "plant.log").read_text()
        match = re.search(r"in ([0-9.]+) s wall: ([0-9.]+) steps/s", plant)
        if not match:
            raise SystemExit(f"no rate in the plant's log:\n{plant}")
        return float(match.group(2)), float(match.group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--seconds", type=int, default=6, help="ddsperf run length per round")
    parser.add_argument("--steps", type=int, default=20000, help="barsim lockstep steps per round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--domain", type=int, default=150)
    args = parser.parse_args()

    listener, waitset, steps = [], [], []
    for r in range(args.rounds):
        domain = args.domain + 3 * r
        listener.append(ddsperf_roundtrips(args.seconds, domain, "listener"))
        steps.append(barsim_steps(Path(args.bin), args.steps, domain + 1)[0])
        waitset.append(ddsperf_roundtrips(args.seconds, domain + 2, "waitset"))
        print(f"round {r + 1}: ddsperf listener {listener[-1]:.0f} rt/s, waitset {waitset[-1]:.0f} rt/s; "
              f"barsim {steps[-1]:.0f} steps/s", flush=True)
    rt, ws, rate = statistics.median(listener), statistics.median(waitset), statistics.median(steps)
    print(f"ddsperf ping-pong (listener, default): {rt:10.0f} round trips/s (median of {args.rounds})")
    print(f"ddsperf ping-pong (waitset):           {ws:10.0f} round trips/s")
    print(f"barsim run lockstep:                   {rate:10.0f} steps/s ({args.steps} steps per round)")
    print(f"ratio steps / round trips: {rate / rt:.2f} (listener), {rate / ws:.2f} (waitset); "
          f"target >= 0.50 (listener): {'met' if rate >= 0.5 * rt else 'NOT met'}")


if __name__ == "__main__":
    sys.exit(main())
