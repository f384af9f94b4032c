#!/usr/bin/env python3
"""Measures barsim campaign's throughput on one machine's two cores, both ways:
  - local: `barsim campaign FILE --out DIR --jobs 2` (two threads in one process);
  - dask: `barsim campaign FILE --out DIR --dask tcp://127.0.0.1:PORT` on a Dask scheduler and two
    workers of one thread each on the loopback (Debian's python3-distributed), started once before
    the rounds, as a cluster is;
and prints the samples per second of each (wall clock of the whole command: preparing DIR, the
Dask client's start, the chunks, the merge) and their ratio. Target: dask >= 0.8 x local.
Each round checks that both wrote the same campaign.csv. The machine's load average before and
after is printed too: other work on the cores skews the two alike only roughly.

The campaign: --samples samples of the scenario (scenarios/experiment.toml, 130 s), its bar's mass
drawn uniformly from 1.2 to 1.8 kg and k_r normally within 5 %; no figures. The measurements are
interleaved over --rounds rounds and their medians compared.

Usage: bench/campaign_dask_benchmark.py [--bin build/release/bin] [--samples 100] [--rounds 3]
                                        [--scenario scenarios/experiment.toml] [--chunk-size S]
"""
import argparse
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
CAMPAIGN = """scenario = "scenario.toml"
samples = {samples}
seed = 3

[[vary]]
key = "world.bar.mass"
distribution = "uniform"
low = 1.2
high = 1.8

[[vary]]
key = "control.k_r"
distribution = "relative_normal"
std = 0.05
"""


def wait_for_line(path, pattern, process, timeout=30):
    """The first match of pattern in the log at path, waiting for it (bounded)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        match = re.search(pattern, path.read_text())
        if match:
            return match
        if process.poll() is not None:
            break
        time.sleep(0.05)
    sys.exit(f"campaign_dask_benchmark: {process.args[:2]} did not print {pattern!r}:\n{path.read_text()}")


def start_cluster(tmp, started, workers=2):
    """A scheduler on the loopback and workers of one thread; the scheduler's address."""
    dask = shutil.which("dask") or sys.exit("campaign_dask_benchmark: no dask program (apt-get install "
                                            "python3-distributed)")

    def start(name, args):
        log = tmp / f"{name}.log"
        with open(log, "w") as f:
            started.append(subprocess.Popen(args, stdout=f, stderr=subprocess.STDOUT, start_new_session=True))
        return started[-1], log

    scheduler, log = start("scheduler", [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                         "--dashboard-address", "127.0.0.1:0"])
    address = wait_for_line(log, r"Scheduler at:\s+(tcp://\S+)", scheduler)[1]
    for i in range(workers):
        worker, log = start(f"worker{i}", [dask, "worker", address, "--nthreads", "1", "--no-nanny", "--host",
                                           "127.0.0.1", "--no-dashboard", "--dashboard-address", "127.0.0.1:0",
                                           "--local-directory", str(tmp / f"worker{i}"), "--death-timeout", "60"])
        wait_for_line(log, "Registered to:", worker)
    return address


def timed_campaign(barsim, campaign, out, *options):
    """Seconds of one barsim campaign, and its campaign.csv."""
    begin = time.monotonic()
    result = subprocess.run([barsim, "campaign", str(campaign), "--out", str(out), "--no-plots", *options],
                            capture_output=True, text=True, timeout=1800)
    seconds = time.monotonic() - begin
    if result.returncode != 0:
        sys.exit(f"campaign_dask_benchmark: barsim campaign {' '.join(options)} exited {result.returncode}:\n"
                 f"{result.stderr}")
    return seconds, (out / "campaign.csv").read_bytes()


def spread(values):
    return f"median {statistics.median(values):7.1f}  (min {min(values):.1f}, max {max(values):.1f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bin", type=Path, default=SOURCE / "build" / "release" / "bin")
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--scenario", type=Path, default=SOURCE / "scenarios" / "experiment.toml")
    parser.add_argument("--chunk-size", type=int, help="barsim campaign's --chunk-size (default: its own)")
    options = parser.parse_args()
    barsim = str(options.bin / "barsim")
    chunking = ["--chunk-size", str(options.chunk_size)] if options.chunk_size else []
    started, load_before = [], os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="barsim-campaign-bench-") as name:
        tmp = Path(name)
        shutil.copy(options.scenario, tmp / "scenario.toml")
        campaign = tmp / "campaign.toml"
        campaign.write_text(CAMPAIGN.format(samples=options.samples))
        try:
            address = start_cluster(tmp, started)
            rates = {"local --jobs 2": [], "dask, 2 workers x 1 thread": []}
            for round_number in range(options.rounds):
                local_s, local_csv = timed_campaign(barsim, campaign, tmp / f"local{round_number}", "--jobs", "2")
                dask_s, dask_csv = timed_campaign(barsim, campaign, tmp / f"dask{round_number}", "--dask", address,
                                                  *chunking)
                if local_csv != dask_csv:
                    sys.exit("campaign_dask_benchmark: the Dask campaign.csv differs from the local one")
                rates["local --jobs 2"].append(options.samples / local_s)
                rates["dask, 2 workers x 1 thread"].append(options.samples / dask_s)
        finally:
            for process in started:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
    print(f"{options.samples} samples of {options.scenario.name}, {options.rounds} rounds (samples/s), "
          f"load average {load_before:.1f} before, {os.getloadavg()[0]:.1f} after:")
    for label, values in rates.items():
        print(f"  {label:28s} {spread(values)}")
    local, dask = (statistics.median(v) for v in rates.values())
    print(f"  dask / local                 {dask / local:.2f}  (target >= 0.8)")


if __name__ == "__main__":
    main()
