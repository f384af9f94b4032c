#!/usr/bin/env python3
"""Hard real time and the exchange's limit, in one run (docs/performance.md,
"Hard real time"), on the project's loopback Cyclone config:
  - realtime at a 1 ms period (the experiment scenario with
    control_period = 0.001), for --seconds each: deadline misses (the share
    of steps integrated without that step's command, both vehicles), command
    age p99 and max, and the plant's step lateness p99 and max; with the
    machine idle and with both cores busy (two CPU-bound loops at normal
    priority), each on the normal scheduler, with --rt-priority 80
    (SCHED_FIFO for the plant and the agents, memory locked), with
    --poll-idle (the CPUs kept from halting) and with --rt (both);
  - lockstep steps per second of barsim run against ddsperf's one ping and
    two pongs with samples of a SystemState's size (the four datagrams of a step), in the
    same run (bench/dds_benchmark.py's measures), --lockstep-pairs times a round,
    alternated; barsim's runs are --steps long (100,000: about 5 s, the
    length of ddsperf's measured window, which leaves out its first second),
    and ddsperf once more a round under SCHED_BATCH (chrt -b 0), the policy
    of barsim's lockstep plant and agents, for reference;
  - the wall time of a barsim run of one step (discovery, matching and the
    exit protocol);
  - the machine's floor: the same realtime exchange without DDS and without
    the model (bench_realtime_floor: a plant process and two agent
    processes over loopback UDP, barsim's pacer, misses counted as the plant
    counts them), idle and loaded, on the normal scheduler and with --rt's
    SCHED_FIFO and idle pollers, with the share of its misses that fall in one
    5 ms phase of a 100 ms cycle (this VM's host stops a busy virtual CPU at
    10 Hz). What misses there, no middleware can deliver.
The project's targets (docs/performance.md): realtime idle < 0.1 % misses and
p99 age < 1.05 ms; loaded < 1 % misses; lockstep >= 0.9 of ddsperf; one step
< 0.5 s.

Usage: bench/realtime_benchmark.py [--bin build/release/bin] [--seconds 20] [--rounds 3]
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from dds_benchmark import CONFIG, SOURCE, STATE_BYTES, barsim_steps, ddsperf_rounds

PERIOD = 0.001  # [s] 1 kHz


def scenario_at_1_khz(directory):
    """The experiment scenario with a 1 ms control period, written into directory."""
    text = (SOURCE / "scenarios" / "experiment.toml").read_text()
    line = "control_period = 0.01"
    if line not in text:
        raise SystemExit(f"scenarios/experiment.toml has no line '{line}' to change")
    path = Path(directory) / "experiment-1khz.toml"
    path.write_text(text.replace(line, f"control_period = {PERIOD}", 1))
    return path


@contextmanager
def busy_cores(count):
    """count CPU-bound loops at normal priority while the block runs."""
    loops = [subprocess.Popen(["sh", "-c", "while :; do :; done"], start_new_session=True) for _ in range(count)]
    try:
        yield
    finally:
        for loop in loops:
            loop.kill()
            loop.wait()


SETTINGS = {"normal scheduler": [], "--rt-priority 80": ["--rt-priority", "80"], "--poll-idle": ["--poll-idle"],
            "--rt": ["--rt"]}


def realtime_figures(binaries, scenario, seconds, domain, setting):
    """One realtime run: misses [%], command age p99 and max [ms] (worst vehicle), lateness p99 and max [ms]."""
    with tempfile.TemporaryDirectory(prefix="barsim-rt-") as out:
        result = subprocess.run([str(binaries / "barsim"), "run", str(scenario), "--out", out, "--domain", str(domain),
                                 "--dds-config", str(CONFIG), "--clock", "realtime", "--duration", str(seconds),
                                 "--quiet", "--no-plots", *SETTINGS[setting]],
                                capture_output=True, text=True, timeout=seconds + 120, start_new_session=True)
        if result.returncode != 0:
            raise SystemExit(f"barsim run --clock realtime failed:\n{result.stdout}\n{result.stderr}")
        summary = json.loads((Path(out) / "summary.json").read_text())
        refused = "refused" in (Path(out) / "logs" / "plant.log").read_text()
    vehicles = summary["commands"].values()
    misses = sum(v["deadline_misses"] for v in vehicles) / sum(v["steps"] for v in vehicles)
    lateness = summary.get("step_lateness") or {}  # binaries from before it was recorded have none
    return {"misses": 100.0 * misses, "age_p99": max(v["age_p99_ms"] for v in vehicles),
            "age_max": max(v["age_max_ms"] for v in vehicles), "late_p99": lateness.get("p99_ms", float("nan")),
            "late_max": lateness.get("max_ms", float("nan")), "refused": refused}


FLOOR_SETTINGS = {"normal scheduler": [], "--rt": ["--rt-priority", "80", "--poll-idle"]}


def floor_figures(binaries, seconds, setting):
    """One run of bench_realtime_floor: misses [%], round trip p99 [ms], lateness p99 [ms]."""
    result = subprocess.run([str(binaries / "bench_realtime_floor"), "--seconds", str(seconds),
                             *FLOOR_SETTINGS[setting]], capture_output=True, text=True, timeout=seconds + 60)
    if result.returncode != 0:
        raise SystemExit(f"bench_realtime_floor failed:\n{result.stdout}\n{result.stderr}")
    return json.loads(result.stdout)


def one_step_wall(binaries, domain):
    """Wall time [s] of barsim run of one lockstep step, start to exit."""
    with tempfile.TemporaryDirectory(prefix="barsim-1step-") as out:
        begin = time.monotonic()
        result = subprocess.run([str(binaries / "barsim"), "run", str(SOURCE / "scenarios" / "experiment.toml"),
                                 "--out", out, "--domain", str(domain), "--dds-config", str(CONFIG),
                                 "--duration", "0.01", "--quiet", "--no-plots"],
                                capture_output=True, text=True, timeout=120, start_new_session=True)
        wall = time.monotonic() - begin
        if result.returncode != 0:
            raise SystemExit(f"barsim run of one step failed:\n{result.stdout}\n{result.stderr}")
        return wall


def line(name, runs):
    def median(key):
        return statistics.median(r[key] for r in runs)
    note = "  (SCHED_FIFO refused: run as root or with CAP_SYS_NICE)" if any(r["refused"] for r in runs) else ""
    return (f"  {name:26} misses {median('misses'):6.2f} %   age p99 {median('age_p99'):6.2f} ms, "
            f"max {median('age_max'):6.2f} ms   lateness p99 {median('late_p99'):6.3f} ms, "
            f"max {median('late_max'):6.2f} ms{note}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--seconds", type=float, default=20.0, help="each realtime run's length [s]")
    parser.add_argument("--steps", type=int, default=100000, help="barsim lockstep steps per run")
    parser.add_argument("--lockstep-pairs", type=int, default=3, help="barsim and ddsperf lockstep runs per round")
    parser.add_argument("--ddsperf-seconds", type=int, default=6)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--domain", type=int, default=190, help="the first of 12 domains per round")
    parser.add_argument("--no-rt", action="store_true", help="the normal scheduler only (binaries without --rt)")
    args = parser.parse_args()
    binaries = Path(args.bin)
    settings = ["normal scheduler"] if args.no_rt else list(SETTINGS)
    cases = [(load, setting) for load in ("idle", "loaded") for setting in settings]
    runs = {case: [] for case in cases}
    floor_cases = [(load, setting) for load in ("idle", "loaded") for setting in FLOOR_SETTINGS]
    floors = {case: [] for case in floor_cases}
    lockstep, exchange, exchange_batch, one_step = [], [], [], []
    with tempfile.TemporaryDirectory(prefix="barsim-rt-scenario-") as directory:
        scenario = scenario_at_1_khz(directory)
        for r in range(args.rounds):
            domain = args.domain + 12 * r
            for k, (load, setting) in enumerate(cases):
                with busy_cores(2 if load == "loaded" else 0):
                    runs[(load, setting)].append(realtime_figures(binaries, scenario, args.seconds, domain + k, setting))
            for load, setting in floor_cases:
                with busy_cores(2 if load == "loaded" else 0):
                    floors[(load, setting)].append(floor_figures(binaries, args.seconds, setting))
            for _ in range(args.lockstep_pairs):
                lockstep.append(barsim_steps(binaries, args.steps, domain + 8))
                exchange.append(ddsperf_rounds(args.ddsperf_seconds, domain + 9, "listener", pongs=2, size=STATE_BYTES))
            exchange_batch.append(ddsperf_rounds(args.ddsperf_seconds, domain + 9, "listener", pongs=2,
                                                 size=STATE_BYTES, prefix=("chrt", "-b", "0")))
            one_step.append(one_step_wall(binaries, domain + 10))
            print(f"round {r + 1}: " + "; ".join(
                f"{load} {setting} {runs[(load, setting)][-1]['misses']:.2f} %" for load, setting in cases) + "; floor " +
                ", ".join(f"{load} {setting} {floors[(load, setting)][-1]['misses']:.3f} %"
                          for load, setting in floor_cases) +
                f"; lockstep {' '.join(f'{x:.0f}' for x in lockstep[-args.lockstep_pairs:])} steps/s, ddsperf "
                f"{' '.join(f'{x:.0f}' for x in exchange[-args.lockstep_pairs:])} rounds/s "
                f"(SCHED_BATCH {exchange_batch[-1]:.0f}); one step "
                f"{one_step[-1]:.2f} s", flush=True)
    print(f"medians of {args.rounds} rounds (realtime at {1 / PERIOD:.0f} Hz, {args.seconds:g} s each):")
    for load, setting in cases:
        print(line(f"{load}, {setting}", runs[(load, setting)]))
    for load, setting in floor_cases:
        figures = floors[(load, setting)]
        name = f"floor (no DDS), {load}, {setting}"
        print(f"  {name:42} misses "
              f"{statistics.median(f['misses'] for f in figures):6.3f} %   round trip p99 "
              f"{statistics.median(f['round_trip_p99_ms'] for f in figures):6.3f} ms   lateness p99 "
              f"{statistics.median(f['lateness_p99_ms'] for f in figures):6.3f} ms   misses in the busiest 5 ms "
              f"of 100 ms {statistics.median(f['misses_at_one_phase'] for f in figures):5.1f} %")
    ratio = statistics.median(lockstep) / statistics.median(exchange)
    pairs = " ".join(f"{a / b:.2f}" for a, b in zip(lockstep, exchange))
    print(f"  lockstep {statistics.median(lockstep):.0f} steps/s / ddsperf one ping two pongs {STATE_BYTES} B "
          f"{statistics.median(exchange):.0f} rounds/s = {ratio:.2f} (target >= 0.90; pairs {pairs})")
    print(f"  ddsperf the same under SCHED_BATCH: {statistics.median(exchange_batch):.0f} rounds/s; lockstep / it = "
          f"{statistics.median(lockstep) / statistics.median(exchange_batch):.2f}")
    print(f"  barsim run of one step: {statistics.median(one_step):.2f} s wall (target < 0.5 s)")


if __name__ == "__main__":
    sys.exit(main())
