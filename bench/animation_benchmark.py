#!/usr/bin/env python3
"""How fast barsim animate renders, and how fast barsim watch redraws.

Simulates the experiment (130 s, `barsim sim`), then times `barsim animate` of the whole run at
each --size (default 1280x720 and 640x360) at 30 frames/s, real time: the wall time, the frames
per second drawn and encoded, and the ratio of the wall time to the run's 130 s (target < 0.5:
"well under real time"). Then, if Xvfb is installed, starts `barsim watch` under Xvfb on a copy of
the run that grows at the recorder's pace (one row per 10 ms, flushed every 20 ms) for
--watch-seconds, then gets its summary.json, and reports the frames per second it drew (target 20
to 30 at its default --fps 25); and again on the experiment at 1 kHz (130,000 rows), starting from
100,000 rows and growing by 1000 rows/s.

Usage: bench/animation_benchmark.py [--bin build/release/bin] [--size 1280x720 640x360] [--rounds 1]
                                    [--watch-seconds 20]
"""
import argparse
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
EXPERIMENT = SOURCE / "scenarios" / "experiment.toml"


def simulate(binary, directory, control_period=None):
    """The experiment's run directory (at another control period if given)."""
    scenario, out = EXPERIMENT, Path(directory) / "experiment"
    if control_period is not None:
        text = re.sub(r"(?m)^control_period = .*$", f"control_period = {control_period}", EXPERIMENT.read_text())
        scenario, out = Path(directory) / "fast.toml", Path(directory) / "experiment-fast"
        scenario.write_text(text)
    subprocess.run([binary, "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots"], check=True,
                   timeout=600)
    return out


def animate(binary, run, size):
    start = time.monotonic()
    result = subprocess.run([binary, "animate", str(run), "--size", size], capture_output=True, text=True, timeout=1800)
    wall = time.monotonic() - start
    if result.returncode != 0:
        sys.exit(f"barsim animate failed:\n{result.stdout}\n{result.stderr}")
    frames = int(re.search(r"(\d+) frames", result.stdout)[1])
    drawn = float(re.search(r"\((\d+) frames drawn per second\)", result.stdout)[1])
    return wall, frames, drawn


def grow(source, target, seconds, stop, rate, start):
    """Writes source's first `start` rows into target at once, then `rate` rows/s in 20 ms batches for
    `seconds`, then a summary of them."""
    lines = (source / "trajectory.csv").read_text().splitlines(keepends=True)
    rows = min(len(lines) - 1, start + int(seconds * rate))
    batch = max(1, round(rate * 0.02))
    with open(target / "trajectory.csv", "w") as f:
        f.write("".join(lines[:start + 1]))
        for k in range(start + 1, rows + 1, batch):
            f.write("".join(lines[k:min(k + batch, rows + 1)]))
            f.flush()
            if stop.wait(0.02):
                return
    (target / "summary.json").write_text(json.dumps({"status": "completed", "rows": rows}))


def watch_rate(binary, run, directory, seconds, rate, start):
    """Frames/s barsim watch drew following a run that grows (see grow), or None without Xvfb."""
    if shutil.which("Xvfb") is None:
        return None
    live = Path(directory) / f"live-{rate}"
    live.mkdir()
    shutil.copy(run / "scenario.toml", live / "scenario.toml")
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", "1", "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                            stdout=subprocess.PIPE, text=True, start_new_session=True)
    stop, watch = threading.Event(), None
    try:
        display = xvfb.stdout.readline().strip()
        watch = subprocess.Popen([binary, "watch", str(live)], env=dict(os.environ, DISPLAY=f":{display}"),
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
        writer = threading.Thread(target=grow, args=(run, live, seconds, stop, rate, start))
        writer.start()
        output, _ = watch.communicate(timeout=seconds + 60)
        writer.join()
    finally:
        stop.set()
        for process in (watch, xvfb):
            if process is not None and process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
    found = re.search(r"([\d.]+) per second", output)
    if not found:
        sys.exit(f"barsim watch printed no rate:\n{output}")
    return float(found[1])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--size", nargs="+", default=["1280x720", "640x360"])
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--watch-seconds", type=float, default=20.0)
    args = parser.parse_args()
    binary = str(Path(args.bin) / "barsim")
    with tempfile.TemporaryDirectory(prefix="barsim-animation-bench-") as directory:
        run = simulate(binary, directory)
        for size in args.size:
            walls, rates = [], []
            for _ in range(args.rounds):
                wall, frames, drawn = animate(binary, run, size)
                walls.append(wall)
                rates.append(frames / wall)
            wall = statistics.median(walls)
            print(f"barsim animate, 130 s run, {size}, 30 frames/s: {frames} frames in {wall:.1f} s wall "
                  f"= {statistics.median(rates):.0f} frames/s overall ({drawn:.0f} frames/s in the drawing loop), "
                  f"{wall / 130.0:.2f} x real time (target < 0.5)")
        fast = simulate(binary, directory, control_period=0.001)
        cases = [(run, 100, 0, "the experiment growing at 100 rows/s"),
                 (fast, 1000, 100_000, "the experiment at 1 kHz: 100,000 rows at once, then 1000 rows/s")]
        for source, rate, start, what in cases:
            frames = watch_rate(binary, source, directory, args.watch_seconds, rate, start)
            if frames is None:
                print("barsim watch: not measured (no Xvfb)")
                break
            print(f"barsim watch, {what} for {args.watch_seconds:g} s: {frames:.1f} frames/s "
                  "(default --fps 25; target 20 to 30)")


if __name__ == "__main__":
    main()
