"""Every figure barsim draws is readable at its saved size: no two texts overlap, none is cut off or tiny,
every axis and colour bar has a unit, no legend covers data (figure_check.py, on the Figure objects the
scripts build from real run and map directories)."""
import importlib.machinery
import importlib.util
import json
import math
import re
import shutil
import subprocess
import unittest

from barsim_testlib import (BIN_DIR, INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, SCENARIOS, SOURCE_DIR, TempDirTestCase,
                            binary, run)
from test_animate import PUSHED, cable_probe, make_old, script_python, write_cable_columns

CHECK = __file__.replace("test_figures.py", "figure_check.py")
RUN_FIGURES = {"bar_position.png", "bar_attitude.png", "vehicle_positions.png", "inputs.png", "integrators.png",
               "tensions.png", "overview.png"}
TIMING_DOMAIN = 143

# Events crowded together: a disturbance at the time of a setpoint, a long label near the end.
CROWDED = PUSHED + """
[[timeline.setpoint]]
time = 2.0
position = [0.0, 0.0, 0.6]
label = "climb 10 cm"

[[timeline.setpoint]]
time = 7.5
position = [0.1, 0.0, 0.6]
yaw_deg = 20.0
label = "a setpoint with a long label just before the end"
"""

# Eight labelled setpoints a second apart: on the overview's half-width panels their labels need rows.
PACKED_LABELS = [f"setpoint {k}: x to {k / 10:.1f} m" for k in range(1, 9)]
PACKED = (INTEGRATION_SCENARIOS / "quick.toml").read_text() + "".join(f"""
[[timeline.setpoint]]
time = {k - 0.5}
position = [{k / 10:.1f}, 0.0, 0.5]
label = "{label}"
""" for k, label in enumerate(PACKED_LABELS, 1))


def check(*args):
    """figure_check.py's problems, {figure: [problem, ...]}."""
    result = subprocess.run([script_python(), CHECK, str(BIN_DIR), *args], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


class FiguresTest(TempDirTestCase):
    maxDiff = None

    def simulate(self, scenario, name):
        out = self.tmp / name
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        return out

    def assertReadable(self, problems, figures):
        self.assertEqual(set(problems), set(figures))
        self.assertEqual({name: found for name, found in problems.items() if found}, {})

    def test_the_check_finds_each_fault(self):
        problems = check("selftest")
        self.assertEqual(problems["overlapping texts"],
                         ["text 'first label' overlaps text 'second label' by 59 x 12 px"])
        self.assertEqual(problems["a label without a unit"],
                         ["axes 'an axes': x label 'time': expected a unit in brackets"])
        self.assertEqual(problems["a legend over the line"],
                         ["legend ('rising', ...) covers line 'rising' of axes ''"])
        self.assertEqual(problems["a colour bar without a unit"],
                         ["colour bar 'largest real part': expected a label with a unit in brackets"])
        self.assertEqual(problems["a text off the figure"],
                         ["text 'far right' is cut off at the figure's edge",
                          "text 'far right' is 5 pt, below 7 pt"])

    def test_the_figures_of_a_run_are_readable(self):
        for scenario, name in [(SCENARIOS / "experiment.toml", "experiment"),
                               (INTEGRATION_SCENARIOS / "quick.toml", "quick"),
                               (self.write_scenario("crowded.toml", CROWDED), "crowded")]:
            with self.subTest(name):
                self.assertReadable(check("plot", str(self.simulate(scenario, name))), RUN_FIGURES)

    def test_the_overviews_event_labels_are_all_drawn_and_none_overlaps(self):
        out = self.simulate(self.write_scenario("packed.toml", PACKED), "packed")
        self.assertReadable(check("plot", str(out)), RUN_FIGURES)  # no two texts' extents overlap
        labels = [t for t in check("texts", str(out), "overview.png") if t[0] in PACKED_LABELS]
        # Each label on both panels that carry the events (bar position, bar attitude): none dropped to
        # make room, and in rows, since a second is too little for one on a half-width panel.
        self.assertEqual(sorted(t[0] for t in labels), sorted(PACKED_LABELS * 2))
        rows = {round(y0) for _, _, y0, _, _ in labels}
        self.assertGreaterEqual(len(rows), 3, f"the labels sit in {len(rows)} rows: the case does not crowd them")

    def test_the_timing_figure_of_a_realtime_run_is_readable(self):
        out = self.tmp / "realtime"
        result = run([binary("barsim"), "run", str(INTEGRATION_SCENARIOS / "quick.toml"), "--out", str(out),
                      "--clock", "realtime", "--duration", "1", "--domain", str(TIMING_DOMAIN), "--dds-config",
                      str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=120)
        self.assertEqual(result.returncode, 0, result)
        self.assertReadable(check("plot", str(out)), RUN_FIGURES | {"timing.png"})
        # Ages and lateness all within one decade (a quiet machine's 1 s run): a log axis labels its minor
        # ticks then, one over the other, unless the figure keeps to whole decades.
        narrow = self.tmp / "narrow"
        shutil.copytree(out, narrow)
        summary = json.loads((narrow / "summary.json").read_text())
        one_decade = {"upper_ms": [10.5, 11.0, 11.5, 12.0], "count": [3, 40, 900, 57]}
        summary["step_lateness"]["histogram"] = one_decade
        for vehicle in summary["commands"].values():
            vehicle["age_histogram"] = one_decade
        (narrow / "summary.json").write_text(json.dumps(summary))
        self.assertReadable(check("plot", str(narrow)), RUN_FIGURES | {"timing.png"})

    def tension_axes(self, out):
        """Per figure (tensions.png, overview.png): the slack bands by cable (x extents [s]), the legend
        entries of the bands, the snap ticks (label, points [s, N]) and the legend, as barsim-plot drew them."""
        found = {}
        for name, ax in cable_probe("tensions", str(out)).items():
            colour = {i: next(line["colour"] for line in ax["lines"] if line["label"].startswith(f"$T_{i}$"))
                      for i in (1, 2)}
            bands = {i: [s["x"] for s in ax["spans"] if s["colour"] == colour[i]] for i in (1, 2)}
            named = sorted((s["label"], s["colour"] == colour[int(s["label"][6])]) for s in ax["spans"]
                           if s["label"].startswith("cable "))
            snaps = {line["label"]: (line["points"], line["marker"], line["colour"] == colour[int(line["label"][6])])
                     for line in ax["lines"] if "snap" in line["label"]}
            found[name] = bands, named, snaps, ax["legend"]
        return found

    def test_the_tension_plot_shades_the_slack_intervals_and_marks_the_snaps(self):
        out = self.simulate(INTEGRATION_SCENARIOS / "quick.toml", "slack")
        make_old(out)
        times = write_cable_columns(out, slack={1: [(2.0, 3.0)], 2: [(6.5, None)]}, impulses={1: {3.0: 0.25}})
        first = lambda at: next(t for t in times if t >= at - 1e-9)  # noqa: E731 (the row of a time)
        with self.subTest("from the trajectory's columns"):
            for name, (bands, named, snaps, legend) in self.tension_axes(out).items():
                self.assertEqual(bands, {1: [[first(2.0), first(3.0)]], 2: [[first(6.5), times[-1]]]}, name)
                self.assertEqual(named, [("cable 1 slack", True), ("cable 2 slack", True)], name)
                self.assertEqual(snaps, {"cable 1 snap: 0.25 N s": ([[first(3.0), 0.0]], "|", True)}, name)
                self.assertEqual([e for e in legend if e.startswith("cable")],
                                 ["cable 1 slack", "cable 2 slack", "cable 1 snap: 0.25 N s"], name)
        # summary.json's intervals and snaps, exact in time, come before the rows' (left as they were).
        summary = json.loads((out / "summary.json").read_text())
        summary["cables"] = {
            "slack_intervals": [{"cable": 1, "start_s": 1.234, "end_s": 2.5, "duration_s": 1.266},
                                {"cable": 2, "start_s": 7.25, "end_s": None, "duration_s": 0.75},
                                {"cable": 1, "start_s": 4.0, "end_s": 4.5, "duration_s": 0.5}],
            "snaps": [{"t_s": 4.5, "cable": 1, "impulse_N_s": 0.12, "energy_lost_J": 0.01, "taut_after": True},
                      {"t_s": 2.5, "cable": 1, "impulse_N_s": 0.3125, "energy_lost_J": 0.05, "taut_after": True}]}
        (out / "summary.json").write_text(json.dumps(summary))
        with self.subTest("from summary.json"):
            for name, (bands, named, snaps, legend) in self.tension_axes(out).items():
                self.assertEqual(bands, {1: [[1.234, 2.5], [4.0, 4.5]], 2: [[7.25, times[-1]]]}, name)
                self.assertEqual(named, [("cable 1 slack", True), ("cable 2 slack", True)], name)  # once each
                self.assertEqual(snaps, {"cable 1 snaps: 0.312, 0.12 N s": ([[2.5, 0.0], [4.5, 0.0]], "|", True)},
                                 name)
        self.assertReadable(check("plot", str(out)), RUN_FIGURES)
        summary["cables"]["snaps"] = [{"t_s": 1.0 + k, "cable": 2, "impulse_N_s": 0.1 * k} for k in range(1, 6)]
        (out / "summary.json").write_text(json.dumps(summary))
        with self.subTest("many snaps"):
            for name, (_, _, snaps, _) in self.tension_axes(out).items():
                self.assertEqual(list(snaps), ["cable 2: 5 snaps, up to 0.5 N s"], name)
        summary["cables"]["slack_intervals"] = [{"cable": 3, "start_s": 1.0, "end_s": 2.0}]
        (out / "summary.json").write_text(json.dumps(summary))
        result = run([binary("barsim"), "plot", str(out)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("summary.json: cables.slack_intervals: expected entries with cable (1 or 2)", result.stderr)

    def test_an_old_run_directory_plots_its_cables_as_taut(self):
        out = self.simulate(INTEGRATION_SCENARIOS / "quick.toml", "old")
        make_old(out)  # no cable columns, no cables in summary.json
        for name, (bands, named, snaps, legend) in self.tension_axes(out).items():
            self.assertEqual((bands, named, snaps), ({1: [], 2: []}, [], {}), name)
            self.assertEqual(legend, ["$T_1$ (cable of vehicle 1)", "$T_2$ (cable of vehicle 2)"], name)
        result = run([binary("barsim"), "plot", str(out), "--quiet"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue((out / "tensions.png").is_file())

    def test_a_slack_cable_is_a_curve_of_its_length_between_its_ends_below_its_chord(self):
        cases = {"sideways and up": ([0.3, -0.2, 0.5], [0.9, 0.1, 1.4], 1.45),  # chord 1.12 m
                 "nearly taut": ([0.0, 0.0, 0.5], [0.2, 0.0, 1.68], 1.2),  # chord 1.197 m
                 "below its attachment": ([1.0, 1.0, 2.0], [1.3, 1.4, 1.6], 1.0),
                 "nearly vertical": ([0.0, 0.0, 0.0], [0.01, 0.0, 0.7], 1.0)}
        for name, (a, b, length) in cases.items():
            with self.subTest(name):
                curve = cable_probe("sag", *a, *b, length, 20001)
                self.assertLess(math.dist(a, b), length)
                self.assertEqual(len(curve), 20001)
                self.assertAlmostEqual(sum(math.dist(p, q) for p, q in zip(curve, curve[1:])), length, delta=1e-6)
                self.assertEqual((curve[0], curve[-1]), (a, b))
                horizontal = math.hypot(b[0] - a[0], b[1] - a[1])
                for point in curve[1:-1]:
                    along = ((point[0] - a[0]) * (b[0] - a[0]) + (point[1] - a[1]) * (b[1] - a[1])) / horizontal
                    across = ((point[0] - a[0]) * (b[1] - a[1]) - (point[1] - a[1]) * (b[0] - a[0])) / horizontal
                    self.assertAlmostEqual(across, 0.0, places=9)  # in the vertical plane through a and b
                    self.assertTrue(0 < along < horizontal)
                    chord = a[2] + along / horizontal * (b[2] - a[2])
                    self.assertLess(point[2], chord, f"{point} is not below the chord")
        with self.subTest("straight above its attachment: down from both ends"):
            curve = cable_probe("sag", 0.0, 0.0, 1.0, 0.0, 0.0, 1.6, 1.0, 24)
            self.assertEqual(curve, [[0.0, 0.0, 1.0], [0.0, 0.0, 0.8], [0.0, 0.0, 1.6]])

    def test_the_maps_are_readable(self):
        quick = str(INTEGRATION_SCENARIOS / "quick.toml")
        for name, axes in [("gains", ["--x", "control.k_r=0.4:2.0:9", "--y", "control.kp_x=1.0:3.0:5",
                                      "--mark", "1.0,2.0,another pairing"]),
                           ("force", ["--x", "pitch_deg=0:88:5", "--y", "normal_force_ratio=-4:1:3"]),
                           ("cables", ["--x", "world.vehicle[1].cable_length=0.5:2.5:6",
                                       "--y", "world.vehicle[2].cable_length=0.5:2.5:6"])]:
            with self.subTest(name):
                out = self.tmp / name
                result = run([binary("barsim"), "map", quick, *axes, "--out", str(out), "--quiet", "--no-plots"],
                             timeout=300)
                self.assertEqual(result.returncode, 0, result)
                self.assertReadable(check("map", str(out)), {"map.png"})

    def test_the_frames_of_an_animation_are_readable(self):
        out = self.simulate(self.write_scenario("pushed.toml", CROWDED), "pushed")
        times = ["0", "2.1", "8"]
        self.assertReadable(check("animate", str(out), *times), {f"animation at t = {t} s" for t in times})

    def test_the_units_of_the_map_axes_are_the_scenario_docs(self):
        """barsim-map-plot's units, against docs/scenario.md's tables ("-" there is "1" on a map)."""
        loader = importlib.machinery.SourceFileLoader("barsim_map", str(BIN_DIR / "barsim-map-plot"))
        barsim_map = importlib.util.module_from_spec(importlib.util.spec_from_loader("barsim_map", loader))
        loader.exec_module(barsim_map)
        documented, table = {}, ""
        for line in (SOURCE_DIR / "docs" / "scenario.md").read_text().splitlines():
            heading = re.match(r"### `\[+([a-z.]+)\]+`", line)
            table = heading.group(1) if heading else table
            row = re.match(r"\| (`[a-z_]+`(?:, `[a-z_]+`)*) \| ([^|]+) \|", line)
            for name in re.findall(r"`([a-z_]+)`", row.group(1)) if row else []:
                key = name if table == "timeline.setpoint" else f"{table}.{name}"
                documented[key] = row.group(2).strip().replace("–", "1")
        self.assertEqual({key: documented.get(key) for key in barsim_map.UNITS}, barsim_map.UNITS)
        self.assertEqual(barsim_map.axis_label("world.vehicle[2].cable_length"), "world.vehicle[2].cable_length [m]")


if __name__ == "__main__":
    unittest.main()
