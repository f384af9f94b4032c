"""Beyond the paper's case: a setpoint with a pitch and a normal force
(tests/integration/scenarios/pitched.toml) flown by barsim sim and by a
lockstep barsim run, byte for byte the same, settling at the equilibrium of
companion eq. 23 that barsim analyze reports (the bar's pose, the vehicles'
tilted positions, the cables' tensions); and the analysis refusing what
cables cannot hold."""
import csv
import filecmp
import json
import unittest

from barsim_testlib import INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, TempDirTestCase, binary, read_json, run

PITCHED = INTEGRATION_SCENARIOS / "pitched.toml"


def last_row(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows[-1]


class PitchedAndTensionedTest(TempDirTestCase):
    def analyze(self, *extra):
        return run([binary("barsim"), "analyze", str(PITCHED), "--json", *extra])

    def test_sim_and_run_agree_and_settle_at_the_equilibrium_of_eq_23(self):
        analyzed = self.analyze("--setpoint", "2")
        self.assertEqual(analyzed.returncode, 0, analyzed)
        equilibrium = json.loads(analyzed.stdout)["equilibrium"]
        self.assertAlmostEqual(equilibrium["normal_force_ratio"], 1.0, places=12)
        self.assertTrue(equilibrium["hurwitz"], equilibrium)
        self.assertLess(equilibrium["equilibrium_residual"], 1e-10)

        sim_out, run_out = self.tmp / "sim", self.tmp / "run"
        simmed = run([binary("barsim"), "sim", str(PITCHED), "--out", str(sim_out), "--no-plots", "--quiet"])
        self.assertEqual(simmed.returncode, 0, simmed)
        ran = run([binary("barsim"), "run", str(PITCHED), "--out", str(run_out), "--domain", "160", "--dds-config",
                   str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=240)
        self.assertEqual(ran.returncode, 0, ran)
        self.assertTrue(filecmp.cmp(sim_out / "trajectory.csv", run_out / "trajectory.csv", shallow=False),
                        "the lockstep run's trajectory differs from barsim sim's")

        summary = read_json(sim_out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertTrue(summary["converged"], summary)
        target = summary["phases"][1]["target"]
        self.assertEqual(target["pitch_deg"], 10.0)
        self.assertAlmostEqual(target["normal_force_n"], equilibrium["normal_force_n"], places=12)
        end = last_row(sim_out / "trajectory.csv")
        for i, expected in enumerate(equilibrium["vehicle_positions_m"], start=1):
            for axis, value in zip("xyz", expected):
                self.assertAlmostEqual(float(end[f"p{i}_{axis}"]), value, delta=2e-3, msg=f"p{i}_{axis}")
        for i, expected in enumerate(equilibrium["tensions_n"], start=1):
            self.assertAlmostEqual(float(end[f"T{i}"]), expected, delta=1e-2 * expected, msg=f"T{i}")
        # The cables lean outward along the bar: a vehicle is not above its attachment.
        self.assertGreater(abs(equilibrium["vehicle_positions_m"][0][0] - 0.2 - 1.0 * 0.9848), 0.1)
        with open(sim_out / "events.csv") as f:
            setpoints = [e for e in csv.DictReader(f) if e["kind"] == "setpoint"]
        self.assertAlmostEqual(float(setpoints[1]["normal_force"]), equilibrium["normal_force_n"], places=9)

    def test_the_analysis_refuses_what_cables_cannot_hold(self):
        pushing = self.analyze("--setpoint", "2", "--normal-force", "-40", "--pitch-deg", "30")
        self.assertEqual(pushing.returncode, 2, pushing)
        self.assertIn("would need a tension of -", pushing.stderr)
        self.assertIn("companion Remark 6", pushing.stderr)
        missing = self.analyze("--setpoint", "3")
        self.assertEqual(missing.returncode, 2, missing)
        self.assertIn("has 2 setpoint(s)", missing.stderr)


if __name__ == "__main__":
    unittest.main()
