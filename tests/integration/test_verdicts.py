"""The verdicts of `barsim sim` (docs/analysis.md, "Settled and converged"): a
new user's run that ends with the bar still moving says so, with the number,
in what it prints and in summary.json; a run whose last phase is shorter than
the window is not judged."""
import re
import unittest

from barsim_testlib import SOURCE_DIR, TempDirTestCase, binary, read_json, run

STILL_MOVING = SOURCE_DIR / "tests" / "data" / "still-moving.toml"


class StillMovingTest(TempDirTestCase):
    def sim(self, scenario, *extra):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        return result, read_json(out / "summary.json")

    def test_a_bar_still_swinging_after_a_push_has_not_converged_and_says_how_fast(self):
        result, summary = self.sim(STILL_MOVING)
        self.assertEqual(summary["status"], "completed")
        convergence = summary["convergence"]
        self.assertFalse(summary["converged"])
        self.assertEqual(convergence["converged"], summary["converged"])
        self.assertTrue(convergence["judged"])
        self.assertEqual([round(t, 9) for t in convergence["window_s"]], [11.01, 14.01])  # each row stands for 0.01 s
        worst = convergence["worst"]
        self.assertGreater(worst["speed_m_s"], 0.2)           # 0.6 N s on a 1.2 kg bar, just before the window
        self.assertGreater(summary["final"]["speed_m_s"], 0.05)  # and still outside the band at the last sample
        self.assertIn("speed", convergence["outside"])
        # The band left by the largest factor is the speed's: the reason names it with its number.
        self.assertGreater(worst["speed_m_s"] / 0.05, worst["position_error_m"] / 0.02)
        expected = (f"the bar still moves, at up to {worst['speed_m_s']:.3g} m/s in the last 3 s window "
                    f"(band 0.05 m/s)")
        self.assertEqual(convergence["reason"], expected)
        self.assertIn(f"  converged: no: {expected}\n", result.stdout)
        self.assertEqual(summary["tolerances"], {"position_m": 0.02, "angle_deg": 2.0, "speed_m_s": 0.05,
                                                 "angular_rate_deg_s": 5.0, "window_s": 3.0})
        push = summary["phases"][-1]
        self.assertEqual((push["label"], push["judged"], push["settled"], push["verdict"]),
                         ("push on the bar", True, False, "never"))
        self.assertRegex(result.stdout, r"\n  3 +disturbance push on the bar +10\.80 +never ")
        # The move was judged and settled, the hover (2 s) is shorter than the window.
        self.assertEqual([p["verdict"] for p in summary["phases"][:2]],
                         ["not judged: 2 s left, the window is 3 s", "settled"])
        self.assertEqual(summary["phases_not_judged"], 1)
        self.assertFalse(summary["all_phases_settled"])
        self.assertIn("  every judged phase settled: no (1 not judged)\n", result.stdout)

    def test_wider_bands_in_the_verdict_table_accept_the_same_run(self):
        scenario = self.tmp / "wide.toml"
        scenario.write_text(STILL_MOVING.read_text() + "\n[verdict]\nposition_band = 0.5\nangle_band_deg = 20\n"
                            "speed_band = 1.0\nangular_rate_band_deg = 60\n")
        result, summary = self.sim(scenario)
        self.assertTrue(summary["converged"], summary["convergence"])
        self.assertEqual(summary["tolerances"]["speed_m_s"], 1.0)
        self.assertIn("  converged: yes: inside every band through the last 3 s window\n", result.stdout)

    def test_a_run_that_ends_1_s_after_the_push_is_not_judged(self):
        # 1179 steps: the last row, at 11.79 s, stands for [11.79, 11.8): the push phase is 1 s long.
        result, summary = self.sim(STILL_MOVING, "--duration", "11.79")
        self.assertFalse(summary["converged"])
        self.assertFalse(summary["convergence"]["judged"])
        self.assertIsNone(summary["convergence"]["worst"])
        sentence = "not judged: 1 s left, the window is 3 s"
        self.assertEqual(summary["phases"][-1]["verdict"], sentence)
        self.assertIn(f"  converged: no: {sentence}: the run's last phase (\"push on the bar\", from 10.8 s) is "
                      "shorter than the window\n", result.stdout)
        self.assertIn(f"  phase 3: {sentence}\n", result.stdout)
        self.assertTrue(re.search(r"\n  3 +disturbance push on the bar +10\.80 +not judged ", result.stdout),
                        result.stdout)


if __name__ == "__main__":
    unittest.main()
