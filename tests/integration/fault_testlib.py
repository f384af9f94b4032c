"""The base of the tests that run the processes into faults and check what
is left (test_wire_input, test_lost_process, test_faults, test_integrity,
test_stalled_process, test_memory, test_fastdds, test_run_end): scenarios
made long or crowded, a run directory checked whole, a trajectory compared
with barsim sim, a process frozen (SIGSTOP) for a while."""
import csv
import filecmp
import os
import signal
import time

from barsim_testlib import (INTEGRATION_SCENARIOS, ProcessTestCase, Processes, binary, read_json, run,
                            wait_until_recorded)

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
QUICK = INTEGRATION_SCENARIOS / "quick.toml"
LEASE = 1.0                    # the default --liveliness-lease [s]
DETECTION_BOUND = LEASE + 0.5  # docs/reliability.md: a dead process is noticed within the lease
FREEZE = 3.0                   # how long a process is stopped: well past the lease
LONG_STEPS = 30000             # a lockstep run long enough (a few seconds) to kill something in
MAX_EVENTS_OF_A_KIND = 10000   # core/sim/event_limits.hpp: a run's setpoints, and its disturbances


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class FaultTestCase(ProcessTestCase):
    def many_disturbances(self, count):
        """faults.toml with count more disturbances of 1 mN on the bar, all at t = 5 s."""
        return self.write_scenario("many.toml", FAULTS.read_text() + "".join(
            '\n[[timeline.disturbance]]\ntime = 5.0\nduration = 0.1\ntarget = "bar"\nforce = [0.0001, 0.0, 0.0]\n'
            for _ in range(count - 1)))

    def long_scenario(self, duration=LONG_STEPS / 100):
        return self.write_scenario("long.toml", FAULTS.read_text().replace("duration = 20.0",
                                                                            f"duration = {duration}"))

    def assert_complete(self, out, status="completed", reason=None, process=None):
        """The run directory holds a row for every step up to the last one recorded, a distributed run's
        summary says it misses none, and its outcome is status (with this reason and failing process, when
        given)."""
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], status, summary["reason"])
        if reason is not None:
            self.assertEqual(summary["reason"], reason)
        if process is not None:
            self.assertEqual(summary["failed_process"], process)
        table = rows(out / "trajectory.csv")
        self.assertEqual(len(table), summary["rows"])
        self.assertEqual([int(r["step"]) for r in table], list(range(summary["steps"] + 1)))
        self.assertEqual(summary.get("missing_rows", []), [])  # barsim sim's summary has no such key
        return summary

    def assert_same_as_sim(self, scenario, out, *args):
        sim = self.tmp / f"sim-{out.name}"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots", *args])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        f"{out}/trajectory.csv differs from barsim sim")

    def wait_all(self, procs, started, expected=0, timeout=120):
        for name, p in started.items():
            status = procs.wait(p, timeout)
            if status != expected:  # every process's words: the one that failed may not be the one at fault
                others = "\n".join(f"{n}:\n{procs.output(q)}" for n, q in started.items() if n != name)
                self.fail(f"{name} exited {status}, expected {expected}:\n{procs.output(p)}\n{others}")

    def freeze(self, process, seconds=FREEZE):
        os.kill(process.pid, signal.SIGSTOP)
        try:
            time.sleep(seconds)
        finally:
            os.kill(process.pid, signal.SIGCONT)

    def check_a_killed_plant(self, domain):
        """SIGKILL to the plant mid-run: the others exit 1 within the lease,
        naming it, and the recording is whole up to its end."""
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started["plant"].pid, signal.SIGKILL)
            begin = time.monotonic()
            for name in ["agent1", "agent2", "supervisor", "recorder"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
                self.assertRegex(procs.output(started[name]),
                                 rf"the plant \({started['plant'].pid}@\S+\) is gone: its liveliness lapsed")
            self.assertLess(time.monotonic() - begin, DETECTION_BOUND + 1.0)
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertRegex(summary["reason"], rf"^the plant \({started['plant'].pid}@\S+\) is gone")
        self.assertEqual(len(rows(out / "trajectory.csv")), summary["rows"])
        self.assertGreater(summary["rows"], 0)
