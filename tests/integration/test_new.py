"""barsim new: a scenario to start from, which passes barsim analyze and flies with barsim sim."""
import json
import math
import re
import tomllib
import unittest

from barsim_testlib import BIN_DIR, SCENARIOS, TempDirTestCase, binary, read_json, run

SHIPPED = sorted(path.stem for path in SCENARIOS.glob("*.toml"))

# What barsim animate and watch draw of a run directory's scenario.toml (barsim_scene.Geometry): the
# attachments and each setpoint's p* and n*, read by the scripts' own parser.
GEOMETRY = r"""
import json, sys, tomllib
sys.path.insert(0, sys.argv[1])
from barsim_scene import Geometry
g = Geometry(tomllib.load(open(sys.argv[2], "rb")))
print(json.dumps({"attachment": [g.attachment[1], g.attachment[2]],
                  "setpoints": [[list(map(float, s.position)), list(map(float, s.direction))] for s in g.setpoints]}))
"""


class NewTest(TempDirTestCase):
    def new(self, *args):
        return run([binary("barsim"), "new", *map(str, args)])

    def test_the_template_passes_analyze_and_flies(self):
        path = self.tmp / "mine.toml"
        written = self.new(path)
        self.assertEqual(written.returncode, 0, written)
        self.assertEqual(path.read_bytes(), (SCENARIOS / "new.toml").read_bytes())
        analysis = run([binary("barsim"), "analyze", str(path), "--json"])
        self.assertEqual(analysis.returncode, 0, analysis)
        report = json.loads(analysis.stdout)
        self.assertTrue(report["hurwitz"], report["max_real_part"])
        self.assertLess(report["max_real_part"], 0)
        self.assertGreater(len(report["conditions"]), 0)
        for condition in report["conditions"]:
            self.assertTrue(condition["holds"], condition)
        out = self.tmp / "run"
        flown = run([binary("barsim"), "sim", str(path), "--out", str(out), "--no-plots", "--quiet"])
        self.assertEqual(flown.returncode, 0, flown)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertEqual(summary["scenario"], "mine")  # the template leaves the name to the file
        self.assertTrue(summary["converged"], summary["final"])
        self.assertLess(summary["final"]["position_error_m"], 0.02)
        for vehicle in summary["vehicles"].values():
            self.assertGreater(vehicle["min_tension_N"], 0)
        # The relative setpoints, as the parser resolved them: a climb, a move, a turn in place.
        targets = [p["target"] for p in summary["phases"] if p["kind"] in ("start", "setpoint")]
        self.assertEqual([t["position"] for t in targets], [[0, 0, 1], [0, 0, 1.5], [1, 0, 1.5], [1, 0, 1.5]])
        self.assertEqual([round(t["yaw_deg"], 9) for t in targets], [0, 0, 0, 45])
        # barsim animate and watch draw the same setpoints, and the bar between its tips.
        script_python = (BIN_DIR / "barsim-animate").read_text().splitlines()[0][2:].strip()
        drawn = run([script_python, "-c", GEOMETRY, str(BIN_DIR), str(out / "scenario.toml")])
        self.assertEqual(drawn.returncode, 0, drawn)
        geometry = json.loads(drawn.stdout)
        self.assertEqual(geometry["attachment"], [1.0, -1.0])
        for (position, direction), target in zip(geometry["setpoints"], targets, strict=True):
            self.assertEqual(position, target["position"])
            self.assertAlmostEqual(math.degrees(math.atan2(direction[1], direction[0])), target["yaw_deg"])

    def test_the_template_has_two_vehicles_a_timeline_and_explains_every_key(self):
        text = (SCENARIOS / "new.toml").read_text()
        scenario = tomllib.loads(text)
        first, second = scenario["world"]["vehicle"]
        self.assertNotEqual((first["mass"], first["cable_length"]), (second["mass"], second["cable_length"]))
        self.assertGreaterEqual(len(scenario["timeline"]["setpoint"]), 3)
        self.assertEqual(len(scenario["timeline"]["disturbance"]), 1)
        self.assertIn("length", scenario["world"]["bar"])
        self.assertTrue(any("offset" in s for s in scenario["timeline"]["setpoint"]))
        explained = set()  # every key is explained where it first appears, a repeated one may be bare
        for number, line in enumerate(text.splitlines(), 1):
            key = re.match(r"^\s*([a-z_0-9]+)\s*=", line)
            if key and key[1] not in explained:
                self.assertRegex(line, r"#\s*\S", f"new.toml:{number}: a key without a comment: {line}")
                explained.add(key[1])
        self.assertGreaterEqual(len(explained), 25)

    def test_from_a_shipped_scenario(self):
        path = self.tmp / "experiment-copy.toml"
        written = self.new("--from", "experiment", path)
        self.assertEqual(written.returncode, 0, written)
        self.assertEqual(tomllib.loads(path.read_text()), tomllib.loads((SCENARIOS / "experiment.toml").read_text()))
        self.assertEqual(path.read_bytes(), (SCENARIOS / "experiment.toml").read_bytes())
        unknown = self.new("--from", "nonesuch", self.tmp / "other.toml")
        self.assertEqual(unknown.returncode, 2, unknown)
        self.assertIn("--from nonesuch: there is no shipped scenario of that name", unknown.stderr)
        self.assertIn("expected one of " + ", ".join(SHIPPED), unknown.stderr)
        self.assertFalse((self.tmp / "other.toml").exists())

    def test_refuses_to_overwrite_unless_forced(self):
        path = self.tmp / "kept.toml"
        path.write_text("# mine\n")
        refused = self.new(path)
        self.assertEqual(refused.returncode, 2, refused)
        self.assertEqual(refused.stderr,
                         f"barsim: {path} exists: barsim new does not overwrite a file (--force replaces it)\n")
        self.assertEqual(path.read_text(), "# mine\n")
        forced = self.new("--force", "--quiet", path)
        self.assertEqual(forced.returncode, 0, forced)
        self.assertEqual(forced.stdout, "")
        self.assertEqual(path.read_bytes(), (SCENARIOS / "new.toml").read_bytes())

    def test_list_names_every_shipped_scenario(self):
        listed = self.new("--list")
        self.assertEqual(listed.returncode, 0, listed)
        self.assertEqual([line.split()[0] for line in listed.stdout.splitlines()], SHIPPED)
        self.assertIn("new", SHIPPED)
        self.assertIn("experiment", SHIPPED)
        missing = self.new()
        self.assertEqual(missing.returncode, 2, missing)
        self.assertIn("barsim new needs the FILE to write (or --list)", missing.stderr)


if __name__ == "__main__":
    unittest.main()
