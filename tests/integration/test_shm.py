"""Runs on shared memory (--dds-config shm, config/fastdds-shm.xml): every
process on Fast DDS over its shared-memory transport with data sharing, a
mixed run (the plant and agent 1 on Fast DDS sharing memory, the others on
Cyclone's UDP) and every process on Cyclone (config/cyclonedds-shm.xml, the
loopback's UDP) give the trajectory of barsim sim byte for byte; the
processes really map shared memory (transport segments and the state's
data-sharing pool) and leave none of it behind when they exit; and after an
agent is killed with SIGKILL mid-run, the next run on the same domain gives
the trajectory of sim and, once it has ended, no segment of the dead run is
left. Segments are told apart by what the run's own processes map
(/proc/PID/maps), never by /dev/shm as a whole, where other runs of the
machine may live. Each test has its own DDS domain id (61-75), bounds every
wait and kills what it started."""
import filecmp
import os
import signal
import time
import unittest
from pathlib import Path

from barsim_testlib import (INTEGRATION_SCENARIOS, NODES, SCENARIOS, Processes, TempDirTestCase, binary, node_args,
                            read_json, run, wait_until_recorded)
from fault_testlib import FaultTestCase

QUICK = INTEGRATION_SCENARIOS / "quick.toml"
EXPERIMENT = SCENARIOS / "experiment.toml"
SHM = Path("/dev/shm")
# Fast DDS's shared memory: the transport's segments and port files, and data-sharing pools.
FASTDDS_PREFIXES = ("fastrtps_", "sem.fastrtps_", "fast_datasharing_", "sem.fast_datasharing_")


def barsim_run(scenario, out, domain, *extra, dds="fastdds"):
    return [binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", str(domain), "--dds", dds,
            "--dds-config", "shm", "--quiet", "--no-plots", *map(str, extra)]


def fastdds_segments():
    """The names of Fast DDS's files in /dev/shm now."""
    return {p.name for p in SHM.iterdir() if p.name.startswith(FASTDDS_PREFIXES)}


def mapped_segments(pid):
    """The files of /dev/shm that process pid maps (its /proc/PID/maps)."""
    names = set()
    for line in Path(f"/proc/{pid}/maps").read_text().splitlines():
        path = line.split(maxsplit=5)[5] if len(line.split(maxsplit=5)) == 6 else ""
        if path.startswith("/dev/shm/"):
            names.add(path[len("/dev/shm/"):].removesuffix(" (deleted)"))
    return names


def children(launcher):
    return [int(pid) for pid in Path(f"/proc/{launcher.pid}/task/{launcher.pid}/children").read_text().split()]


def child(launcher, program, *args):
    for pid in children(launcher):
        argv = Path(f"/proc/{pid}/cmdline").read_text().split("\0")
        if argv[0].endswith(program) and all(a in argv for a in args):
            return pid
    raise AssertionError(f"barsim run has no child {program} {' '.join(args)}")


class ShmTest(TempDirTestCase):
    def assert_run_is_sim(self, scenario, out, duration=None):
        sim = self.tmp / f"sim-{out.name}"
        extra = ["--duration", str(duration)] if duration else []
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "the trajectory differs from barsim sim")

    def run_watching_segments(self, args, out, rows=100, timeout=180):
        """Runs barsim run (args) to its end; returns its exit status and, by
        child PID, the Fast DDS files of /dev/shm each child mapped once
        `rows` rows were recorded."""
        with Processes(self.tmp) as procs:
            launcher = procs.start(f"launcher-{out.name}", args)
            wait_until_recorded(procs, launcher, out, rows)
            mapped = {pid: {n for n in mapped_segments(pid) if n.startswith(FASTDDS_PREFIXES)}
                      for pid in children(launcher)}
            status = procs.wait(launcher, timeout)
            self.assertEqual(status, 0, procs.output(launcher))
        return mapped

    def test_every_process_on_shared_memory_gives_the_trajectory_of_sim_and_leaves_no_segment(self):
        before = fastdds_segments()
        out = self.tmp / "run"
        mapped = self.run_watching_segments(barsim_run(EXPERIMENT, out, 61, "--duration", 12), out, rows=300)
        self.assert_run_is_sim(EXPERIMENT, out, duration=12)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertEqual({p["dds"] for p in summary["processes"].values()}, {"fastdds"})
        self.assertEqual(len(mapped), 5)
        for pid, names in mapped.items():
            self.assertTrue(any(n.startswith("fastrtps_") for n in names), f"process {pid} maps no SHM segment")
        # The plant's state is shared from its writer's pool: every process maps a data-sharing segment.
        every = set().union(*mapped.values())
        self.assertTrue(any(n.startswith("fast_datasharing_") for n in every), every)
        self.assertEqual(every & fastdds_segments() - before, set(), "segments left after the run")

    def test_a_mixed_run_on_shared_memory_gives_the_trajectory_of_sim(self):
        out = self.tmp / "mixed"
        mapped = self.run_watching_segments(barsim_run(QUICK, out, 62, "--dds-for", "plant=fastdds", "--dds-for",
                                                       "agent1=fastdds", dds="cyclone"), out, rows=20)
        self.assert_run_is_sim(QUICK, out)
        summary = read_json(out / "summary.json")
        self.assertEqual({name for name, p in summary["processes"].items() if p["dds"] == "fastdds"},
                         {"plant", "agent 1"})
        self.assertEqual(sum(1 for names in mapped.values() if names), 2, mapped)  # the Cyclone ones map none

    def test_every_process_on_cyclone_under_shm_stays_on_udp_and_gives_the_trajectory_of_sim(self):
        out = self.tmp / "cyclone"
        mapped = self.run_watching_segments(barsim_run(QUICK, out, 64, dds="cyclone"), out, rows=20)
        self.assert_run_is_sim(QUICK, out)
        self.assertEqual({p["dds"] for p in read_json(out / "summary.json")["processes"].values()}, {"cyclone"})
        self.assertEqual(set().union(*mapped.values()), set())  # config/cyclonedds-shm.xml: the loopback's UDP

    def test_after_an_agent_is_killed_the_next_run_is_undisturbed_and_the_dead_runs_segments_go(self):
        before = fastdds_segments()
        dead_out, dead_segments = self.tmp / "dead", set()
        with Processes(self.tmp) as procs:
            launcher = procs.start("dead-run", barsim_run(EXPERIMENT, dead_out, 63, "--duration", 30))
            wait_until_recorded(procs, launcher, dead_out, 200)
            for pid in children(launcher):
                dead_segments |= {n for n in mapped_segments(pid) if n.startswith(FASTDDS_PREFIXES)}
            victim = child(launcher, "barsim-uav-agent", "--vehicle", "2")
            os.kill(victim, signal.SIGKILL)
            self.assertEqual(procs.wait(launcher, 60), 1, procs.output(launcher))
        self.assertEqual(read_json(dead_out / "summary.json")["status"], "failed")
        dead_segments -= before
        self.assertTrue(dead_segments)
        out = self.tmp / "next"
        self.run_watching_segments(barsim_run(QUICK, out, 63), out, rows=20)
        self.assert_run_is_sim(QUICK, out)
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")
        deadline = time.monotonic() + 5
        while dead_segments & fastdds_segments() and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertEqual(dead_segments & fastdds_segments(), set(), "segments of the dead run are left")



class ReplacementOnShmTest(FaultTestCase):
    dds = "fastdds"

    def node_args(self, program, scenario, domain, *args, **kw):
        """A node's arguments on Fast DDS under --dds-config shm."""
        argv = node_args(program, scenario, domain, *args, dds="fastdds", **kw)
        argv[argv.index("--dds-config") + 1] = "shm"
        return argv

    def test_an_agent_replaced_mid_run_takes_over_and_the_run_is_exact(self):
        # The killed agent's ports are removed as dead (shm_segments.hpp)
        # while the live plant still maps the one it sent to; the
        # replacement, which may get the same participant index and so the
        # same port, must hear the plant all the same.
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = {name: procs.start(name, self.node_args(program, scenario, 65, *args,
                                                              *([out] if name == "recorder" else [])))
                       for name, (program, *args) in NODES.items()}
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started.pop("agent2").pid, signal.SIGKILL)
            time.sleep(1.5)  # its files older than the cleanup's 1 s, so that the replacement's start removes them
            started["agent2b"] = procs.start("agent2b", self.node_args("barsim-uav-agent", scenario, 65,
                                                                        "--vehicle", 2))
            self.wait_all(procs, started)
        summary = self.assert_complete(out)
        self.assert_same_as_sim(scenario, out)
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 2), ("rejoined", 2)])


if __name__ == "__main__":
    unittest.main()
