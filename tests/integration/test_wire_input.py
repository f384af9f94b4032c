"""Bad input from the wire (docs/reliability.md): a stray publisher
(barsim-inject) sends what a broken bridge would, and a second agent claims
a vehicle; the run refuses it, says so, and stays exact. Each case runs on
Cyclone DDS and on Fast DDS (on_each_middleware), each test on its own DDS
domain, every wait bounded (tests/integration/barsim_testlib.py)."""
import unittest

from barsim_testlib import Processes, on_each_middleware, read_json, run, wait_for_text
from fault_testlib import FAULTS, MAX_EVENTS_OF_A_KIND, FaultTestCase, rows


class WireInputCases:
    """A stray publisher (barsim-inject) sends what a broken bridge would."""

    def _run_with_injection(self, domain, what, scenario=FAULTS):
        out = self.tmp / "out"
        # A run id for everyone: the processes join the run before its
        # supervisor announces it.
        run_id = ["--run-id", f"inject-{domain}"]
        with Processes(self.tmp) as procs:
            inject = procs.start("inject", self.node_args("barsim-inject", scenario, domain, "--what", what, *run_id))
            # The supervisor's grant starts the run: only once the injector
            # sees the plant's states, so that it injects at the step it means.
            started = self.nodes(procs, scenario, domain, out, order=("plant", "agent1", "agent2", "recorder"),
                                 common=run_id)
            wait_for_text(procs, inject, "inject: matched the plant's state writer", 60)
            started.update(self.nodes(procs, scenario, domain, out, order=("supervisor",), common=run_id))
            self.assertEqual(procs.wait(inject, 60), 0, procs.output(inject))
            self.wait_all(procs, started)
            outputs = {name: procs.output(p) for name, p in started.items()}
        summary = self.assert_complete(out, "completed")
        self.assert_same_as_sim(scenario, out)  # refused samples change nothing
        return outputs, summary

    def test_the_plant_rejects_bad_commands_counts_them_and_carries_on(self):
        outputs, summary = self._run_with_injection(self.domain(120), "commands")
        plant = outputs["plant"]
        for reason in ["unknown vehicle id: 7 (expected 1 or 2)",
                       "on another vehicle's topic: vehicle 2's command on barsim/command/1 (expected vehicle 1's)",
                       "not from the assigned agent: vehicle 1's command from incarnation",
                       "non-finite values: vehicle 1's command for step",
                       "implausibly large thrust: vehicle 1's |thrust| = 1e+06 N",
                       "wrong step: vehicle 1's command for step"]:
            self.assertIn(f"rejected a command", plant)
            self.assertIn(reason, plant)
        self.assertIn("6 commands and 0 disturbances rejected", plant)
        self.assertEqual(summary["rejected_commands"], 6)
        # The run directory alone says what was refused, by whom and why.
        rejected = summary["rejected"]
        self.assertEqual(len(rejected), 6, rejected)
        self.assertEqual({(r["by"], r["kind"]) for r in rejected}, {("plant", "command")})
        for reason in ["unknown vehicle id: 7", "on another vehicle's topic", "not from the assigned agent",
                       "non-finite values",
                       "implausibly large thrust", "wrong step"]:
            self.assertTrue(any(r["reason"].startswith(reason) for r in rejected), reason)
        self.assertTrue(summary["timeline_applied"])

    def test_agents_reject_bad_setpoints_and_report_them(self):
        # The run must outlast the samples' way to the agents: the 2000 steps of
        # faults.toml can end in lockstep before the last of the five is taken
        # (seen once in CI: 2 of 5 reported, the run complete and correct).
        outputs, _ = self._run_with_injection(self.domain(121), "setpoints", self.long_scenario())
        for agent in ["agent1", "agent2"]:
            output = outputs[agent]
            self.assertEqual(output.count("rejected setpoint"), 5, output)
            for reason in ["non-finite values", "position 2000 m from the origin (expected within 1000 m)",
                           "pitch 1.55 rad (expected |pitch| <= 1.484 rad, 85 deg)",
                           "setpoint number 3 is not in this run (expected 1 to 2)",
                           "setpoint number 1 was already received"]:
                self.assertIn(reason, output)
            self.assertIn("keeping the previous setpoint", output)
            self.assertIn("5 setpoints rejected", output)
        # The run directory alone says what was refused, by whom and why, and
        # that the run's own setpoints were applied by both agents.
        summary = read_json(self.tmp / "out" / "summary.json")
        rejected = summary["rejected"]
        self.assertEqual(len(rejected), 10, rejected)
        for agent in ["agent 1", "agent 2"]:
            mine = [r for r in rejected if r["by"] == agent]
            self.assertEqual([r["kind"] for r in mine], ["setpoint"] * 5)
            self.assertEqual(sorted(r["sequence"] for r in mine), [1, 2, 2, 2, 3])
        self.assertTrue(summary["timeline_applied"])
        events = rows(self.tmp / "out" / "events.csv")
        self.assertEqual(len([e for e in events if e["kind"] == "rejected"]), 10)
        self.assertEqual({(e["sequence"], e["by"]) for e in events if e["kind"] == "applied"},
                         {("1", "agent 1"), ("1", "agent 2"), ("2", "agent 1"), ("2", "agent 2"), ("1", "plant")})

    def test_the_plant_rejects_bad_disturbances(self):
        outputs, _ = self._run_with_injection(self.domain(122), "disturbances", self.long_scenario())
        plant = outputs["plant"]
        self.assertIn("rejected disturbance 1 (t = 0.11 s): non-finite values", plant)
        self.assertIn("disturbance number 2 is not in this run (expected 1 to 1)", plant)
        self.assertIn("0 commands and 2 disturbances rejected", plant)
        summary = read_json(self.tmp / "out" / "summary.json")
        self.assertEqual([(r["by"], r["kind"], r["sequence"]) for r in summary["rejected"]],
                         [("plant", "disturbance", 1), ("plant", "disturbance", 2)])

    def test_as_many_disturbances_as_a_run_may_have_at_one_instant_run_as_in_sim(self):
        """What the parser accepts the wire carries: as many disturbances as a
        run may have (core/sim/event_limits.hpp), all applied at one step, and
        a report of each (1000 such failed: a writer blocked in the plant's
        delivery thread until it timed out, "write barsim/report: Timeout")."""
        out = self.tmp / "run"
        result = run(self.barsim_run(self.many_disturbances(MAX_EVENTS_OF_A_KIND), out, self.domain(118), "--quiet",
                                     "--no-plots"), timeout=180)
        self.assertEqual(result.returncode, 0, result)
        summary = self.assert_complete(out, "completed")
        self.assertEqual(len([e for e in summary["timeline"] if e["kind"] == "disturbance"]), MAX_EVENTS_OF_A_KIND)
        self.assertTrue(summary["timeline_applied"])
        self.assert_same_as_sim(self.tmp / "many.toml", out)

    def test_a_second_agent_for_a_vehicle_a_live_agent_flies_is_refused_by_name(self):
        """It waits two leases and a second (the first might have just died),
        then leaves without a word in the run: the run is as if alone."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            domain = self.domain(123)
            started = self.nodes(procs, FAULTS, domain, out, order=("plant", "supervisor", "recorder", "agent1"))
            first = started["agent1"]
            wait_for_text(procs, first, "vehicle 1 assigned", 30)
            second = procs.start("agent1b", self.node_args("barsim-uav-agent", FAULTS, domain, "--vehicle", 1))
            self.assertEqual(procs.wait(second, 30), 2, procs.output(second))
            self.assertRegex(procs.output(second), rf"agent 1: run \S+ on domain {domain} is taken: its vehicle 1 is "
                                                   rf"flown by agent {first.pid}@\S+ \(still live after 3 s\)")
            started.update(self.nodes(procs, FAULTS, domain, out, order=("agent2",)))
            self.wait_all(procs, started)
        summary = self.assert_complete(out, "completed")
        self.assertEqual(summary["incidents"], [])
        self.assertNotIn(f"{second.pid}@", (out / "events.csv").read_text())
        self.assert_same_as_sim(FAULTS, out)

    def test_of_two_agents_started_at_once_for_a_vehicle_one_flies_and_the_other_is_refused(self):
        """Whichever is first flies. The other finds the vehicle taken while
        it joins (exit 2, nothing in the run), or, if both declared READY
        before either heard the other, the plant refuses it (exit 1, a
        `refused` incident naming both)."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            domain = self.domain(119)
            started = self.nodes(procs, FAULTS, domain, out, order=("plant", "supervisor", "recorder"))
            twins = [procs.start(f"agent1-{k}", self.node_args("barsim-uav-agent", FAULTS, domain, "--vehicle", 1))
                     for k in "ab"]
            # Agent 2 answers after 5 ms: the run lasts past the refusal (three seconds), the trajectory unchanged.
            started["agent2"] = procs.start("agent2", self.node_args("barsim-late-agent", FAULTS, domain, "--vehicle",
                                                                     2, "--answer-after", 5))
            statuses = sorted(procs.wait(p, 60) for p in twins)
            said = "\n".join(procs.output(p) for p in twins)
            self.assertIn(statuses, ([0, 1], [0, 2]), said)
            flew, refused = sorted(twins, key=lambda p: p.returncode)
            self.wait_all(procs, started)
            plant = procs.output(started["plant"])
        summary = self.assert_complete(out, "completed")
        if refused.returncode == 1:
            self.assertIn(f"agent 1: refused: vehicle 1 is flown by agent {flew.pid}@", said)
            self.assertRegex(plant, rf"refused agent {refused.pid}@\S+ for vehicle 1: it is flown by agent {flew.pid}@")
            self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("refused", 1)])
        else:
            self.assertRegex(said, rf"its vehicle 1 is flown by agent {flew.pid}@\S+ \(still live after 3 s\)")
            self.assertEqual(summary["incidents"], [])
        self.assert_same_as_sim(FAULTS, out)


WireInputOnCyclone, WireInputOnFastdds = on_each_middleware(WireInputCases, FaultTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
