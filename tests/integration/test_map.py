"""barsim map from the outside: a (k_r, kp_x) map of the integration
scenario with the known unstable region (companion (88): k_r below
kp_x / kd_x) drawn unstable, its points agreeing with barsim analyze on
the same numbers, the figure written with the points asked for marked, points the cables
cannot hold marked,
and bad input refused with exit 2."""
import csv
import json
import re
import unittest

from barsim_testlib import INTEGRATION_SCENARIOS, TempDirTestCase, binary, run

QUICK = INTEGRATION_SCENARIOS / "quick.toml"


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class MapTest(TempDirTestCase):
    def map(self, *args, out="map"):
        return run([binary("barsim"), "map", str(QUICK), "--out", str(self.tmp / out), "--quiet", *args], timeout=300)

    def test_a_gain_map_draws_the_bound_of_88_and_agrees_with_analyze(self):
        result = self.map("--x", "control.k_r=0.4:2.0:9", "--y", "control.kp_x=1.0:3.0:5",
                          "--mark", "1.0,2.0,another pairing", "--mark", "0.5,1.5")
        self.assertEqual(result.returncode, 0, result)
        rows = rows_of(self.tmp / "map" / "map.csv")
        self.assertEqual(len(rows), 45)
        meta = json.loads((self.tmp / "map" / "map.json").read_text())
        self.assertEqual((meta["points"], meta["points_not_analysed"]), (45, 0))
        self.assertEqual(meta["x"]["scenario_value"], 6.0)
        self.assertEqual(meta["marks"], [{"x": 1.0, "y": 2.0, "label": "another pairing"},
                                         {"x": 0.5, "y": 1.5, "label": "0.5,1.5"}])
        self.assertGreater((self.tmp / "map" / "map.png").stat().st_size, 10000)
        bound = next(c for c in meta["conditions"] if "kp_x/kd_x" in c)
        for row in rows:
            k_r, kp_x = float(row["control.k_r"]), float(row["control.kp_x"])
            margin = float(row[f"margin: {bound}"])
            self.assertAlmostEqual(margin, k_r - kp_x / 2.5, places=9)   # kd_x = 2.5 in quick.toml
            if k_r < kp_x / 2.5 - 1e-9:
                self.assertEqual(row["hurwitz"], "0", row)              # (88) broken: unstable
        # A point of the map is what barsim analyze says of that scenario.
        row = rows[7 + 9 * 2]
        scenario = self.tmp / "point.toml"
        text = QUICK.read_text()
        text = re.sub(r"(?m)^k_r = .*$", f"k_r = {row['control.k_r']}", text)
        text = re.sub(r"(?m)^kp_x = .*$", f"kp_x = {row['control.kp_x']}", text)
        scenario.write_text(text)
        analyzed = run([binary("barsim"), "analyze", str(scenario), "--json"])
        self.assertEqual(analyzed.returncode, 0, analyzed)
        analysis = json.loads(analyzed.stdout)
        self.assertAlmostEqual(float(row["max_real_part"]), analysis["equilibrium"]["max_real_part"], places=12)
        self.assertEqual(row["hurwitz"] == "1", analysis["hurwitz"])

    def test_points_the_cables_cannot_hold_are_marked_not_computed(self):
        result = self.map("--x", "pitch_deg=0:88:5", "--y", "normal_force_ratio=-4:1:3", "--no-plots", out="force")
        self.assertEqual(result.returncode, 0, result)
        rows = rows_of(self.tmp / "force" / "map.csv")
        marked = [r for r in rows if r["status"].startswith("no equilibrium")]
        self.assertTrue(marked, rows)
        for r in marked:
            self.assertEqual((r["hurwitz"], r["max_real_part"]), ("", ""))
            self.assertIn("companion Remark 6", r["status"])
        self.assertTrue(any(r["status"] == "ok" for r in rows))
        # A pitch beyond what a scenario may ask (85 deg) is refused as the file would refuse it.
        steep = [r for r in rows if float(r["pitch_deg"]) > 85.0]
        self.assertTrue(steep)
        for r in steep:
            self.assertIn("invalid: setpoint 1: pitch", r["status"])
        self.assertFalse((self.tmp / "force" / "map.png").exists())

    def test_bad_input_is_refused_with_the_reason(self):
        for args, words in [
            (["--x", "control.kp_q=1:2:3", "--y", "control.k_r=1:2:3"], "unknown key control.kp_q"),
            (["--x", "control.k_r=1:2:1", "--y", "control.kp_x=1:2:3"], "expected N an integer from 2"),
            (["--x", "control.k_r=2:1:3", "--y", "control.kp_x=1:2:3"], "expected LO < HI"),
            (["--x", "control.k_r=1:2:3", "--y", "control.k_r=1:2:3"], "two different keys"),
            (["--x", "control.k_r=1:2:3", "--y", "pitch_deg=0:5:2", "--setpoint", "4"], "has 1 setpoint(s)"),
            (["--x", "control.k_r=1:2:2000", "--y", "pitch_deg=0:5:1000"], "expected at most 1000000 in one map"),
            (["--x", "control.k_r=1:2:3", "--y", "pitch_deg=0:5:2", "--mark", "1;2"], "--mark 1;2: expected X,Y"),
            (["--x", "control.k_r=1:2:3", "--y", "pitch_deg=0:5:2", "--mark", "1,nan"], "finite numbers"),
        ]:
            result = self.map(*args, out="bad")
            self.assertEqual(result.returncode, 2, (args, result))
            self.assertIn(words, result.stderr, args)


if __name__ == "__main__":
    unittest.main()
