"""barsim-campaign-plot on a hand-written campaign directory: a figure per varied
key (numeric, an array of numbers drawn at its length, text values; none for a
key held at one value) and the scatter of the two most influential keys, each readable
(figure_check.py); a directory whose files disagree is refused with exit 2.
Starts no DDS program."""
import csv
import json
import shutil
import subprocess
import unittest
from pathlib import Path

from barsim_testlib import BIN_DIR, TempDirTestCase, binary, png_size, run
from test_animate import script_python

CHECK = __file__.replace("test_campaign_plot.py", "figure_check.py")
KEYS = ["world.bar.mass", "world.vehicle[2].cable_length", "wind.velocity", "sensing.estimator",
        "control.bar_mass_estimate"]
COLUMNS = ["sample", "seed", *KEYS, "outcome", "reason", "converged", "min_tension", "max_tilt_deg",
           "settling_time", "final_position_error", "success", "trajectory_sha256"]
WINDS = ["[0.0, 0.0, 0.0]", "[1.0, 0.5, 0.0]", "[2.0, 1.0, 0.0]"]
ESTIMATORS = ['"none"', '"kalman"']


def sample(k):
    """Sample k of 12: the mass decides (success at most 2 kg); sample 7 refused, sample 9 stopped."""
    mass, length = 0.5 + 0.25 * ((k * 5) % 12), 1.1 + 0.02 * ((k * 7) % 12)
    row = {"sample": k, "seed": 1000 + k, "world.bar.mass": mass, "world.vehicle[2].cable_length": length,
           "wind.velocity": WINDS[k % 3], "sensing.estimator": ESTIMATORS[k % 2], "control.bar_mass_estimate": 1.48,
           "outcome": "completed",
           "reason": "", "converged": 1, "min_tension": round(8.0 - 2.0 * mass, 3), "max_tilt_deg": 5.0 + mass,
           "settling_time": 4.0, "final_position_error": 0.01, "success": int(mass <= 2.0),
           "trajectory_sha256": "ab" * 32}
    if k == 7:
        row.update({"outcome": "refused", "reason": "world.bar.mass = -0.1 is invalid, expected > 0", "converged": "",
                    "min_tension": "", "max_tilt_deg": "", "settling_time": "", "final_position_error": "",
                    "success": 0, "trajectory_sha256": ""})
    if k == 9:
        row.update({"outcome": "stopped", "reason": "cable 1 snapped", "success": 0, "settling_time": ""})
    return row


def group(values, members, rows):
    ok = sum(rows[i]["success"] for i in members)
    rate = ok / len(members)
    return {**values, "samples": len(members), "succeeded": ok, "success_rate": rate,
            "wilson_95": {"low": max(0.0, rate - 0.3), "high": min(1.0, rate + 0.3)}}


def summary(rows):
    """A summary.json of the rows' shape (its intervals are not Wilson's: the script draws what it reads)."""
    by_mass = sorted(range(len(rows)), key=lambda i: rows[i]["world.bar.mass"])
    by_length = sorted(range(len(rows)), key=lambda i: rows[i]["world.vehicle[2].cable_length"])

    def bins(order, key):
        chunks = [order[k:k + 3] for k in range(0, len(order), 3)]
        return [group({"low": rows[c[0]][key], "high": rows[c[-1]][key]}, c, rows) for c in chunks]

    def values(key, texts):
        return [group({"value": t}, [i for i, r in enumerate(rows) if r[key] == t], rows) for t in texts]

    sensitivity = [{"key": "world.bar.mass", "kind": "numeric", "bins": bins(by_mass, "world.bar.mass")},
                   {"key": "world.vehicle[2].cable_length", "kind": "numeric",
                    "bins": bins(by_length, "world.vehicle[2].cable_length")},
                   {"key": "wind.velocity", "kind": "categorical", "values": values("wind.velocity", WINDS)},
                   {"key": "sensing.estimator", "kind": "categorical",
                    "values": values("sensing.estimator", ESTIMATORS)},
                   {"key": "control.bar_mass_estimate", "kind": "numeric",  # one value: one bin, no figure
                    "bins": [group({"low": 1.48, "high": 1.48}, list(range(len(rows))), rows)]}]
    for s in sensitivity:
        rates = [g["success_rate"] for g in s.get("bins", s.get("values"))]
        s["spread"] = max(rates) - min(rates)
    ok = sum(r["success"] for r in rows)
    return {"samples": len(rows), "completed": 10, "stopped": 1, "refused": 1, "succeeded": ok,
            "success_rate": ok / len(rows), "wilson_95": {"low": 0.2, "high": 0.7}, "worst": [],
            "sensitivity": sensitivity,
            "most_influential": [s["key"] for s in sorted(sensitivity, key=lambda s: -s["spread"])]}


class CampaignPlotTest(TempDirTestCase):
    def write(self, name="campaign"):
        directory = self.tmp / name
        directory.mkdir()
        rows = [sample(k) for k in range(12)]
        with open(directory / "campaign.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
        (directory / "summary.json").write_text(json.dumps(summary(rows), indent=2))
        return directory

    def test_it_draws_a_figure_per_key_and_the_scatter(self):
        directory = self.write()
        result = run([binary("barsim-campaign-plot"), str(directory)])
        self.assertEqual(result.returncode, 0, result)
        expected = ["campaign-scatter.png", "campaign-success-sensing.estimator.png",
                    "campaign-success-wind.velocity.png", "campaign-success-world.bar.mass.png",
                    "campaign-success-world.vehicle.2.cable_length.png"]
        self.assertEqual(sorted(p.name for p in directory.glob("*.png")), expected)
        for name in expected:
            (width, height), size = png_size(directory / name)
            self.assertEqual((width, height), (900, 600), name)
            self.assertGreater(size, 20000, name)
            self.assertIn(f"wrote {directory / name}", result.stdout)
        self.assertEqual(run([binary("barsim-campaign-plot"), str(directory), "--quiet"]).stdout, "")

    def test_each_figure_is_readable(self):
        directory = self.write()
        result = subprocess.run([script_python(), CHECK, str(BIN_DIR), "campaign", str(directory)],
                                capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 0, result.stderr)
        problems = json.loads(result.stdout)
        self.assertEqual(len(problems), 5)
        self.assertEqual({name: found for name, found in problems.items() if found}, {})

    def test_what_it_reads_is_what_it_draws(self):
        directory = self.write()
        probe = ("import sys; from pathlib import Path; sys.path.insert(0, sys.argv[3]); import figure_check\n"
                 "m = figure_check.load_script(sys.argv[1], 'barsim-campaign-plot', 'barsim_campaign')\n"
                 "rows, summary, keys = m.load(Path(sys.argv[2]))\n"
                 "groups, axis = m.groups_of(summary['sensitivity'][2])\n"
                 "print(keys, axis, m.unit_of('world.vehicle[2].cable_length'), [round(g[0], 4) for g in groups],\n"
                 "      summary['most_influential'][0])\n")
        result = subprocess.run([script_python(), "-c", probe, str(BIN_DIR), str(directory), str(Path(CHECK).parent)],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stderr)
        # The wind's arrays at their lengths, 0, sqrt(1.25), sqrt(5) m/s; the cable length in metres.
        self.assertEqual(result.stdout.strip(),
                         f"{KEYS} length m [0.0, 1.118, 2.2361] world.bar.mass")

    def test_a_directory_whose_files_disagree_is_refused(self):
        directory = self.write()
        summary_path = directory / "summary.json"
        bad = json.loads(summary_path.read_text())
        bad["samples"] = 13
        summary_path.write_text(json.dumps(bad))
        result = run([binary("barsim-campaign-plot"), str(directory)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("12 rows, but", result.stderr)
        shutil.rmtree(directory)
        missing = run([binary("barsim-campaign-plot"), str(directory)])
        self.assertEqual(missing.returncode, 2, missing)
        self.assertIn("campaign.csv: missing", missing.stderr)


if __name__ == "__main__":
    unittest.main()
