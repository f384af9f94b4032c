#!/usr/bin/env python3
"""How many samples per second `barsim campaign` computes, per core.

Writes a campaign of --samples samples of the 130 s experiment
(scenarios/experiment.toml; the bar's true mass uniform in 1.3-1.7 kg, the
criteria of docs/campaigns.md's worked answers) and times `barsim campaign
FILE --out DIR --no-plots --quiet` with --jobs 1 and with --jobs 2,
interleaved over --rounds rounds. Prints each round, then the medians: the
samples/s, per core, and per CPU second (the program's user and system
time: what a core gives it when other work shares the machine); the scaling
from one job to two; the estimate of a 10,000-sample campaign on 16 cores
(the per-core rate at the most jobs, times 16); and whether the targets are
met: >= 50 samples/s per core, 10,000 samples in under 2 minutes on 16
cores. The runs' campaign.csv must be byte-identical, or it fails. The wall
time includes preparing the directory and writing summary.json; the figures
are left out (--no-plots). --no-digest times the campaign with `digest =
false` (no trajectory_sha256: the trajectory's text is never made).

Usage: bench/campaign_benchmark.py [--bin build/release/bin] [--samples 200] [--rounds 3] [--jobs 1 2] [--no-digest]
                                   [--json]
"""
import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
EXPERIMENT = SOURCE / "scenarios" / "experiment.toml"
TARGET_PER_CORE = 50.0  # samples/s
TARGET_SAMPLES, TARGET_CORES, TARGET_SECONDS = 10_000, 16, 120.0

CAMPAIGN = """scenario = "{scenario}"
samples = {samples}
seed = 1
digest = {digest}

[[vary]]
key = "world.bar.mass"
distribution = "uniform"
low = 1.3
high = 1.7

[criteria]
converged = true
min_tension = 1.0
max_tilt_deg = 30.0
"""


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def campaign_seconds(binary, campaign, out, jobs):
    """The wall and CPU times [s] of barsim campaign on `jobs` threads, and its campaign.csv."""
    start, cpu = time.monotonic(), children_cpu_seconds()
    result = subprocess.run([binary, "campaign", str(campaign), "--out", str(out), "--jobs", str(jobs), "--no-plots",
                             "--quiet"], capture_output=True, text=True, timeout=3600)
    wall, cpu = time.monotonic() - start, children_cpu_seconds() - cpu
    if result.returncode != 0:
        sys.exit(f"barsim campaign --jobs {jobs} failed (exit {result.returncode}):\n{result.stdout}\n{result.stderr}")
    return wall, cpu, (Path(out) / "campaign.csv").read_bytes()


def measure(binary, samples, rounds, jobs_list, digest, report):
    """{jobs: [samples/s of each round]}, {jobs: [samples per CPU second of each round]}; fails if the runs'
    campaign.csv differ."""
    rates, cpu_rates = {jobs: [] for jobs in jobs_list}, {jobs: [] for jobs in jobs_list}
    with tempfile.TemporaryDirectory(prefix="barsim-campaign-bench-") as directory:
        campaign = Path(directory) / "bench.toml"
        campaign.write_text(CAMPAIGN.format(scenario=EXPERIMENT.as_posix(), samples=samples,
                                                 digest="true" if digest else "false"))
        first = None
        for r in range(rounds):
            for jobs in jobs_list:
                wall, cpu, csv = campaign_seconds(binary, campaign, Path(directory) / f"out-{r}-{jobs}", jobs)
                if first is not None and csv != first:
                    sys.exit(f"barsim campaign --jobs {jobs} wrote another campaign.csv than --jobs {jobs_list[0]}")
                first = csv
                rates[jobs].append(samples / wall)
                cpu_rates[jobs].append(samples / cpu)
            report(f"round {r + 1}: " + ", ".join(f"--jobs {j}: {rates[j][-1]:.1f} samples/s "
                                                  f"({cpu_rates[j][-1]:.1f} per CPU second)" for j in jobs_list))
    return rates, cpu_rates


def figures(samples, rates, cpu_rates):
    per_core = {jobs: statistics.median(r) / jobs for jobs, r in rates.items()}
    most = max(rates)
    estimate = TARGET_SAMPLES / (per_core[most] * TARGET_CORES)
    return {"samples": samples, "rounds": len(rates[most]),
            "samples_per_s": {str(j): statistics.median(r) for j, r in rates.items()},
            "samples_per_s_per_core": {str(j): v for j, v in per_core.items()},
            "samples_per_cpu_s": {str(j): statistics.median(r) for j, r in cpu_rates.items()},
            "scaling": per_core[most] / per_core[min(rates)],
            "estimate_10000_on_16_cores_s": estimate,
            "per_core_target_met": per_core[most] >= TARGET_PER_CORE,
            "estimate_target_met": estimate < TARGET_SECONDS}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--no-digest", action="store_true", help="a campaign with digest = false")
    parser.add_argument("--json", action="store_true", help="print the figures as one JSON object, nothing else")
    args = parser.parse_args()
    if args.samples < 1 or args.rounds < 1 or min(args.jobs) < 1:
        parser.error("--samples, --rounds and --jobs must be at least 1")
    report = (lambda line: None) if args.json else print
    rates, cpu_rates = measure(str(Path(args.bin) / "barsim"), args.samples, args.rounds, sorted(set(args.jobs)),
                               not args.no_digest, report)
    f = figures(args.samples, rates, cpu_rates)
    if args.json:
        print(json.dumps(f))
        return 0
    print(f"medians of {f['rounds']} rounds of {args.samples} samples of {EXPERIMENT.name}"
          f"{' without digests' if args.no_digest else ''}:")
    for jobs, r in rates.items():
        print(f"  --jobs {jobs}: {statistics.median(r):7.1f} samples/s (min {min(r):.1f}, max {max(r):.1f}), "
              f"{f['samples_per_s_per_core'][str(jobs)]:.1f} per core, "
              f"{f['samples_per_cpu_s'][str(jobs)]:.1f} per CPU second")
    print(f"scaling from --jobs {min(rates)} to --jobs {max(rates)}, per core: {f['scaling']:.2f}")
    print(f"per core at --jobs {max(rates)}: target >= {TARGET_PER_CORE:.0f} samples/s: "
          f"{'met' if f['per_core_target_met'] else 'NOT met'}")
    print(f"estimate of {TARGET_SAMPLES} samples on {TARGET_CORES} cores: {f['estimate_10000_on_16_cores_s']:.0f} s, "
          f"target < {TARGET_SECONDS:.0f} s: {'met' if f['estimate_target_met'] else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
