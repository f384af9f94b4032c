"""Beyond the paper's case: a setpoint with a pitch and a normal force
(tests/integration/scenarios/pitched.toml) flown by barsim sim and by a
lockstep barsim run, byte for byte the same, settling at the equilibrium of
companion eq. 23 that barsim analyze reports (the bar's pose, the vehicles'
tilted positions, the cables' tensions); and the analysis refusing what
cables cannot hold. The same for fully-actuated vehicles
(scenarios/symmetric-ideal.toml), whose analysis compares the companion's
blocks of Sections VI-E and VI-F; and a run allowed through an unstable
setpoint saying so in its summary."""
import csv
import filecmp
import json
import unittest

from barsim_testlib import INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, SCENARIOS, TempDirTestCase, binary, read_json, run

PITCHED = INTEGRATION_SCENARIOS / "pitched.toml"
IDEAL = SCENARIOS / "symmetric-ideal.toml"


def sim_and_lockstep_run(test, scenario, domain):
    """barsim sim and a lockstep barsim run of the scenario, checked byte for
    byte the same; their run directories."""
    sim_out, run_out = test.tmp / "sim", test.tmp / "run"
    simmed = run([binary("barsim"), "sim", str(scenario), "--out", str(sim_out), "--no-plots", "--quiet"])
    test.assertEqual(simmed.returncode, 0, simmed)
    ran = run([binary("barsim"), "run", str(scenario), "--out", str(run_out), "--domain", str(domain), "--dds-config",
               str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=240)
    test.assertEqual(ran.returncode, 0, ran)
    test.assertTrue(filecmp.cmp(sim_out / "trajectory.csv", run_out / "trajectory.csv", shallow=False),
                    "the lockstep run's trajectory differs from barsim sim's")
    return sim_out, run_out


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

        sim_out, _ = sim_and_lockstep_run(self, PITCHED, 160)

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

    def test_a_run_through_an_unstable_setpoint_is_refused_or_marked(self):
        # Compression of r = -0.8 at 10 deg: the equilibrium of setpoint 2 is not Hurwitz.
        unstable = self.write_scenario("compressed.toml", PITCHED.read_text().replace(
            "normal_force_ratio = 1.0", "normal_force_ratio = -0.8"))
        refused = run([binary("barsim"), "sim", str(unstable), "--out", str(self.tmp / "refused"), "--quiet"])
        self.assertEqual(refused.returncode, 3, refused)
        self.assertRegex(refused.stderr, r'not Hurwitz: unstable at setpoint 2 \("pitched, in tension"\): eigenvalue \+')
        out = self.tmp / "allowed"
        allowed = run([binary("barsim"), "sim", str(unstable), "--out", str(out), "--duration", "3", "--no-plots",
                       "--quiet", "--allow-unstable"])
        self.assertEqual(allowed.returncode, 0, allowed)
        summary = read_json(out / "summary.json")
        self.assertTrue(summary["unstable_allowed"], summary)
        self.assertEqual([s["verdict"] != "unstable" for s in summary["analysis"]["setpoints"]], [True, False],
                         "the paper's equilibrium itself (setpoint 1) is stable")
        self.assertFalse(summary["analysis"]["stable"])
        self.assertEqual(summary["analysis"]["unstable_setpoints"], [2])


class FullyActuatedTest(TempDirTestCase):
    def analyze(self, setpoint):
        analyzed = run([binary("barsim"), "analyze", str(IDEAL), "--json", "--setpoint", str(setpoint)])
        self.assertEqual(analyzed.returncode, 0, analyzed)
        return json.loads(analyzed.stdout)

    def test_the_analysis_compares_the_blocks_of_sections_vi_e_and_vi_f(self):
        pitched = self.analyze(2)
        self.assertEqual(pitched["actuation"], {"1": "full", "2": "full"})
        self.assertIsNone(pitched["gains"]["1"]["k_r"])
        self.assertFalse(pitched["theorem_blocks"])
        self.assertIsNone(pitched["blocks"])
        equilibrium = pitched["equilibrium"]
        self.assertEqual(len(equilibrium["jacobian_eigenvalues"]), 24)
        predicted = equilibrium["predicted"]
        self.assertEqual(predicted["section"], "VI-E")
        self.assertEqual([b["name"] for b in predicted["blocks"]], ["z", "theta-delta", "x", "y", "psi"])
        self.assertLess(predicted["max_exact_mismatch"], 1e-9)
        self.assertLess(predicted["structural_residual"], 1e-9)
        tensioned = self.analyze(3)["equilibrium"]["predicted"]
        self.assertEqual(tensioned["section"], "VI-F")
        self.assertEqual({b["name"]: b["exact"] for b in tensioned["blocks"]},
                         {"z-delta": False, "p-theta": False, "y": True, "psi": True})
        self.assertLess(tensioned["max_exact_mismatch"], 1e-9)
        self.assertGreater(tensioned["max_leading_order_mismatch"], 1e-3)

    def test_sim_and_run_agree_and_apply_the_desired_force(self):
        equilibrium = self.analyze(3)["equilibrium"]
        sim_out, run_out = sim_and_lockstep_run(self, IDEAL, 162)
        self.assertEqual(read_json(run_out / "summary.json")["status"], "completed")
        with open(sim_out / "trajectory.csv") as f:
            rows = list(csv.DictReader(f))
        for row in rows[1::500]:
            for i in (1, 2):
                for axis in "xyz":
                    self.assertEqual(row[f"thrust{i}_{axis}"], row[f"u{i}_{axis}"], "an ideal attitude loop")
        end = rows[-1]
        for i, expected in enumerate(equilibrium["vehicle_positions_m"], start=1):
            for axis, value in zip("xyz", expected):
                self.assertAlmostEqual(float(end[f"p{i}_{axis}"]), value, delta=1e-3, msg=f"p{i}_{axis}")
        for i, expected in enumerate(equilibrium["tensions_n"], start=1):
            self.assertAlmostEqual(float(end[f"T{i}"]), expected, delta=1e-2 * expected, msg=f"T{i}")


if __name__ == "__main__":
    unittest.main()
