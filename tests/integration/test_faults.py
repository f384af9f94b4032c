"""Runs that stop (docs/reliability.md): by a signal (SIGINT, SIGTERM) with
a complete run directory marked interrupted, by the physics (a slack cable,
a diverging state) alike in sim and run, and scenarios refused before
anything starts. The cases with DDS run on Cyclone DDS and on Fast DDS
(on_each_middleware), each test on its own DDS domain, every wait bounded
(tests/integration/barsim_testlib.py). The wire's bad input is in
test_wire_input, lost processes in test_lost_process."""
import filecmp
import os
import signal
import subprocess
import unittest

from barsim_testlib import LOOPBACK_CONFIG, Processes, binary, on_each_middleware, read_json, run, wait_until_recorded
from fault_testlib import FAULTS, LONG_STEPS, MAX_EVENTS_OF_A_KIND, FaultTestCase


class ShutdownCases:
    def _processes_on_domain(self, domain):
        ps = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True, timeout=10).stdout
        return [line for line in ps.splitlines() if f"--domain {domain} " in line and "barsim-" in line]

    def test_sigint_to_barsim_run_leaves_a_complete_run_marked_interrupted(self):
        scenario, out = self.long_scenario(), self.tmp / "run"
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", self.barsim_run(scenario, out, self.domain(130), "--no-plots"))
            wait_until_recorded(procs, launcher, out, 200)
            os.kill(launcher.pid, signal.SIGINT)
            self.assertEqual(procs.wait(launcher, 60), 130, procs.output(launcher))
            self.assertIn("barsim run: stopping on signal 2", procs.output(launcher))
        self.assertEqual(self._processes_on_domain(self.domain(130)), [])
        summary = self.assert_complete(out, "interrupted")
        self.assertLess(summary["steps"], LONG_STEPS)
        self.assertGreater(summary["steps"], 0)
        for name in ["plant", "agent-1", "agent-2", "supervisor", "recorder"]:
            self.assertIn("interrupted", (out / "logs" / f"{name}.log").read_text(), name)

    def test_sigterm_to_one_process_ends_the_run_cleanly_and_marked_interrupted(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(131), out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started["agent1"].pid, signal.SIGTERM)
            statuses = {name: procs.wait(p, 30) for name, p in started.items()}
            outputs = {name: procs.output(p) for name, p in started.items()}
        self.assertEqual(statuses, dict.fromkeys(started, 130), outputs)
        self.assertIn("agent 1: interrupted", outputs["agent1"])
        self.assertIn("plant: stopping because the agent 1 was interrupted", outputs["plant"])
        self.assertIn("recorder: stopping because the plant was interrupted: plant: stopping because the agent 1 was "
                      "interrupted", outputs["recorder"])
        summary = self.assert_complete(out, "interrupted")
        self.assertGreater(summary["steps"], 0)


class PhysicsCases:
    def test_a_slack_cable_stops_sim_and_run_alike_with_an_event(self):
        scenario = self.write_pulse_scenario("slack.toml", "bar", "[0.0, 0.0, 60.0]", cables="rigid")
        sim, out = self.tmp / "sim", self.tmp / "run"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 1, result)
        message = "cable 1 went slack in the step to t = 1.010 s (tension -15.36 N): the rigid-cable model no " \
                  "longer holds"
        self.assertIn(message, result.stderr)
        summary = self.assert_complete(sim, "stopped", message)
        self.assertEqual(summary["steps"], 100)
        self.assertIn(f'1.01,fault,,"{message}"', (sim / "events.csv").read_text())
        result = run(self.barsim_run(scenario, out, self.domain(132), "--quiet", "--no-plots"), timeout=180)
        self.assertEqual(result.returncode, 1, result)
        self.assertIn(message, result.stdout + result.stderr)
        self.assert_complete(out, "stopped", message)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False))
        self.assertIn(f'1.01,fault,,"{message}"', (out / "events.csv").read_text())

class SimFaultTest(FaultTestCase):
    """barsim sim alone: no middleware."""

    def test_sigint_to_barsim_sim_keeps_every_step_so_far(self):
        scenario, out = self.long_scenario(3000), self.tmp / "sim"
        with Processes(self.tmp) as procs:
            sim = procs.start("sim", [binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet",
                                      "--no-plots"])
            wait_until_recorded(procs, sim, out, 1000)
            os.kill(sim.pid, signal.SIGINT)
            self.assertEqual(procs.wait(sim, 30), 130, procs.output(sim))
            summary = self.assert_complete(out, "interrupted")
            self.assertIn(f"barsim sim: interrupted at step {summary['steps']}", procs.output(sim))
        self.assertLess(summary["steps"], 300000)

    def test_a_diverging_state_stops_the_run_naming_the_quantity(self):
        scenario = self.write_pulse_scenario("diverge.toml", "bar", "[0.0, 0.0, -100000.0]")
        sim = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 1, result)
        message = "the state diverged at t = 1.010 s: |v| = 143.1 m/s (bound 100 m/s)"
        self.assertIn(message, result.stderr)
        self.assert_complete(sim, "stopped", message)
        self.assertIn(",fault,", (sim / "events.csv").read_text())


class ScenarioRefusalTest(FaultTestCase):
    def _refused(self, scenario, status, *args):
        out = self.tmp / "run"
        result = run([binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", "133",
                      "--dds-config", str(LOOPBACK_CONFIG), "--no-plots", *args])
        self.assertEqual(result.returncode, status, result)
        self.assertFalse(out.exists(), "nothing may start")
        return result

    def test_run_refuses_a_bad_scenario_before_starting_anything(self):
        text = FAULTS.read_text()
        cases = [
            (text.replace("mass = 3.53", "mass = -3.53"), "mass = -3.53 is invalid"),
            (text.replace("kd_x = 2.5", "kd_x = 2.5\nkdx = 1.0"), "did you mean 'kd_x'"),
            (text.replace("attachment = -1.0", "attachment = 0.5"), "attachment"),
            (text.replace("k_r = 6.0", 'k_r = "fast"'), "k_r"),
            (text + "\n[control.saturation]\nposition_x = 20.0\nvelocity_x = 20.0\nposition_y = 20.0\n"
                    "velocity_y = 20.0\nposition_z = 20.0\nvelocity_z = 20.0\nyaw_rate = 20.0\nintegral = 30.0\n",
             "companion eqs. 49-50"),
        ]
        for i, (scenario_text, expected) in enumerate(cases):
            with self.subTest(expected=expected):
                path = self.write_scenario(f"bad{i}.toml", scenario_text)
                result = self._refused(path, 2)
                self.assertRegex(result.stderr, rf"bad{i}\.toml:\d+: ")
                self.assertIn(expected, result.stderr)

    def test_run_refuses_one_disturbance_more_than_a_run_may_have(self):
        result = self._refused(self.many_disturbances(MAX_EVENTS_OF_A_KIND + 1), 2)
        self.assertRegex(result.stderr, r"many\.toml:\d+: timeline\.disturbance: 10001 disturbances: expected at "
                                        r"most 10000 \(a run's limit on each kind of event\)")

    def test_run_refuses_unstable_gains_unless_allowed_and_marks_the_summary(self):
        path = self.write_scenario("slow.toml", FAULTS.read_text().replace("k_r = 6.0", "k_r = 0.5"))
        result = self._refused(path, 3)
        self.assertIn("not Hurwitz", result.stderr)
        self.assertIn("--allow-unstable", result.stderr)
        out = self.tmp / "run"
        result = run([binary("barsim"), "run", str(path), "--out", str(out), "--domain", "134",
                      "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots", "--allow-unstable",
                      "--duration", "1.0"], timeout=120)
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(out / "summary.json")
        self.assertTrue(summary["unstable_allowed"])
        self.assertFalse(summary["analysis"]["stable"])
        self.assertEqual(summary["analysis"]["unstable_setpoints"], [1, 2])


ShutdownOnCyclone, ShutdownOnFastdds = on_each_middleware(ShutdownCases, FaultTestCase, cyclone=0, fastdds=60)
PhysicsOnCyclone, PhysicsOnFastdds = on_each_middleware(PhysicsCases, FaultTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
