"""The paper's Section VII experiment end to end: every setpoint reached
within 2 cm / 2 deg, both impulses recovered from, in-process and as a
multi-process lockstep run; the asymmetry reading of analyze."""
import csv
import filecmp
import json
import unittest

from barsim_testlib import LOOPBACK_CONFIG, SCENARIOS, TempDirTestCase, binary, read_json, run

EXPERIMENT = SCENARIOS / "experiment.toml"
LABELS = ["hover", "translate +x", "rotate to yaw 0", "move +y", "impulse on Tarot FY680", "impulse on ASTEC-Neo"]


class ExperimentChecks:
    def check_summary(self, summary):
        self.assertEqual(summary["status"], "completed")
        self.assertEqual(summary["steps"], 13000)
        self.assertTrue(summary["converged"])
        self.assertTrue(summary["all_phases_settled"])
        phases = summary["phases"]
        self.assertEqual([p["label"] for p in phases], LABELS)
        self.assertEqual([p["start_s"] for p in phases], [0.0, 55.0, 60.0, 80.0, 100.0, 110.0])
        self.assertEqual(summary["phases_not_judged"], 0)               # the shortest phase is 5 s, the window 3 s
        window = summary["tolerances"]["window_s"]
        for p in phases:
            self.assertTrue(p["judged"] and p["settled"], p)
            self.assertEqual(p["verdict"], "settled", p)
            duration = p["end_s"] - p["start_s"]
            self.assertLess(p["settling_time_s"], duration, p)          # reached before the next event
            if p["settling_time_s"] <= duration - window:                # at rest through its last window:
                self.assertLess(p["steady_state_position_error_m"], 0.02, p)  # the steady state is inside
                self.assertLess(p["steady_state_angle_error_deg"], 2.0, p)
            self.assertGreater(min(p["min_tension_N"]), 5.0, p)         # the cables stay taut
        translate, rotate, move = phases[1], phases[2], phases[3]
        self.assertLess(translate["settling_time_s"], 5.0)             # before the rotation starts, but ...
        self.assertGreater(translate["settling_time_s"], 5.0 - window)  # ... its last window holds the move's end:
        self.assertGreater(translate["steady_state_position_error_m"], 0.02)  # no steady state of 3 s in 5 s
        self.assertAlmostEqual(translate["max_position_error_m"], 0.5, delta=0.01)
        self.assertLess(translate["overshoot_percent"], 10.0)
        self.assertAlmostEqual(rotate["max_angle_error_deg"], 90.0, delta=1.0)
        self.assertLess(rotate["overshoot_deg"], 2.0)
        self.assertAlmostEqual(move["max_position_error_m"], 0.5, delta=0.01)
        for impulse in phases[4:]:
            self.assertEqual(impulse["kind"], "disturbance")
            self.assertGreater(impulse["max_position_error_m"], 0.2)    # visible ...
            self.assertLess(impulse["settling_time_s"], 8.0)             # ... and recovered from
        for vehicle in summary["vehicles"].values():
            self.assertAlmostEqual(vehicle["xi_final"], vehicle["xi_equilibrium"],
                                   delta=1e-3 * abs(vehicle["xi_equilibrium"]))
        self.assertLess(summary["max_constraint_residual"], 1e-9)

    def check_events(self, path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
        events = [e for e in rows if e["kind"] in ("setpoint", "disturbance")]
        self.assertEqual([e["label"] for e in events], LABELS)
        self.assertEqual([e["kind"] for e in events], ["setpoint"] * 4 + ["disturbance"] * 2)
        self.assertEqual(float(events[4]["y"]), 25.0)
        self.assertEqual(events[4]["target"], "vehicle2")
        # Who applied each event, at the step it takes effect: both agents a
        # setpoint, the plant a pulse; nothing was refused.
        applied = {(int(e["sequence"]), e["by"], int(e["step"])) for e in rows if e["kind"] == "applied"}
        for e in events:
            appliers = ["agent 1", "agent 2"] if e["kind"] == "setpoint" else ["plant"]
            for who in appliers:
                self.assertIn((int(e["sequence"]), who, int(e["step"])), applied, e)
        self.assertEqual(len(applied), 4 * 2 + 2)
        self.assertEqual([e for e in rows if e["kind"] == "rejected"], [])

    def check_timeline(self, summary):
        self.assertTrue(summary["timeline_applied"])
        self.assertEqual(summary["rejected"], [])
        self.assertEqual([e["label"] for e in summary["timeline"]], LABELS)


class ExperimentSimTest(TempDirTestCase, ExperimentChecks):
    def test_every_setpoint_is_reached_and_both_impulses_recovered(self):
        out = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(EXPERIMENT), "--out", str(out), "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.check_summary(read_json(out / "summary.json"))
        self.check_timeline(read_json(out / "summary.json"))
        self.check_events(out / "events.csv")
        self.assertIn("impulse on ASTEC-Neo", result.stdout)  # the printed phase table


class ExperimentRunTest(TempDirTestCase, ExperimentChecks):
    def test_the_multi_process_run_gives_the_same_experiment(self):
        run_dir, sim_dir = self.tmp / "run", self.tmp / "sim"
        result = run([binary("barsim"), "run", str(EXPERIMENT), "--out", str(run_dir), "--domain", "110",
                      "--dds-config", str(LOOPBACK_CONFIG), "--no-plots"], timeout=300)
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(run_dir / "summary.json")
        self.check_summary(summary)
        self.check_timeline(summary)
        self.check_events(run_dir / "events.csv")
        self.assertIn("hover", result.stdout)
        result = run([binary("barsim"), "sim", str(EXPERIMENT), "--out", str(sim_dir), "--no-plots", "--quiet"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(run_dir / "trajectory.csv", sim_dir / "trajectory.csv", shallow=False))
        self.assertEqual(summary["phases"], read_json(sim_dir / "summary.json")["phases"])


class AsymmetryTest(TempDirTestCase):
    def analyze(self, name):
        result = run([binary("barsim"), "analyze", str(SCENARIOS / name), "--json"])
        self.assertEqual(result.returncode, 0, result)
        return json.loads(result.stdout)

    def test_the_experiment_is_a_good_asymmetry_and_its_swap_a_bad_one(self):
        good, bad = self.analyze("experiment.toml"), self.analyze("bad-asymmetry.toml")
        self.assertEqual(good["asymmetry"]["reading"], "good")
        self.assertTrue(good["asymmetry"]["heavier_on_shorter"])
        self.assertEqual(good["swapped"]["reading"], "bad")
        self.assertEqual(bad["asymmetry"]["reading"], "bad")
        self.assertFalse(bad["asymmetry"]["heavier_on_shorter"])
        self.assertEqual(bad["swapped"]["reading"], "good")
        self.assertAlmostEqual(abs(bad["asymmetry"]["delta_x"]), abs(good["swapped"]["delta_x"]), places=12)
        self.assertGreater(abs(bad["asymmetry"]["delta_x"]), abs(good["asymmetry"]["delta_x"]))
        # The bad pairing needs a larger base kp to keep both vehicles' gains positive.
        bound = lambda report, gain: [c["rhs"] for c in report["conditions"]
                                      if c["kind"] == "sign" and c["name"].startswith(gain)][0]
        self.assertGreater(bound(bad, "kp_x"), bound(good, "kp_x"))
        self.assertGreater(bound(bad, "kp_y"), bound(good, "kp_y"))
        for report in (good, bad):
            self.assertTrue(report["hurwitz"])
            self.assertTrue(all(c["holds"] for c in report["conditions"]), report["conditions"])

    def test_the_printed_report_compares_the_pairings(self):
        result = run([binary("barsim"), "analyze", str(EXPERIMENT)])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("Compared with the swapped pairing", result.stdout)
        self.assertIn("u_bar_1 < |u_hat_1|", result.stdout)  # the bounded law's input bound, with its margin


if __name__ == "__main__":
    unittest.main()
