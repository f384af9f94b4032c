"""A run knows which run and which scenario it is (docs/reliability.md):
two runs on one domain stay apart, a run id in use is refused with the first
run untouched, and one set of limits holds for the scenario and the wire (a
setpoint the agents would refuse is refused at parse time, a supervisor with
another scenario file before the run starts). Real processes on the loopback
config, each case on both middlewares and each test on its own DDS domain;
every wait bounded, everything started killed by PID
(tests/integration/barsim_testlib.py). Stalled processes are in
test_stalled_process, memory in test_memory."""
import re
import time
import unittest

from barsim_testlib import Processes, binary, on_each_middleware, run, supervisor_run_id, wait_until_recorded
from fault_testlib import FAULTS, LEASE, QUICK, FaultTestCase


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


TwoRunsOnOneDomainOnCyclone, TwoRunsOnOneDomainOnFastdds = on_each_middleware(
    TwoRunsOnOneDomainCases, FaultTestCase, cyclone=0, fastdds=60)
OneValidationOnCyclone, OneValidationOnFastdds = on_each_middleware(OneValidationCases, FaultTestCase,
                                                                    cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
