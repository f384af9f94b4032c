#!/usr/bin/env python3
"""How fast barsim export --mcap writes a run, and how large the file is.

Simulates the experiment (130 s at its 10 ms control period, `barsim sim`), then times `barsim export
DIR --mcap` --rounds times and prints the rows, the messages, the best and median wall time (target
< 2 s) and the size of run.mcap against trajectory.csv's (target: no larger). With
--control-period 0.001 it does the same for the experiment at 1 kHz (130,001 rows).

Usage: bench/mcap_benchmark.py [--bin build/release/bin] [--rounds 5] [--control-period 0.001]
"""
import argparse
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
EXPERIMENT = SOURCE / "scenarios" / "experiment.toml"


def simulate(binary, directory, control_period):
    scenario, out = EXPERIMENT, Path(directory) / "experiment"
    if control_period is not None:
        text = re.sub(r"(?m)^control_period = .*$", f"control_period = {control_period}", EXPERIMENT.read_text())
        scenario = Path(directory) / "experiment-at-period.toml"
        scenario.write_text(text)
    subprocess.run([binary, "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots"], check=True,
                   timeout=1200)
    return out


def export(binary, run):
    start = time.monotonic()
    result = subprocess.run([binary, "export", str(run), "--mcap"], capture_output=True, text=True, timeout=600,
                            check=True)
    return time.monotonic() - start, result.stdout.strip()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"), help="the programs' directory")
    parser.add_argument("--rounds", type=int, default=5, help="exports timed (default 5)")
    parser.add_argument("--control-period", type=float, help="the experiment at this period [s] instead of its own")
    args = parser.parse_args()
    binary = str(Path(args.bin) / "barsim")
    with tempfile.TemporaryDirectory(prefix="barsim-mcap-bench-") as directory:
        run = simulate(binary, directory, args.control_period)
        walls, line = zip(*(export(binary, run) for _ in range(args.rounds)))
        csv_size, mcap_size = (run / "trajectory.csv").stat().st_size, (run / "run.mcap").stat().st_size
        print(line[-1])
        print(f"export: best {min(walls):.3f} s, median {statistics.median(walls):.3f} s over {args.rounds} rounds "
              f"(target < 2 s)")
        print(f"size: run.mcap {mcap_size / 1e6:.2f} MB, trajectory.csv {csv_size / 1e6:.2f} MB, "
              f"ratio {mcap_size / csv_size:.3f} (target <= 1)")


if __name__ == "__main__":
    main()
