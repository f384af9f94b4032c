"""The stability verdict as a new user meets it, on the new-user scenarios of
tests/data: analyze prints one row per setpoint and one verdict line, sim and
run act on the same verdict, --json carries the same rows, --setpoint narrows
them, a poorly damped mode is named, and a failing condition says what to
change."""
import json
import re
import unittest

from barsim_testlib import LOOPBACK_CONFIG, SOURCE_DIR, TempDirTestCase, binary, read_json, run

DATA = SOURCE_DIR / "tests" / "data"


def analyze(path, *extra):
    return run([binary("barsim"), "analyze", str(path), *extra])


def read_json_output(result):
    assert result.returncode == 0, result
    return json.loads(result.stdout)


def rows_of(stdout):
    """The rows of the printed table 'At each setpoint of the timeline'."""
    lines = stdout.split("At each setpoint of the timeline")[1].splitlines()[2:]
    return [line.split() for line in lines if re.match(r"\s+\d+\s", line)]


class AnalyzeVerdictTest(TempDirTestCase):
    def test_a_stable_file_is_stable_at_all_its_setpoints_and_flies(self):
        result = analyze(DATA / "stable.toml")
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(result.stdout.endswith("Verdict: stable at all 4 setpoints\n"), result.stdout[-400:])
        rows = rows_of(result.stdout)
        self.assertEqual([r[0] for r in rows], ["1", "2", "3", "4"])
        self.assertEqual([r[-1] for r in rows], ["stable"] * 4)
        self.assertNotIn("warning:", result.stdout)
        sim = run([binary("barsim"), "sim", str(DATA / "stable.toml"), "--out", str(self.tmp / "run"), "--quiet",
                   "--no-plots", "--duration", "2"])
        self.assertEqual(sim.returncode, 0, sim)
        summary = read_json(self.tmp / "run" / "summary.json")
        self.assertEqual(summary["analysis"]["verdict"], "stable at all 4 setpoints")
        self.assertFalse(summary["unstable_allowed"])

    def test_analyze_predicts_the_sampled_loops_delay_margin_offset_and_spread(self):
        stable = read_json_output(analyze(SOURCE_DIR / "scenarios" / "experiment.toml", "--json"))
        margin = stable["delay_margin"]
        self.assertGreaterEqual(margin["steps"], 1)
        self.assertAlmostEqual(margin["seconds"], margin["steps"] * stable["sampled_loop"]["period_s"])
        self.assertEqual(margin["steps"], min(s["delay_margin_steps"] for s in stable["sampled_loop"]["setpoints"]))
        # No mean wind, no measurement noise in the file: nothing to offset or spread.
        self.assertEqual(stable["wind_offset"], {"position_m": 0.0, "yaw_deg": 0.0})
        self.assertEqual(stable["noise_response"]["position_std_m"], 0.0)
        text = analyze(SOURCE_DIR / "scenarios" / "experiment.toml").stdout
        self.assertIn(f"  delay margin: {margin['steps']} control periods", text)
        unstable = read_json_output(analyze(DATA / "unstable-later.toml", "--json"))
        self.assertEqual(unstable["delay_margin"]["steps"], 0)
        self.assertIsNone(unstable["wind_offset"])
        self.assertIsNone(unstable["noise_response"])

    def test_analyze_sim_and_run_agree_on_a_setpoint_unstable_later_in_the_timeline(self):
        path = DATA / "unstable-later.toml"
        result = analyze(path)
        self.assertEqual(result.returncode, 0, result)
        verdict = re.search(r'Verdict: (unstable at setpoint 4 \("tilt"\): eigenvalue \+[0-9.]+ 1/s); sim and run '
                            r'refuse this file \(--allow-unstable flies it\)\n$', result.stdout)
        self.assertIsNotNone(verdict, result.stdout[-400:])
        self.assertEqual([r[-1] for r in rows_of(result.stdout)], ["stable", "stable", "stable", "unstable"])
        self.assertIn("Hurwitz at the paper's equilibrium (theta* = 0, F* = 0): yes", result.stdout,
                      "the paper's equilibrium is stable: only the timeline's verdict is not")
        for command in (["sim"], ["run", "--domain", "151", "--dds-config", str(LOOPBACK_CONFIG)]):
            refused = run([binary("barsim"), command[0], str(path), "--out", str(self.tmp / command[0]), "--quiet",
                           "--no-plots", *command[1:]])
            self.assertEqual(refused.returncode, 3, refused)
            self.assertIn(f"the linearised closed loop is not Hurwitz: {verdict.group(1)}; see `barsim analyze",
                          refused.stderr)
            self.assertFalse((self.tmp / command[0] / "trajectory.csv").exists())
        allowed = run([binary("barsim"), "sim", str(path), "--out", str(self.tmp / "allowed"), "--quiet",
                       "--no-plots", "--duration", "1", "--allow-unstable"])
        self.assertEqual(allowed.returncode, 0, allowed)
        summary = read_json(self.tmp / "allowed" / "summary.json")
        self.assertTrue(summary["unstable_allowed"])
        self.assertEqual(summary["analysis"]["unstable_setpoints"], [4])
        self.assertEqual(summary["analysis"]["verdict"], verdict.group(1))

    def test_json_carries_the_same_rows_and_setpoint_narrows_them(self):
        path = DATA / "unstable-later.toml"
        text = rows_of(analyze(path).stdout)
        timeline = read_json_output(analyze(path, "--json"))["timeline"]
        self.assertEqual([s["setpoint"] for s in timeline["setpoints"]], [1, 2, 3, 4])
        self.assertEqual([s["label"] for s in timeline["setpoints"]], ["hover", "move +x", "turn", "tilt"])
        self.assertEqual([s["verdict"] for s in timeline["setpoints"]], [r[-1] for r in text])
        self.assertEqual(timeline["unstable_setpoints"], [4])
        tilt = timeline["setpoints"][3]
        self.assertAlmostEqual(tilt["pitch_deg"], 20.0)
        self.assertGreater(tilt["slowest_mode"]["eigenvalue"][0], 0.0)
        self.assertEqual(tilt["max_real_part"], tilt["slowest_mode"]["eigenvalue"][0])
        narrowed = analyze(path, "--setpoint", "2")
        self.assertEqual([r[0] for r in rows_of(narrowed.stdout)], ["2"])
        self.assertTrue(narrowed.stdout.endswith("Verdict: stable at setpoint 2\n"), narrowed.stdout[-300:])
        self.assertEqual(read_json_output(analyze(path, "--setpoint", "4", "--json"))["timeline"]["verdict"],
                         timeline["verdict"])

    def test_a_poorly_damped_mode_is_named_with_its_period(self):
        path = self.write_scenario("ringing.toml", (DATA / "stable.toml").read_text()
                                   .replace("kd_x = 3.5", "kd_x = 2.5").replace("kd_y = 3.5", "kd_y = 2.5"))
        result = analyze(path)
        self.assertIn('warning: setpoint 1 ("hover"), 2 and 3: a poorly damped mode, cables swinging in yaw with '
                      'bar yaw: damping ratio 0.0978 (below 0.1), period 1.9 s', result.stdout)
        self.assertTrue(result.stdout.endswith(
            "Verdict: stable at all 4 setpoints, poorly damped at 4 of them (see the warnings)\n"), result.stdout[-300:])
        modes = read_json_output(analyze(path, "--json"))["timeline"]["setpoints"][0]["poorly_damped_modes"]
        self.assertTrue(all(m["damping_ratio"] < 0.1 and m["period_s"] > 0 for m in modes), modes)

    def test_a_negative_designed_gain_says_which_key_to_move_and_which_way(self):
        result = analyze(DATA / "negative-gain.toml")
        self.assertIn("  to change: kd_x of vehicle 2 is -0.04862: raise kd_x above 0.09862, or raise k_r\n",
                      result.stdout)
        self.assertIn("  to change: kp_x of vehicle 2 is -0.09173: raise kp_x above 0.5917\n", result.stdout)
        self.assertIn("  to change: k_r is 6, companion (88) needs it above 10: raise k_r above 10, or lower kp_x, "
                      "or raise kd_x\n", result.stdout)
        conditions = read_json_output(analyze(DATA / "negative-gain.toml", "--json"))["conditions"]
        failing = [c for c in conditions if not c["holds"]]
        self.assertEqual(len(failing), 3, failing)
        self.assertTrue(all(c["advice"] and c["keys"].startswith("[control] ") for c in failing), failing)
        self.assertTrue(all(c["advice"] is None for c in conditions if c["holds"]))
        fixed = self.write_scenario("fixed.toml", (DATA / "negative-gain.toml").read_text()
                                    .replace("kd_x = 0.05", "kd_x = 0.5").replace("kp_x = 0.5", "kp_x = 1.0"))
        after = analyze(fixed)
        self.assertNotIn("to change:", after.stdout)
        self.assertIn("Verdict: stable at its setpoint", after.stdout)


if __name__ == "__main__":
    unittest.main()
