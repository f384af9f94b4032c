"""Nothing lost when a process stalls (docs/reliability.md; SIGSTOP: a
debugger, a paused container, a suspended laptop): a stalled or frozen
recorder loses no row, a frozen agent or plant rejoins or ends the run
exactly, rows the plant could not keep are never a success, a full disk
fails the run at once, a replacement agent started at once takes over. Each
case on both middlewares, each test on its own DDS domain; every wait
bounded, everything started killed by PID (tests/integration/barsim_testlib.py)."""
import os
import re
import signal
import time
import unittest

from barsim_testlib import Processes, on_each_middleware, read_json, wait_until_recorded
from fault_testlib import FAULTS, LEASE, FaultTestCase, rows


class StalledProcessCases:
    def test_a_stalled_recorder_loses_no_row_and_the_run_pauses_for_it(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(144), out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            self.freeze(started["recorder"])
            self.wait_all(procs, started)
            outputs = {name: procs.output(p) for name, p in started.items()}
        summary = self.assert_complete(out)
        self.assertEqual(summary["rows"], 30001)
        self.assert_same_as_sim(scenario, out)
        self.assertIn("the recorder", outputs["plant"])
        self.assertRegex(outputs["plant"], r"the recorder \d+@\S+ was lost at step \d+: its liveliness lapsed")
        self.assertRegex(outputs["plant"], r"the recorder \d+@\S+ is back at step \d+: sending it the rows from \d+")
        self.assertNotIn("is gone", outputs["recorder"])  # it was frozen: it does not blame the live plant
        kinds = [(i["kind"], i["vehicle"]) for i in summary["incidents"]]
        self.assertEqual(kinds, [("lost", 0), ("rejoined", 0)])

    def test_recorder_freezes_as_long_as_the_lease_lose_no_row(self):
        # A freeze as long as the lease may lapse or not, and the lapse may
        # come and go between two looks of the plant at the recorder's status.
        # Seen in CI and here (2 runs in 38 with one such freeze): the plant's
        # trajectory writer lost the recorder's reader and matched it again,
        # the recorder's status never lapsed for the plant, the rows written
        # in between never came, and the run failed after --rejoin-timeout.
        # Four such freezes in one run, the last near its end, where the plant
        # hands the recording over (seen: the recorder resumed, took the
        # supervisor's lapse for its leaving and left before the plant had its
        # last confirmation; 3 runs in 6). Every row arrives, and the
        # trajectory equals barsim sim's.
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(156), out)
            for rows_before in (200, 9000, 18000, 29000):
                wait_until_recorded(procs, started["recorder"], out, rows_before)
                self.freeze(started["recorder"], LEASE)
            self.wait_all(procs, started)
        summary = self.assert_complete(out)
        self.assertEqual(summary["rows"], 30001)
        self.assertEqual(summary["missing_rows"], [])
        self.assert_same_as_sim(scenario, out)

    def test_a_recorder_stalled_in_a_realtime_run_loses_no_row(self):
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, FAULTS, self.domain(145), out, clock="realtime", common=["--duration", 6])
            wait_until_recorded(procs, started["recorder"], out, 100)
            self.freeze(started["recorder"], 2.0)
            self.wait_all(procs, started)
        summary = self.assert_complete(out)
        self.assertEqual(summary["rows"], 601)

    def test_rows_the_plant_could_not_keep_are_never_a_success(self):
        # Realtime, the recorder away for 5 s (500 states) and the plant
        # keeping only 256: rows are lost, and nobody reports a success. The
        # states sent in the first lease of the freeze may still reach the
        # recorder (its socket holds them); 5 s leaves about 400 that cannot.
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, FAULTS, self.domain(146), out, clock="realtime", common=["--duration", 8],
                                  extra={"plant": ["--recording-buffer", 256]})
            wait_until_recorded(procs, started["recorder"], out, 100)
            self.freeze(started["recorder"], 5.0)
            statuses = {name: procs.wait(p, 60) for name, p in started.items()}
            outputs = {name: procs.output(p) for name, p in started.items()}
        for name in ["plant", "supervisor", "recorder"]:
            self.assertEqual(statuses[name], 1, f"{name}:\n{outputs[name]}")
        # Reported once the recorder is back, and again at the end if more was
        # dropped while it caught up.
        reports = re.findall(r"states (\d+) to (\d+) were dropped before it confirmed them", outputs["plant"])
        self.assertTrue(reports, outputs["plant"])
        first, last = int(reports[0][0]), int(reports[0][1])
        last_dropped = max(int(b) for _, b in reports)
        self.assertGreater(last - first, 20, outputs["plant"])
        self.assertIn("plant: error: plant: the recording is not complete: the plant dropped states of steps",
                      outputs["plant"])
        summary = read_json(out / "summary.json")
        # The recorder writes the run on the plant's last word, which says why.
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertTrue(summary["reason"].startswith("plant: the recording is not complete: the plant dropped states "
                                                     "of steps"), summary["reason"])
        missing = summary["missing_rows"]
        # Rows first-1 .. last need a lost state, unless the recorder had them
        # before the plant knew (its confirmations lag what it has received).
        self.assertGreaterEqual(missing[0][0], first - 1, missing)
        # Every state reported when it came back is missing; of those dropped
        # while it caught up, only the ones it had not received yet.
        self.assertGreaterEqual(missing[-1][1], last, (missing, reports))
        self.assertLessEqual(missing[-1][1], last_dropped, (missing, reports))
        recorded = [int(r["step"]) for r in rows(out / "trajectory.csv")]
        self.assertEqual(len(recorded), summary["rows"])
        self.assertEqual(len(recorded) + sum(b - a + 1 for a, b in missing), 801)  # every row there or listed
        self.assertIn("rows lost", [i["kind"] for i in summary["incidents"]])

    def test_a_killed_recorder_ends_the_run_after_the_rejoin_timeout(self):
        # A recorder that does not come back cannot be replaced mid-run (its
        # rows are in its own directory): the run fails after the timeout.
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(155), out, extra={"plant": ["--rejoin-timeout", 2]})
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started.pop("recorder").pid, signal.SIGKILL)
            killed = time.monotonic()
            self.assertEqual(procs.wait(started["plant"], 30), 1, procs.output(started["plant"]))
            # The 2 s rejoin timeout, not the default 60 s (with room for a loaded machine).
            self.assertLess(time.monotonic() - killed, LEASE + 2 + 8, procs.output(started["plant"]))
            plant = procs.output(started["plant"])
            for name in ["agent1", "agent2", "supervisor"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
        self.assertRegex(plant, r"plant: the recorder was lost at step \d+ and did not come back within 2 s "
                                r"\(--rejoin-timeout\): rows from \d+ on are not recorded")
        self.assertFalse((out / "summary.json").exists())

    def test_a_frozen_agent_rejoins_and_the_run_stays_exact(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(147), out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            self.freeze(started["agent2"])
            self.wait_all(procs, started)
            outputs = {name: procs.output(p) for name, p in started.items()}
        summary = self.assert_complete(out)
        self.assert_same_as_sim(scenario, out)
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 2), ("rejoined", 2)])
        self.assertIn(f"agent {started['agent2'].pid}@", summary["incidents"][1]["message"])  # the same agent
        self.assertIn("the plant gave vehicle 2 back", outputs["agent2"])
        self.assertIn("rejoined at step", outputs["agent2"])
        self.assertNotIn("is gone", outputs["agent2"])  # it was frozen: it does not blame the live plant

    def test_a_frozen_plant_that_resumes_after_the_others_left_ends_at_once(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(148), out)
            plant = started.pop("plant")
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(plant.pid, signal.SIGSTOP)
            try:
                for name, p in started.items():  # the others notice the plant's lease lapse and leave
                    self.assertEqual(procs.wait(p, 30), 1, f"{name}:\n{procs.output(p)}")
                    self.assertRegex(procs.output(p), rf"the plant \({plant.pid}@\S+\) is gone")
            finally:
                os.kill(plant.pid, signal.SIGCONT)
            resumed = time.monotonic()
            self.assertEqual(procs.wait(plant, 30), 1, procs.output(plant))
            self.assertLess(time.monotonic() - resumed, 2 * LEASE + 3.0, procs.output(plant))
            self.assertRegex(procs.output(plant), r"plant: error: plant: (stopping because|the supervisor)")
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertTrue(summary["reason"].startswith("the plant"), summary["reason"])

    def test_a_recorder_whose_disk_is_full_fails_and_the_plant_ends_the_run_at_once(self):
        """trajectory.csv on a full disk (a link to /dev/full, where every
        write fails with ENOSPC): the recorder fails at its first flush,
        before confirming a row it could not keep, and the plant ends the run
        without waiting --step-timeout (20 s here) for confirmations that
        cannot come (a CI run of the frozen-plant test above waited its 5 s
        so, after its recorder failed while the plant was stopped)."""
        scenario, out = self.long_scenario(), self.tmp / "out"
        out.mkdir()
        (out / "trajectory.csv").symlink_to("/dev/full")
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(158), out, step_timeout=20)
            recorder, plant = started["recorder"], started["plant"]
            self.assertEqual(procs.wait(recorder, 60), 1, procs.output(recorder))
            failed_at = time.monotonic()
            self.assertIn(f"cannot write {out / 'trajectory.csv'}: No space left on device", procs.output(recorder))
            self.assertEqual(procs.wait(plant, 60), 1, procs.output(plant))
            took, said = time.monotonic() - failed_at, procs.output(plant)
            for name in ("agent1", "agent2", "supervisor"):
                self.assertEqual(procs.wait(started[name], 30), 1, f"{name}:\n{procs.output(started[name])}")
        self.assertLess(took, 2 * LEASE + 3.0, f"{took:.1f} s:\n{said}")
        self.assertRegex(said, r"plant: the recorder confirmed rows 0 to -1 of \d+ and failed")
        self.assertIn("stopping because recorder failed: ", said)

    def test_a_replacement_agent_started_at_once_takes_over(self):
        # A service manager restarting a dead agent immediately: the new one
        # waits for the dead one's lease instead of being refused.
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(149), out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            killed = started.pop("agent2")
            os.kill(killed.pid, signal.SIGKILL)
            started["agent2b"] = procs.start("agent2b", self.node_args("barsim-uav-agent", scenario, self.domain(149),
                                                                        "--vehicle", 2))
            self.wait_all(procs, started)
            replacement = procs.output(started["agent2b"])
        self.assertNotIn("refused", replacement)
        summary = self.assert_complete(out)
        self.assert_same_as_sim(scenario, out)
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 2), ("rejoined", 2)])
        self.assertIn(f"agent {started['agent2b'].pid}@", summary["incidents"][1]["message"])


StalledProcessOnCyclone, StalledProcessOnFastdds = on_each_middleware(StalledProcessCases, FaultTestCase,
                                                                      cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
