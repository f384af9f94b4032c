"""barsim analyze and barsim sim as a user runs them."""
import csv
import json
import unittest

from barsim_testlib import SCENARIOS, TempDirTestCase, binary, read_json, run

MINIMAL = """
[world]
g = 9.81
[world.bar]
mass = 1.48
inertia = 1.2933
[[world.vehicle]]
id = 1
mass = 2.22
cable_length = 1.45
attachment = 1.0
[[world.vehicle]]
id = 2
mass = 3.53
cable_length = 1.2
attachment = -1.0
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = {k_r}
bar_mass_estimate = 0.0
"""


class AnalyzeTest(TempDirTestCase):
    def test_json_has_the_documented_keys_and_the_theorem_holds(self):
        result = run([binary("barsim"), "analyze", str(SCENARIOS / "experiment.toml"), "--json"])
        self.assertEqual(result.returncode, 0, result)
        report = json.loads(result.stdout)
        for key in ["gains", "asymmetry", "conditions", "blocks", "jacobian_eigenvalues",
                    "max_eigenvalue_mismatch", "coupling", "hurwitz", "max_real_part"]:
            self.assertIn(key, report)
        self.assertEqual(set(report["gains"]), {"1", "2"})
        for gains in report["gains"].values():
            self.assertEqual(set(gains), {"kp_x", "kd_x", "kp_y", "kd_y", "kp_psi", "kd_psi",
                                          "kp_z", "kd_z", "ki_z", "k_r"})
        self.assertEqual(set(report["blocks"]), {"z", "theta", "x", "delta", "y", "psi"})
        self.assertEqual(sum(len(v) for v in report["blocks"].values()), 24)
        self.assertEqual(len(report["jacobian_eigenvalues"]), 32)
        self.assertLess(report["max_eigenvalue_mismatch"], 1e-8)
        for name in ["F_x", "F_y", "F_z"]:
            self.assertLess(report["coupling"][name], 1e-9)
        self.assertTrue(report["hurwitz"])
        self.assertLess(report["max_real_part"], 0)
        self.assertEqual(report["asymmetry"]["reading"], "good")
        for condition in report["conditions"]:
            self.assertEqual(set(condition) >= {"name", "lhs", "rhs", "holds"}, True)
            self.assertTrue(condition["holds"], condition)

    def test_tables_by_default(self):
        result = run([binary("barsim"), "analyze", str(SCENARIOS / "symmetric.toml")])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("Conditions:", result.stdout)
        self.assertIn("k_r > kp_x/kd_x", result.stdout)
        self.assertIn("Hurwitz at the paper's equilibrium (theta* = 0, F* = 0): yes", result.stdout)
        self.assertTrue(result.stdout.endswith("Verdict: stable at its setpoint, but poorly damped (see the warnings)\n"),
                        result.stdout[-300:])
        self.assertIn("warning: setpoint 1: a poorly damped mode, cables swinging in yaw with bar yaw: damping ratio",
                      result.stdout)

    def test_invalid_scenario_exits_non_zero_with_the_reason(self):
        path = self.write_scenario("bad.toml", MINIMAL.format(k_r=4.0).replace("mass = 3.53", "mass = -3.53"))
        result = run([binary("barsim"), "analyze", str(path)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("bad.toml:", result.stderr)
        self.assertIn("mass = -3.53 is invalid", result.stderr)

    def test_unstable_gains_are_reported(self):
        path = self.write_scenario("slow.toml", MINIMAL.format(k_r=0.5))
        result = run([binary("barsim"), "analyze", str(path), "--json"])
        self.assertEqual(result.returncode, 0, result)
        report = json.loads(result.stdout)
        self.assertFalse(report["hurwitz"])
        self.assertGreater(report["max_real_part"], 0)
        attitude = [c for c in report["conditions"] if c["name"] == "k_r > kp_x/kd_x"][0]
        self.assertFalse(attitude["holds"])


class SimTest(TempDirTestCase):
    def test_symmetric_run_converges_with_the_integrators_at_xi_star(self):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(SCENARIOS / "symmetric.toml"), "--out", str(out), "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertTrue(summary["converged"])
        self.assertLess(summary["final"]["position_error_m"], 0.02)
        self.assertLess(summary["max_constraint_residual"], 1e-9)
        for vehicle in summary["vehicles"].values():
            self.assertGreater(vehicle["min_tension_N"], 0)
            self.assertAlmostEqual(vehicle["xi_final"], vehicle["xi_equilibrium"],
                                   delta=0.01 * abs(vehicle["xi_equilibrium"]))
        with open(out / "trajectory.csv") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), summary["rows"])
        self.assertEqual(int(rows[-1]["step"]), summary["steps"])
        self.assertEqual(float(rows[0]["t"]), 0.0)
        self.assertIn("xi2", rows[0])
        self.assertIn("thrust2_z", rows[0])

    def test_refuses_unstable_gains_unless_allowed(self):
        path = self.write_scenario("slow.toml", MINIMAL.format(k_r=0.5) + "[simulation]\nduration = 1.0\n")
        out = self.tmp / "run"
        refused = run([binary("barsim"), "sim", str(path), "--out", str(out), "--no-plots"])
        self.assertEqual(refused.returncode, 3, refused)
        self.assertIn("not Hurwitz", refused.stderr)
        self.assertFalse((out / "trajectory.csv").exists())
        allowed = run([binary("barsim"), "sim", str(path), "--out", str(out), "--allow-unstable", "--quiet", "--no-plots"])
        self.assertEqual(allowed.returncode, 0, allowed)
        self.assertTrue(read_json(out / "summary.json")["unstable_allowed"])

    def test_duration_override(self):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(SCENARIOS / "experiment.toml"), "--out", str(out),
                      "--duration", "2", "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertEqual(result.stdout, "")
        self.assertEqual(read_json(out / "summary.json")["steps"], 200)


if __name__ == "__main__":
    unittest.main()
