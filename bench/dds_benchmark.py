#!/usr/bin/env python3
"""Measures, in one run and on the project's loopback Cyclone config:
  - ddsperf ping-pong round trips per second: one ping, one pong, in listener
    mode (ddsperf's default; the reference of the target below) and in waitset mode;
  - ddsperf with one ping and two pongs, samples of a SystemState's size (520 bytes):
    the DDS exchange of one lockstep step (the plant's state to both agents,
    both answers back) with nothing else, the ceiling for barsim;
  - barsim run lockstep steps per second on the experiment scenario (the
    plant's own measure, recorder and supervisor included), in the
    configurations --setups names (all by default):
      cyclone      every process on Cyclone (--dds-config loopback);
      fastdds      every process on Fast DDS over UDP (config/fastdds-loopback.xml);
      fastdds-shm  every process on Fast DDS over shared memory, data sharing
                   on the plant's state (--dds-config shm, config/fastdds-shm.xml);
      mixed        the plant and agent 1 on Fast DDS, the others on Cyclone (loopback);
      mixed-shm    the same under --dds-config shm: the plant and agent 1 share
                   memory, the others are on the loopback's UDP;
      secure       every process on Cyclone with DDS Security (barsim run --secure,
                   docs/security.md);
  - with --iceoryx, ddsperf's two pongs with a fixed-size sample (-T K256, 256 B,
    which Cyclone can carry over its shared memory) on UDP and on iceoryx:
    a RouDi daemon (iox-roudi, Debian package iceoryx) runs for the whole
    benchmark and the second ddsperf uses the loopback configuration with
    SharedMemory enabled. (barsim itself does not run on Debian's Cyclone
    with iceoryx: docs/performance.md, "Shared memory".)
and prints them and their ratios. Targets: Cyclone steps/s >= 0.5 x the
ddsperf (default mode) round-trip rate; Fast DDS steps/s >= 0.8 x Cyclone's
(on UDP and on shared memory).

The measurements are interleaved over --rounds rounds, so that the load on
the machine (a shared VM varies by +-15 % within minutes) affects all alike,
and the medians are compared; the spread of each is printed too.

Usage: bench/dds_benchmark.py [--bin build/release/bin] [--seconds 6] [--steps 20000] [--rounds 5]
                              [--setups cyclone,fastdds-shm,...] [--iceoryx]
"""
import argparse
import contextlib
import getpass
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
# Cyclone's loopback configuration with its shared memory (iceoryx) on, for ddsperf.
ICEORYX_CONFIG = CONFIG.read_text().replace("</General>", """</General>
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>""")
MIXED = ["--dds-for", "plant=fastdds", "--dds-for", "agent1=fastdds"]
# The middlewares and configuration of barsim run: --dds, --dds-config (a name of config/), then
# the other arguments (--dds-for ROLE=IMPL, --secure).
SETUPS = {"cyclone": ("cyclone", "loopback", []), "fastdds": ("fastdds", "loopback", []),
          "fastdds-shm": ("fastdds", "shm", []), "mixed": ("cyclone", "loopback", MIXED),
          "mixed-shm": ("cyclone", "shm", MIXED), "secure": ("cyclone", "loopback", ["--secure"])}
STATE_BYTES = 520  # sizeof(barsim_msg_SystemState)


def ddsperf_rounds(seconds, domain, mode, pongs=1, size=None, prefix=(), config=CONFIG, topic=None):
    """Rounds per second of ddsperf ping against `pongs` ddsperf pongs: the
    ping sends the next sample once every pong has answered the last one.
    prefix: a command each ddsperf runs under (e.g. chrt -b 0); topic:
    ddsperf's -T (its default KS when None)."""
    env = dict(os.environ, CYCLONEDDS_URI=config.as_uri())
    prefix = [*prefix, "ddsperf", *(["-T", topic] if topic else [])]
    started = [subprocess.Popen([*prefix, "-D", str(seconds + 4), "-i", str(domain), "pong", mode],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                                start_new_session=True) for _ in range(pongs)]
    try:
        time.sleep(0.5)
        ping = [*prefix, "-D", str(seconds), "-i", str(domain), "ping"] + (["size", str(size)] if size else []) + [mode]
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


def barsim_steps(binaries, steps, domain, setup):
    """Lockstep steps per second of barsim run (the plant's own measure, from
    its first state to its last), with the middlewares and configuration of SETUPS[setup]."""
    dds, config, extra = SETUPS[setup]
    with tempfile.TemporaryDirectory(prefix="barsim-bench-") as out:
        duration = steps * 0.01
        result = subprocess.run([str(binaries / "barsim"), "run", str(SOURCE / "scenarios" / "experiment.toml"),
                                 "--out", out, "--domain", str(domain), "--dds", dds, "--dds-config", config,
                                 *extra, "--duration", str(duration), "--quiet", "--no-plots"],
                                capture_output=True, text=True, timeout=600, start_new_session=True)
        if result.returncode != 0:
            raise SystemExit(f"barsim run failed:\n{result.stdout}\n{result.stderr}")
        plant = (Path(out) / "logs" / "plant.log").read_text()
        match = re.search(r"in ([0-9.]+) s wall: ([0-9.]+) steps/s", plant)
        if not match:
            raise SystemExit(f"no rate in the plant's log:\n{plant}")
        return float(match.group(2))


class Roudi:
    """iceoryx's RouDi daemon (iox-roudi) for Cyclone's shared memory, and
    ICEORYX_CONFIG in a file; stopped by its PID with SIGINT when the
    benchmark ends. Its shared memory (/dev/shm/iceoryx_mgmt and one segment
    named after the user, 210 MB) is removed after it exits: it does not
    always remove it itself (seen when it ran in the benchmark's network
    namespace), and no other RouDi can be using it (one would have made this
    one exit at start); so are the files its dead clients left in /tmp."""

    def __enter__(self):
        self.dir = tempfile.TemporaryDirectory(prefix="barsim-bench-iceoryx-")
        self.config = Path(self.dir.name) / "cyclonedds-iceoryx.xml"
        self.config.write_text(ICEORYX_CONFIG)
        self.process = subprocess.Popen(["iox-roudi"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True)
        time.sleep(1.0)
        if self.process.poll() is not None:
            raise SystemExit(f"iox-roudi exited ({self.process.returncode}): is another RouDi running?")
        return self

    def __exit__(self, *exc):
        self.process.send_signal(signal.SIGINT)
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        for segment in ("iceoryx_mgmt", getpass.getuser()):
            (Path("/dev/shm") / segment).unlink(missing_ok=True)
        # Each ddsperf on iceoryx leaves /tmp/iceoryx_rt_<pid>_<n> and its .lock (killed or not).
        for left in Path("/tmp").glob("iceoryx_rt_*"):
            if not Path(f"/proc/{left.name.split('_')[2]}").exists():
                left.unlink(missing_ok=True)
        self.dir.cleanup()
        return False


def spread(values):
    return f"{statistics.median(values):8.0f}  (min {min(values):.0f}, max {max(values):.0f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(SOURCE / "build" / "release" / "bin"))
    parser.add_argument("--seconds", type=int, default=6, help="ddsperf run length per measurement")
    parser.add_argument("--steps", type=int, default=20000, help="barsim lockstep steps per round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--domain", type=int, default=150)
    parser.add_argument("--setups", default=",".join(SETUPS),
                        help=f"the barsim run configurations, comma-separated, of {', '.join(SETUPS)}")
    parser.add_argument("--iceoryx", action="store_true",
                        help="also ddsperf's two pongs of 256 B on UDP and on Cyclone's shared memory (iox-roudi)")
    args = parser.parse_args()
    setups = [s for s in args.setups.split(",") if s]
    if unknown := sorted(set(setups) - set(SETUPS)):
        parser.error(f"--setups: unknown {', '.join(unknown)}; expected some of {', '.join(SETUPS)}")
    if "cyclone" not in setups:
        parser.error("--setups must include cyclone: the ratios are to it")
    with Roudi() if args.iceoryx else contextlib.nullcontext() as roudi:
        measure(args, setups, roudi)


def measure(args, setups, roudi):
    listener, waitset, two_pongs, k256_udp, k256_iox = [], [], [], [], []
    steps = {setup: [] for setup in setups}
    for r in range(args.rounds):
        domain = args.domain + (len(setups) + 5) * r  # ddsperf, the setups, two pongs, waitset, two on K256
        listener.append(ddsperf_rounds(args.seconds, domain, "listener"))
        for k, setup in enumerate(setups):
            steps[setup].append(barsim_steps(Path(args.bin), args.steps, domain + 1 + k, setup))
        two_pongs.append(ddsperf_rounds(args.seconds, domain + 1 + len(setups), "listener", pongs=2, size=STATE_BYTES))
        waitset.append(ddsperf_rounds(args.seconds, domain + 2 + len(setups), "waitset"))
        if roudi:
            k256_udp.append(ddsperf_rounds(args.seconds, domain + 3 + len(setups), "listener", pongs=2, topic="K256"))
            k256_iox.append(ddsperf_rounds(args.seconds, domain + 4 + len(setups), "listener", pongs=2, topic="K256",
                                           config=roudi.config))
        print(f"round {r + 1}: ddsperf listener {listener[-1]:.0f} rt/s, waitset {waitset[-1]:.0f} rt/s, "
              f"two pongs {two_pongs[-1]:.0f} rounds/s" +
              (f" (K256: {k256_udp[-1]:.0f} on UDP, {k256_iox[-1]:.0f} on iceoryx)" if roudi else "") + "; barsim " +
              ", ".join(f"{setup} {steps[setup][-1]:.0f}" for setup in setups) + " steps/s", flush=True)
    rt, rate = statistics.median(listener), statistics.median(steps["cyclone"])
    print(f"medians of {args.rounds} rounds:")
    print(f"  ddsperf ping-pong (listener, default):        {spread(listener)} round trips/s")
    print(f"  ddsperf ping-pong (waitset):                  {spread(waitset)} round trips/s")
    print(f"  ddsperf one ping, two pongs, {STATE_BYTES} B (listener): {spread(two_pongs)} rounds/s")
    if roudi:
        print(f"  ddsperf one ping, two pongs, K256, UDP:        {spread(k256_udp)} rounds/s")
        print(f"  ddsperf one ping, two pongs, K256, iceoryx:    {spread(k256_iox)} rounds/s")
    for setup in setups:
        print(f"  barsim run lockstep, {setup:11} ({args.steps} steps): {spread(steps[setup])} steps/s")
    print(f"ratio steps / round trips: {rate / rt:.2f} (listener), {rate / statistics.median(waitset):.2f} (waitset); "
          f"target >= 0.50 (listener): {'met' if rate >= 0.5 * rt else 'NOT met'}")
    limit = statistics.median(two_pongs)
    print(f"barsim / the same exchange in ddsperf (two pongs): {rate / limit:.2f}")
    for setup in setups:
        if setup == "cyclone":
            continue
        ratio = statistics.median(steps[setup]) / rate
        target = (f", target >= 0.80: {'met' if ratio >= 0.8 else 'NOT met'}" if setup.startswith("fastdds") else "")
        print(f"{setup} / Cyclone: {ratio:.2f}{target}; / the two-pong UDP limit: "
              f"{statistics.median(steps[setup]) / limit:.2f}")


if __name__ == "__main__":
    sys.exit(main())
