#!/usr/bin/env python3
"""Lockstep steps per second of a run whose five processes each run in a
container of their own, as docker/docker-compose.yml with its host-network
overrides starts them (docs/docker.md): every container on the host network
(--network host, the loopback configurations' 127.0.0.1) and in the host's
IPC and PID namespaces (--ipc host, one /dev/shm, and --pid host, as
docker-compose.shm.yml sets), in
the configurations
  cyclone      every process on Cyclone over UDP (--dds-config loopback);
  fastdds      every process on Fast DDS over UDP (loopback);
  fastdds-shm  every process on Fast DDS on shared memory (shm);
interleaved over --rounds rounds, medians and spread. The containers run the
compose project's image (its runtime libraries) with this tree's programs of
--build mounted into it at their own paths, so that what is measured is this
tree, not what the image was built from. Each run's trajectory.csv is compared
byte for byte with `barsim sim`'s, and /dev/shm is checked for anything of the
runs left after them; either failing fails the benchmark.

Usage: bench/compose_benchmark.py [--image barsim:compose-test] [--build build/ci]
                                  [--rounds 3] [--steps 30000] [--domain 221]
Needs podman or docker, and the image (test_compose builds barsim:compose-test;
`docker-compose -f docker/docker-compose.yml build` makes barsim:latest).
"""
import argparse
import filecmp
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
SCENARIO = SOURCE / "scenarios" / "experiment.toml"
SETUPS = {"cyclone": ("cyclone", "loopback"), "fastdds": ("fastdds", "loopback"), "fastdds-shm": ("fastdds", "shm")}
# The processes of a run, in the order docker-compose.yml starts them.
ROLES = [("recorder", "barsim-recorder", ["--out", "/out"]), ("agent1", "barsim-uav-agent", ["--vehicle", "1"]),
         ("agent2", "barsim-uav-agent", ["--vehicle", "2"]), ("plant", "barsim-plant", []),
         ("supervisor", "barsim-supervisor", [])]
TIMEOUT = 300  # s, for a whole run
# podman's settings on the project's machines (no default ulimits: the sandbox refuses raising them).
ENV = dict(os.environ, CONTAINERS_CONF=str(SOURCE / "docker" / "podman" / "containers.conf"))


def engine():
    for name in ("podman", "docker"):
        if shutil.which(name):
            return name
    raise SystemExit("compose_benchmark: neither podman nor docker is installed")


def fastdds_files():
    return {p.name for p in Path("/dev/shm").iterdir() if p.name.startswith(("fastrtps_", "fast_datasharing_"))}


def mounts(build):
    """The tree and the build, read-only at their own paths (the programs' RPATH and configuration directory)."""
    trees = [SOURCE] + ([] if build.is_relative_to(SOURCE) else [build])
    return [option for tree in trees for option in ("-v", f"{tree}:{tree}:ro")]


def run_once(tool, args, setup, domain, out):
    """The plant's steps/s of one run in containers; its trajectory lands in out."""
    dds, config = SETUPS[setup]
    names = [f"barsim-bench-{role}-{domain}" for role, _, _ in ROLES]
    bin_dir = Path(args.build).resolve() / "bin"
    try:
        for (role, program, extra), name in zip(ROLES, names):
            subprocess.run([tool, "run", "-d", "--name", name, "--network", "host", "--ipc", "host", "--pid", "host",
                            *mounts(Path(args.build).resolve()),
                            "-v", f"{out}:/out", "--user", "0", "--entrypoint", str(bin_dir / program), args.image,
                            str(SCENARIO), "--domain", str(domain), "--dds", dds, "--dds-config", config,
                            "--duration", str(args.steps * 0.01), *extra],
                           check=True, capture_output=True, text=True, timeout=60, env=ENV)
        status = subprocess.run([tool, "wait", names[-1]], capture_output=True, text=True, timeout=TIMEOUT, env=ENV)
        deadline = time.monotonic() + 60
        for name in names[:-1]:
            subprocess.run([tool, "wait", name], capture_output=True, timeout=max(1, deadline - time.monotonic()), env=ENV)
        plant = subprocess.run([tool, "logs", names[3]], capture_output=True, text=True, timeout=30, env=ENV)
        if status.stdout.strip() != "0":
            raise SystemExit(f"the supervisor exited {status.stdout.strip()} ({setup}):\n{plant.stdout}{plant.stderr}")
        match = re.search(r"in ([0-9.]+) s wall: ([0-9.]+) steps/s", plant.stdout + plant.stderr)
        if not match:
            raise SystemExit(f"no rate in the plant's output ({setup}):\n{plant.stdout}{plant.stderr}")
        return float(match.group(2))
    finally:
        subprocess.run([tool, "rm", "-f", *names], capture_output=True, timeout=120, env=ENV)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--image", default="barsim:compose-test")
    parser.add_argument("--build", default=str(SOURCE / "build" / "ci"), help="the build tree whose programs run")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=30000)
    parser.add_argument("--domain", type=int, default=221)
    args = parser.parse_args()
    tool = engine()
    before = fastdds_files()
    with tempfile.TemporaryDirectory(prefix="barsim-compose-bench-") as work:
        reference = Path(work) / "sim"
        subprocess.run([str(Path(args.build) / "bin" / "barsim"), "sim", str(SCENARIO), "--out", str(reference),
                        "--duration", str(args.steps * 0.01), "--no-plots", "--quiet"], check=True, timeout=TIMEOUT)
        rates = {setup: [] for setup in SETUPS}
        for r in range(args.rounds):
            for k, setup in enumerate(SETUPS):
                out = Path(work) / f"{setup}-{r}"
                out.mkdir()
                rates[setup].append(run_once(tool, args, setup, args.domain, out))
                if not filecmp.cmp(out / "trajectory.csv", reference / "trajectory.csv", shallow=False):
                    raise SystemExit(f"{setup}, round {r + 1}: trajectory.csv differs from barsim sim's")
            print(f"round {r + 1}: " + ", ".join(f"{s} {rates[s][-1]:.0f}" for s in SETUPS) + " steps/s", flush=True)
    left = fastdds_files() - before
    if left:
        raise SystemExit(f"/dev/shm holds what the runs left: {', '.join(sorted(left))}")
    cyclone = statistics.median(rates["cyclone"])
    print(f"medians of {args.rounds} rounds ({args.steps} steps, each process in a container of its own):")
    for setup, values in rates.items():
        median = statistics.median(values)
        print(f"  {setup:11}: {median:8.0f}  (min {min(values):.0f}, max {max(values):.0f}) steps/s, "
              f"{median / cyclone:.2f} of Cyclone")
    print("every trajectory byte for byte barsim sim's; nothing of the runs left in /dev/shm")


if __name__ == "__main__":
    sys.exit(main())
