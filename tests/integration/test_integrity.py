"""A run never ends as a success with wrong or partial data (docs/reliability.md):
runs that know who they are (two runs on one domain stay apart), nothing lost
when a process stalls (SIGSTOP: a debugger, a paused container, a suspended
laptop), a replacement agent started at once, one set of limits for the
scenario and the wire, bounded memory, and a run directory that says what
every process applied and refused. Real processes on the loopback config,
each test on its own DDS domain; every wait bounded, everything started is
killed by PID on every path (tests/integration/barsim_testlib.py)."""
import csv
import filecmp
import os
import re
import signal
import subprocess
import time
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, ProcessTestCase, Processes, binary, on_each_middleware,
                            read_json, run, supervisor_run_id, wait_for_text, wait_until_recorded)

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
QUICK = INTEGRATION_SCENARIOS / "quick.toml"
LEASE = 1.0    # the default --liveliness-lease [s]
FREEZE = 3.0   # how long a process is stopped: well past the lease


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def rss_mib(pid):
    """A process's resident memory [MiB] from /proc (0 once it is gone)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except (FileNotFoundError, ProcessLookupError):
        pass
    return 0.0


class IntegrityTestCase(ProcessTestCase):
    def long_scenario(self, steps=30000):
        return self.write_scenario("long.toml", FAULTS.read_text().replace("duration = 20.0",
                                                                            f"duration = {steps / 100}"))

    def assert_complete(self, out, status="completed"):
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], status)
        table = rows(out / "trajectory.csv")
        self.assertEqual(len(table), summary["rows"])
        self.assertEqual([int(r["step"]) for r in table], list(range(summary["steps"] + 1)))
        self.assertEqual(summary["missing_rows"], [])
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


class TwoRunsOnOneDomainCases:
    def test_two_barsim_runs_on_one_domain_stay_apart(self):
        # Same scenario, same domain, at the same time: each run records its
        # own plant only, adopts only its own agents, and equals barsim sim.
        scenario = self.write_scenario("two.toml", QUICK.read_text().replace("duration = 8.0", "duration = 60.0"))
        outs = [self.tmp / "a", self.tmp / "b"]
        with Processes(self.tmp) as procs:
            launchers = [procs.start(out.name, self.barsim_run(scenario, out, self.domain(140), "--no-plots"))
                         for out in outs]
            for launcher in launchers:
                self.assertEqual(procs.wait(launcher, 180), 0, procs.output(launcher))
            printed = [re.search(rf"barsim run: run (\S+) on domain {self.domain(140)}", procs.output(p)).group(1)
                       for p in launchers]
        self.assertNotEqual(printed[0], printed[1])
        for out, run_id in zip(outs, printed):
            summary = self.assert_complete(out)
            self.assertEqual(summary["run_id"], run_id)
            self.assertEqual(summary["incidents"], [])
            self.assertEqual(summary["rejected_commands"], 0)
            self.assertEqual(summary["rejected"], [])
            for log in (out / "logs").iterdir():
                self.assertIn(f"run {run_id}", log.read_text(), log.name)  # every process took part in its own run
            self.assert_same_as_sim(scenario, out)

    def test_a_process_without_a_run_id_refuses_when_it_sees_two_runs(self):
        with Processes(self.tmp) as procs:
            supervisors = [procs.start(f"supervisor{k}", self.node_args("barsim-supervisor", QUICK, self.domain(141),
                                                                        "--no-recorder")) for k in (1, 2)]
            ids = [supervisor_run_id(procs, s) for s in supervisors]
            plant = procs.start("plant", self.node_args("barsim-plant", QUICK, self.domain(141)))
            self.assertEqual(procs.wait(plant, 30), 2, procs.output(plant))
            message = procs.output(plant)
        pids = {run_id: s.pid for run_id, s in zip(ids, supervisors)}
        first, second = sorted(ids)
        self.assertRegex(message, rf"plant: two runs on domain {self.domain(141)}: {first} \(supervisor "
                                  rf"{pids[first]}@\S+\) and {second} \(supervisor {pids[second]}@\S+\); pass --run-id")

    def test_two_runs_started_by_hand_with_their_run_ids_complete_side_by_side(self):
        outs = {"r1": self.tmp / "r1", "r2": self.tmp / "r2"}
        with Processes(self.tmp) as procs:
            started = {}
            for run_id, out in outs.items():
                nodes = self.nodes(procs, QUICK, self.domain(142), out, common=["--run-id", run_id])
                started.update({f"{run_id}-{name}": p for name, p in nodes.items()})
            self.wait_all(procs, started)
        for run_id, out in outs.items():
            summary = self.assert_complete(out)
            self.assertEqual(summary["run_id"], run_id)
            self.assertEqual(summary["incidents"], [])
            self.assert_same_as_sim(QUICK, out)

    def _first_run(self, procs, domain, out, run_id):
        """A lockstep run by hand with run_id, slowed by agent 2 (3 ms an
        answer, the trajectory unchanged) so that it lasts about 6 s;
        returns its processes once it is under way."""
        started = self.nodes(procs, FAULTS, domain, out, order=("plant", "agent1", "supervisor", "recorder"),
                             common=["--run-id", run_id])
        started["agent2"] = procs.start("agent2", self.node_args("barsim-late-agent", FAULTS, domain, "--vehicle", 2,
                                                                 "--answer-after", 3, "--run-id", run_id))
        wait_until_recorded(procs, started["recorder"], out, 50)
        return started

    def assert_untouched(self, out, run_id):
        """The run is as if alone: its own trajectory, nothing foreign in its summary."""
        summary = self.assert_complete(out)
        self.assertEqual(summary["run_id"], run_id)
        self.assertEqual(summary["incidents"], [])
        self.assertEqual(summary["rejected"], [])
        self.assertEqual(summary["rejected_commands"], 0)
        self.assert_same_as_sim(FAULTS, out)

    def test_a_barsim_run_with_a_run_id_in_use_is_refused_and_the_first_run_is_untouched(self):
        domain, first, second = self.domain(159), self.tmp / "first", self.tmp / "second"
        with Processes(self.tmp) as procs:
            started = self._first_run(procs, domain, first, "taken")
            holder = started["supervisor"].pid
            result = run(self.barsim_run(FAULTS, second, domain, "--run-id", "taken", "--no-plots"), timeout=60)
            self.assertEqual(result.returncode, 2, result)
            self.assertRegex(result.stderr, rf"barsim run: run taken on domain {domain} is taken: its supervisor is "
                                            rf"{holder}@\S+")
            self.assertFalse((second / "summary.json").exists(), "nothing may start")
            self.wait_all(procs, started)
        self.assert_untouched(first, "taken")

    def test_processes_started_by_hand_with_a_run_id_in_use_are_refused_and_the_first_run_is_untouched(self):
        # A second run's five processes, and a plant with another scenario,
        # all with the first run's id: each finds the id taken within its
        # announcement window (the agents after waiting two leases for the
        # agents flying their vehicles, which might be dead) and exits 2
        # naming the run, the domain and who holds it.
        domain, first, second = self.domain(160), self.tmp / "first", self.tmp / "second"
        other = self.write_scenario("other.toml", FAULTS.read_text().replace("kp_x = 2.0", "kp_x = 2.1"))
        with Processes(self.tmp) as procs:
            started = self._first_run(procs, domain, first, "taken")
            holders = {name: started[name].pid for name in ("plant", "agent1", "agent2", "supervisor", "recorder")}
            newcomers = self.nodes(procs, FAULTS, domain, second, common=["--run-id", "taken"])
            newcomers["plant with another scenario"] = procs.start(
                "other-plant", self.node_args("barsim-plant", other, domain, "--run-id", "taken"))
            begin = time.monotonic()
            for name, p in newcomers.items():
                self.assertEqual(procs.wait(p, 30), 2, f"{name}:\n{procs.output(p)}")
            self.assertLess(time.monotonic() - begin, 2 * LEASE + 1.0 + 5.0, procs.every_output())
            said = {name: procs.output(p) for name, p in newcomers.items()}
            self.wait_all(procs, started)
        taken = rf"run taken on domain {domain} is taken"
        self.assertRegex(said["supervisor"], rf"{taken}: its supervisor is {holders['supervisor']}@\S+")
        self.assertRegex(said["plant"], rf"{taken}: its plant is {holders['plant']}@\S+")
        self.assertRegex(said["recorder"], rf"{taken}: its recorder is {holders['recorder']}@\S+")
        for vehicle in (1, 2):
            self.assertRegex(said[f"agent{vehicle}"], rf"{taken}: its vehicle {vehicle} is flown by agent "
                                                      rf"{holders[f'agent{vehicle}']}@\S+ \(still live after 3 s\)")
        self.assertRegex(said["plant with another scenario"],
                         rf"plant: the supervisor of run taken \({holders['supervisor']}@\S+\) runs scenario digest = "
                         r"[0-9a-f]{16}, but this process has scenario digest = [0-9a-f]{16}")
        self.assertFalse((second / "summary.json").exists())
        self.assert_untouched(first, "taken")

    def test_processes_without_a_run_id_join_the_one_run_on_the_domain(self):
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, QUICK, self.domain(143), out,
                                 order=("agent1", "recorder", "plant", "agent2", "supervisor"))
            run_id = supervisor_run_id(procs, started["supervisor"])
            self.wait_all(procs, started)
            for name in ["plant", "agent1", "agent2", "recorder"]:
                self.assertIn(f"run {run_id}", procs.output(started[name]), name)
        self.assertEqual(self.assert_complete(out)["run_id"], run_id)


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
        self.assertTrue(summary["status"].startswith("failed: plant: the recording is not complete: the plant "
                                                     "dropped states of steps"), summary["status"])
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
        self.assertTrue(summary["status"].startswith("failed: the plant"), summary["status"])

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


class OneValidationCases:
    def test_a_setpoint_the_agents_would_refuse_is_refused_at_parse_time(self):
        scenario = self.write_scenario("far.toml", FAULTS.read_text().replace("position = [0.3, 0.0, 0.6]",
                                                                              "position = [1500.0, 0.0, 0.6]"))
        self.assertIn("1500.0", scenario.read_text())
        sim, out = self.tmp / "sim", self.tmp / "run"
        for out, command in ((sim, [binary("barsim"), "sim", str(scenario), "--out", str(sim), "--no-plots"]),
                             (out, self.barsim_run(scenario, out, self.domain(150), "--no-plots"))):
            result = run(command)
            self.assertEqual(result.returncode, 2, result)
            self.assertRegex(result.stderr, r"far\.toml:\d+: timeline\.setpoint\[1\]\.position = \[1500\.0, 0\.0, "
                                            r"0\.6\] is invalid: expected within 1000 m")
            self.assertFalse(out.exists(), "nothing may start")

    def test_a_supervisor_with_another_scenario_file_is_refused_before_the_run_starts(self):
        # The supervisor's copy of the scenario moves setpoint 2; the others'
        # copies do not. Each process compares the scenario digest the
        # supervisor announces with its own file's: they refuse the run before
        # its first step (before: the agents refused setpoint 2 when the run
        # needed it, mid-run), naming both digests, and no row is written.
        # Which of them says it first is a race; every one ends non-zero.
        supervisor = self.write_scenario("faults.toml", FAULTS.read_text().replace("position = [0.3, 0.0, 0.6]",
                                                                                    "position = [0.4, 0.0, 0.6]"))
        # They leave no word in the run (it might be another's that took the
        # id): the supervisor fails once it has waited for them (twice its
        # --startup-timeout).
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, FAULTS, self.domain(151), out, order=("plant", "agent1", "agent2", "recorder"))
            started.update(self.nodes(procs, supervisor, self.domain(151), out, order=("supervisor",),
                                      startup_timeout=2))
            statuses = {name: procs.wait(p, 60) for name, p in started.items()}
            outputs = {name: procs.output(p) for name, p in started.items()}
        mismatch = (r": the supervisor of run \S+ \(\d+@\S+\) runs scenario digest = [0-9a-f]{16}, but this process "
                    r"has scenario digest = [0-9a-f]{16}: start every process with the same scenario and options")
        for name in ("plant", "agent1", "agent2", "recorder"):
            self.assertEqual(statuses[name], 2, outputs[name])
            self.assertRegex(outputs[name], mismatch)
        self.assertEqual(statuses["supervisor"], 1, outputs["supervisor"])
        self.assertFalse((out / "summary.json").exists(), "no step may run")


class BoundedMemoryTest(IntegrityTestCase):
    def test_sim_refuses_a_control_period_below_the_limit(self):
        scenario = self.write_scenario("fine.toml", QUICK.read_text().replace("control_period = 0.01",
                                                                              "control_period = 1e-9"))
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(self.tmp / "out"), "--duration", "1",
                      "--no-plots"])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("simulation.control_period = 1e-09 is invalid: expected a number in [1e-05, 1]", result.stderr)

    def test_sim_of_two_billion_steps_runs_in_constant_memory(self):
        # --duration 20000000 at 0.01 s: 2e9 steps, the documented limit.
        # A row in the CSV every 10^6 steps; the summary streams.
        scenario = self.write_scenario("long.toml", QUICK.read_text().replace("[simulation]",
                                                                              "[simulation]\nrecord_every = 1000000"))
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            sim = procs.start("sim", [binary("barsim"), "sim", str(scenario), "--out", str(out), "--duration",
                                      "20000000", "--quiet", "--no-plots"])
            time.sleep(2.0)
            early = rss_mib(sim.pid)
            time.sleep(6.0)
            late = rss_mib(sim.pid)
            self.assertIsNone(sim.poll(), procs.output(sim))
            os.kill(sim.pid, signal.SIGINT)
            self.assertEqual(procs.wait(sim, 30), 130, procs.output(sim))
        self.assertGreater(early, 0.0)
        self.assertLess(late - early, 1.0, f"RSS grew from {early:.1f} to {late:.1f} MiB")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "interrupted")
        self.assertGreater(summary["steps"], 1_000_000)



class RunMemoryCases:
    def _recorder_peak(self, steps, domain):
        """The recorder's peak memory [MiB] over a lockstep run of steps, watched from /proc."""
        scenario = self.write_scenario(f"run{steps}.toml", QUICK.read_text().replace("duration = 8.0",
                                                                                    f"duration = {steps / 100}"))
        out = self.tmp / f"out{steps}"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out)
            recorder, peak = started["recorder"], 0.0
            deadline = time.monotonic() + 300
            while recorder.poll() is None and time.monotonic() < deadline:
                peak = max(peak, rss_mib(recorder.pid))
                time.sleep(0.05)
            self.wait_all(procs, started, timeout=300)
        self.assertEqual(self.assert_complete(out)["rows"], steps + 1)
        return peak

    def test_the_recorders_memory_does_not_grow_with_the_run(self):
        # Both runs are long enough for the recorder to hold a full recording
        # window of states (the plant runs at most 8192 states ahead of it);
        # 60,000 more rows at the 117 B a row that a per-row summary costs
        # would be 6.7 MiB more.
        short, long = self._recorder_peak(20000, self.domain(152)), self._recorder_peak(80000, self.domain(153))
        self.assertLess(long - short, 2.0, f"{short:.1f} MiB for 20,000 steps, {long:.1f} MiB for 80,000")

    def test_barsim_run_reports_each_processes_peak_memory(self):
        out = self.tmp / "out"
        result = run(self.barsim_run(QUICK, out, self.domain(154), "--quiet", "--no-plots"))
        self.assertEqual(result.returncode, 0, result)
        processes = read_json(out / "summary.json")["processes"]
        self.assertEqual(set(processes), {"plant", "agent 1", "agent 2", "supervisor", "recorder"})
        for name, p in processes.items():
            self.assertEqual(p["exit_status"], 0, name)
            self.assertGreater(p["max_rss_mib"], 1.0, name)
            self.assertLess(p["max_rss_mib"], 64.0, name)


TwoRunsOnOneDomainOnCyclone, TwoRunsOnOneDomainOnFastdds = on_each_middleware(
    TwoRunsOnOneDomainCases, IntegrityTestCase, cyclone=0, fastdds=60)
StalledProcessOnCyclone, StalledProcessOnFastdds = on_each_middleware(StalledProcessCases, IntegrityTestCase,
                                                                      cyclone=0, fastdds=60)
OneValidationOnCyclone, OneValidationOnFastdds = on_each_middleware(OneValidationCases, IntegrityTestCase,
                                                                    cyclone=0, fastdds=60)
RunMemoryOnCyclone, RunMemoryOnFastdds = on_each_middleware(RunMemoryCases, IntegrityTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
