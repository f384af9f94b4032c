#!/usr/bin/env python3
"""Peak memory of every barsim process as a function of the run's length.

Runs `barsim run` (lockstep, the five processes on the loopback config) and
`barsim sim` for runs of increasing length, and prints each process's peak
resident memory (ru_maxrss). `barsim run` reports its children's in
summary.json (`processes`); `barsim sim`'s is taken from wait4(). The rows
are written every step for `barsim run` (the recorder's memory is what is
measured) and every 1000th step for `barsim sim` (its CSV would otherwise be
gigabytes at 10^7 steps).

Usage: bench/memory_benchmark.py [--bin build/release/bin] [--steps 10000 100000 1000000] [--sim-steps ...]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
CONFIG = SOURCE / "config" / "cyclonedds-loopback.xml"
QUICK = SOURCE / "tests" / "integration" / "scenarios" / "quick.toml"
PROCESSES = ["plant", "agent 1", "agent 2", "supervisor", "recorder"]


def scenario(directory, steps, record_every):
    path = Path(directory) / f"memory-{steps}-{record_every}.toml"
    text = QUICK.read_text().replace("duration = 8.0", f"duration = {steps / 100}")
    path.write_text(text.replace("[simulation]", f"[simulation]\nrecord_every = {record_every}", 1))
    return path


def run_peaks(binary, directory, steps, domain):
    out = Path(directory) / f"run-{steps}"
    result = subprocess.run([binary, "run", str(scenario(directory, steps, 1)), "--out", str(out), "--domain",
                             str(domain), "--dds-config", str(CONFIG), "--quiet", "--no-plots"],
                            capture_output=True, text=True, timeout=3600)
    if result.returncode != 0:
        sys.exit(f"barsim run of {steps} steps failed:\n{result.stdout}\n{result.stderr}")
    processes = json.loads((out / "summary.json").read_text())["processes"]
    return {name: processes[name]["max_rss_mib"] for name in PROCESSES}


def sim_peak(binary, directory, steps):
    process = subprocess.Popen([binary, "sim", str(scenario(directory, steps, 1000)), "--out",
                                str(Path(directory) / f"sim-{steps}"), "--quiet", "--no-plots"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    if status != 0:
        sys.exit(f"barsim sim of {steps} steps failed: {process.stderr.read().decode()}")
    return usage.ru_maxrss / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--steps", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    parser.add_argument("--sim-steps", type=int, nargs="+", default=[10_000, 1_000_000, 10_000_000])
    parser.add_argument("--domain", type=int, default=96)
    args = parser.parse_args()
    barsim = str(Path(args.bin) / "barsim")
    with tempfile.TemporaryDirectory(prefix="barsim-memory-") as directory:
        print("barsim run, lockstep, every row recorded: peak resident memory [MiB]")
        print(f"  {'steps':>10} " + " ".join(f"{name:>11}" for name in PROCESSES))
        for steps in args.steps:
            peaks = run_peaks(barsim, directory, steps, args.domain)
            print(f"  {steps:>10} " + " ".join(f"{peaks[name]:>11.1f}" for name in PROCESSES), flush=True)
        print("barsim sim, a row every 1000 steps: peak resident memory [MiB]")
        for steps in args.sim_steps:
            print(f"  {steps:>10} {sim_peak(barsim, directory, steps):>11.1f}", flush=True)


if __name__ == "__main__":
    main()
