"""barsim animate (a video of a run directory) and barsim watch (a live window, here under Xvfb)."""
import csv
import json
import math
import os
import subprocess
import threading
import time
import tomllib
import unittest
from pathlib import Path

from barsim_testlib import (BIN_DIR, INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, Processes, TempDirTestCase, Xvfb,
                            binary, read_json, run)

# A sideways push on vehicle 1 from t = 2 s, so that a frame at 2.1 s shows a disturbance arrow
# and the bar away from its setpoint.
PUSHED = (INTEGRATION_SCENARIOS / "quick.toml").read_text() + """
[[timeline.disturbance]]
time = 2.0
duration = 0.5
target = "vehicle1"
force = [0.0, 15.0, 0.0]
label = "push on vehicle 1"
"""
COLORS = {"bar": (0x20, 0x20, 0x20), 1: (0x1f, 0x5f, 0xbf), 2: (0xe8, 0x59, 0x0c)}
CABLE_PROBE = Path(__file__).resolve().parent / "cable_probe.py"
WATCH_DOMAIN = 112


def script_python():
    """The interpreter the installed scripts run with (their #! line): matplotlib is Debian's."""
    return (BIN_DIR / "barsim-animate").read_text().splitlines()[0][2:].strip()


# Sets a scene up as barsim-animate does (its own Animation class), shows its first frame, and prints
# what the drawing holds: the screen coordinates of the artists and, in pixels, of named world points.
PROBE = r"""
import importlib.machinery, importlib.util, json, sys
bin_dir = sys.argv[1]
sys.path.insert(0, bin_dir)
loader = importlib.machinery.SourceFileLoader("barsim_animate", bin_dir + "/barsim-animate")
animate = importlib.util.module_from_spec(importlib.util.spec_from_loader("barsim_animate", loader))
loader.exec_module(animate)
a = animate.Animation(animate.parse_arguments(sys.argv[2:]))
scene, k = a.scene, a.scene.trajectory.row_at(a.times[0])
scene.show(k, a.first)
a.canvas.draw()
to_pixels = lambda uv: [float(v) for v in scene.ax.transData.transform(uv)]
tr, g = scene.trajectory, scene.geometry
world = {"centre": tr.p[k], "end1": tr.p[k] + g.attachment[1] * tr.n[k], "end2": tr.p[k] + g.attachment[2] * tr.n[k],
         "vehicle1": tr.vehicle[1][k], "vehicle2": tr.vehicle[2][k]}
print(json.dumps({
    "t": float(tr.t[k]),
    "bar": [list(map(float, xs)) for xs in scene.bar.get_data()],
    "cable1": [list(map(float, xs)) for xs in scene.cables[1].get_data()],
    "cable2": [list(map(float, xs)) for xs in scene.cables[2].get_data()],
    "thrust1": [list(map(float, end)) for end in scene.thrusts[1].ends],
    "pushes": [[p.get_visible(), list(map(float, p.ends[1]))] for p in scene.pushes],
    "overlay": scene.overlay.get_text(),
    "pixels": {name: to_pixels(scene.camera.project(p)) for name, p in world.items()},
}))
"""


def trajectory_row(run_dir, t):
    """The row of trajectory.csv at time t, as floats, read here independently of the scripts."""
    with open(run_dir / "trajectory.csv", newline="") as f:
        for row in csv.DictReader(f):
            if abs(float(row["t"]) - t) < 1e-9:
                return {k: float(v) for k, v in row.items()}
    raise AssertionError(f"no row at t = {t}")


def vector(row, prefix):
    return [row[f"{prefix}_{axis}"] for axis in "xyz"]


CABLE_COLUMNS = ["taut1", "taut2", "impulse1", "impulse2"]


def write_cable_columns(run_dir, slack=None, impulses=None, moved=None):
    """Rewrites run_dir's trajectory.csv with the cable columns at its end, as the plant writes them:
    taut{i} 0 over each [start, end) of slack[i] (end None: to the end), else 1; impulse{i} the value of
    impulses[i][t] at the row of time t, else 0; moved {t: {column: value}} overrides values at the row of
    time t. Columns of that name already in the file are replaced. Returns the rows' times."""
    slack, impulses, moved = slack or {}, impulses or {}, moved or {}
    with open(run_dir / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    header = [c for c in rows[0] if c not in CABLE_COLUMNS] + CABLE_COLUMNS
    times = [float(row["t"]) for row in rows]
    for row, t in zip(rows, times):
        for i in (1, 2):
            inside = any(start <= t + 1e-9 and (end is None or t + 1e-9 < end) for start, end in slack.get(i, []))
            row[f"taut{i}"] = "0" if inside else "1"
            row[f"impulse{i}"] = next((repr(j) for at, j in impulses.get(i, {}).items() if abs(at - t) < 1e-9), "0")
        for at, values in moved.items():
            if abs(at - t) < 1e-9:
                row.update({column: repr(value) for column, value in values.items()})
    with open(run_dir / "trajectory.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=header, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    return times


def make_old(run_dir):
    """run_dir as a run written before the cable columns and summary.json's cables existed."""
    with open(run_dir / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    with open(run_dir / "trajectory.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=[c for c in rows[0] if c not in CABLE_COLUMNS], extrasaction="ignore",
                                lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    if (run_dir / "summary.json").exists():
        summary = read_json(run_dir / "summary.json")
        summary.pop("cables", None)
        (run_dir / "summary.json").write_text(json.dumps(summary))


def cable_probe(*args):
    """cable_probe.py's answer (under the scripts' interpreter)."""
    result = run([script_python(), str(CABLE_PROBE), str(BIN_DIR), *map(str, args)], timeout=300)
    assert result.returncode == 0, result
    return json.loads(result.stdout)


def frame_pixels(video, width, height, index=0):
    """Frame index of a video as rows of (r, g, b), decoded by ffmpeg."""
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(video), "-vf", f"select=eq(n\\,{index})", "-frames:v",
                          "1", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"], capture_output=True, timeout=60).stdout
    assert len(raw) == width * height * 3, f"{video}: frame {index} has {len(raw)} bytes, not {width}x{height}x3"
    return raw


def near_colour(raw, width, x, y, colour, radius=3, tolerance=70):
    """True if a pixel within radius of (x, y) (pixels, y down) is within tolerance of colour."""
    for j in range(max(0, y - radius), y + radius + 1):
        for i in range(max(0, x - radius), min(width, x + radius + 1)):
            offset = 3 * (j * width + i)
            if offset + 3 <= len(raw) and math.dist(raw[offset:offset + 3], colour) < tolerance:
                return True
    return False


def probe(*args):
    result = run([script_python(), "-c", PROBE, str(BIN_DIR), *map(str, args)], timeout=120)
    assert result.returncode == 0, result
    return json.loads(result.stdout)


def ffprobe(video):
    result = run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                  "stream=width,height,nb_read_frames,codec_name:format=duration", "-of", "json", str(video)])
    assert result.returncode == 0, result
    info = json.loads(result.stdout)
    return info["streams"][0], float(info["format"]["duration"])


class AnimateTest(TempDirTestCase):
    def simulate(self, text=PUSHED, *extra):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(self.write_scenario("pushed.toml", text)), "--out", str(out),
                      "--quiet", "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        return out

    def animate(self, out, *args, status=0):
        result = run([binary("barsim"), "animate", str(out), *map(str, args)], timeout=300)
        self.assertEqual(result.returncode, status, result)
        return result

    def test_a_frame_puts_the_bar_cables_and_vehicles_where_the_trajectory_says(self):
        out = self.simulate()
        scenario = tomllib.loads((out / "scenario.toml").read_text())
        d = {int(v["id"]): v["attachment"] for v in scenario["world"]["vehicle"]}
        for view, axes in [("top", (0, 1)), ("side", (0, 2))]:
            with self.subTest(view=view):
                drawn = probe(out, "--view", view, "--from", 2.1, "--to", 2.5)
                row = trajectory_row(out, drawn["t"])
                self.assertAlmostEqual(drawn["t"], 2.1, places=9)
                p, n = vector(row, "p"), vector(row, "n")
                ends = [[p[a] + d[i] * n[a] for a in range(3)] for i in (1, 2)]
                screen = lambda point: [point[axes[0]], point[axes[1]]]  # noqa: E731 (top: x, y; side: x, z)
                bar_u, bar_v = drawn["bar"]
                for j in (0, 1):
                    self.assertAlmostEqual(bar_u[j], screen(ends[j])[0], places=9)
                    self.assertAlmostEqual(bar_v[j], screen(ends[j])[1], places=9)
                for i in (1, 2):
                    (u0, u1), (v0, v1) = drawn[f"cable{i}"]
                    self.assertEqual([round(u0, 9), round(v0, 9)], [round(c, 9) for c in screen(ends[i - 1])])
                    self.assertEqual([round(u1, 9), round(v1, 9)], [round(c, 9) for c in screen(vector(row, f"p{i}"))])
                # cable i ends l_i from its attachment: the projections are of the true geometry
                length = math.dist(ends[0], vector(row, "p1"))
                self.assertAlmostEqual(length, scenario["world"]["vehicle"][0]["cable_length"], places=6)
                tail, tip = drawn["thrust1"]
                thrust = vector(row, "thrust1")
                self.assertEqual([round(c, 9) for c in tail], [round(c, 9) for c in screen(vector(row, "p1"))])
                scale = (tip[1] - tail[1]) / screen(thrust)[1]  # one factor m/N for the whole arrow
                self.assertGreater(scale, 0)
                self.assertAlmostEqual(tip[0] - tail[0], scale * screen(thrust)[0], places=9)
                self.assertEqual(drawn["pushes"][0][0], True, "the push acts at t = 2.1 s: its arrow is shown")
                self.assertEqual([round(c, 9) for c in drawn["pushes"][0][1]],
                                 [round(c, 9) for c in screen(vector(row, "p1"))], "the arrow ends on vehicle 1")
                self.assertIn("t =    2.10 s", drawn["overlay"])
                self.assertIn(f"T1 = {row['T1']:6.2f} N", drawn["overlay"])
                self.assertIn("push on vehicle 1", drawn["overlay"])

    def test_a_slack_cable_hangs_its_length_below_its_chord_and_a_taut_one_is_straight(self):
        out = self.simulate()
        scenario = tomllib.loads((out / "scenario.toml").read_text())
        vehicle1 = next(v for v in scenario["world"]["vehicle"] if v["id"] == 1)
        row = trajectory_row(out, 2.1)
        end1 = [p + vehicle1["attachment"] * n for p, n in zip(vector(row, "p"), vector(row, "n"))]
        # Vehicle 1 0.5 m along x and 0.9 m above its attachment: a chord of 1.03 m, the cable 1.45 m long,
        # hanging in the plane y = const, which the side view (x to the right, z up) shows undistorted.
        closer = [end1[0] + 0.5, end1[1], end1[2] + 0.9]
        at_closer = dict(zip(["p1_x", "p1_y", "p1_z"], closer))
        write_cable_columns(out, slack={1: [(2.1, 2.11), (2.3, 2.31)]}, moved={2.1: at_closer, 2.2: at_closer})
        drawn = probe(out, "--view", "side", "--from", 2.1, "--to", 2.5)
        (u, v), (u2, _) = drawn["cable1"], drawn["cable2"]
        self.assertGreater(len(u), 2, "the slack cable is drawn as a straight line")
        self.assertEqual(len(u2), 2, "the taut cable 2 is not a straight line")
        self.assertEqual([round(u[0], 9), round(v[0], 9)], [round(end1[0], 9), round(end1[2], 9)])
        self.assertEqual([round(u[-1], 9), round(v[-1], 9)], [round(closer[0], 9), round(closer[2], 9)])
        drawn_length = sum(math.dist(p, q) for p, q in zip(zip(u, v), zip(u[1:], v[1:])))
        self.assertLess(drawn_length, vehicle1["cable_length"])  # a polyline through points of the curve
        self.assertAlmostEqual(drawn_length, vehicle1["cable_length"], delta=0.01)
        for x, z in zip(u[1:-1], v[1:-1]):
            self.assertTrue(u[0] < x < u[-1], f"a point at x = {x} is not between the ends")
            chord = v[0] + (x - u[0]) / (u[-1] - u[0]) * (v[-1] - v[0])
            self.assertLess(z, chord - 1e-6, f"the point at x = {x} is not below the chord")
        self.assertRegex(drawn["overlay"], r"T1 = +-?[0-9.]+ N \(slack\)   T2 = +-?[0-9.]+ N\n")
        for t, slack, why in [(2.2, False, "taut by its flag, though closer than its length"),
                              (2.3, True, "slack by its flag, but as far as its length")]:
            with self.subTest(why):
                drawn = probe(out, "--view", "side", "--from", t, "--to", 2.5)
                self.assertEqual(len(drawn["cable1"][0]), 2, f"a cable {why} is not a straight line")
                self.assertEqual("N (slack)" in drawn["overlay"], slack, drawn["overlay"])
        self.animate(out, "--from", 2.0, "--to", 2.3, "--fps", 10, "--quiet")
        self.assertEqual(int(ffprobe(out / "animation.mp4")[0]["nb_read_frames"]), 4)

    def test_the_rendered_frame_has_the_vehicles_and_the_bar_at_their_pixels(self):
        out = self.simulate()
        width, height = 640, 480
        args = ("--view", "top", "--from", 2.1, "--to", 2.2, "--fps", 10, "--size", f"{width}x{height}")
        drawn = probe(out, *args)
        self.animate(out, *args, "--quiet")
        raw = frame_pixels(out / "animation.mp4", width, height)
        pixel = {name: (round(x), round(height - y)) for name, (x, y) in drawn["pixels"].items()}
        for i in (1, 2):
            self.assertTrue(near_colour(raw, width, *pixel[f"vehicle{i}"], COLORS[i]),
                            f"vehicle {i}'s colour is not at its pixel {pixel[f'vehicle{i}']}")
            self.assertFalse(near_colour(raw, width, *pixel[f"vehicle{i}"], COLORS[3 - i]),
                             f"vehicle {3 - i}'s colour is at vehicle {i}'s pixel")
        for end in ("end1", "end2"):  # halfway between the centre and each end: the bar
            x = (pixel["centre"][0] + pixel[end][0]) // 2
            y = (pixel["centre"][1] + pixel[end][1]) // 2
            self.assertTrue(near_colour(raw, width, x, y, COLORS["bar"]), f"no bar at ({x}, {y})")
        self.assertFalse(near_colour(raw, width, width - 10, 10, COLORS["bar"], radius=2), "a corner is not blank")

    def test_the_video_decodes_with_the_duration_frames_and_size_asked_and_a_small_gif(self):
        out = self.simulate()
        result = self.animate(out, "--from", 1, "--to", 3, "--speed", 2, "--fps", 20, "--size", "480x270", "--gif",
                              "--view", "side")
        self.assertIn("21 frames, 480x270 at 20 frames/s, t = 1 to 3 s of the run at x2", result.stdout)
        stream, duration = ffprobe(out / "animation.mp4")
        self.assertEqual((stream["codec_name"], stream["width"], stream["height"]), ("h264", 480, 270))
        self.assertEqual(int(stream["nb_read_frames"]), 21)  # 2 s of the run at x2 and 20 frames/s, both ends
        self.assertAlmostEqual(duration, 21 / 20, delta=0.06)
        gif = (out / "animation.gif").read_bytes()
        self.assertEqual(gif[:6], b"GIF89a")
        self.assertEqual(int.from_bytes(gif[6:8], "little"), 480)
        self.assertLess(len(gif), 3_000_000)

    def test_the_whole_run_at_the_default_settings(self):
        out = self.simulate()
        self.animate(out, "--quiet")
        stream, duration = ffprobe(out / "animation.mp4")
        self.assertEqual((stream["width"], stream["height"]), (1280, 720))
        self.assertEqual(int(stream["nb_read_frames"]), 8 * 30 + 1)  # t = 0 to 8 s in real time, both ends
        self.assertAlmostEqual(duration, (8 * 30 + 1) / 30, delta=0.05)

    def test_a_directory_without_a_trajectory_or_a_scenario_fails_clearly(self):
        (self.tmp / "empty").mkdir()
        result = self.animate(self.tmp / "empty", status=2)
        self.assertIn("trajectory.csv: missing", result.stderr)
        out = self.simulate()
        (out / "scenario.toml").unlink()
        result = self.animate(out, status=2)
        self.assertIn("scenario.toml: missing", result.stderr)
        self.assertFalse((out / "animation.mp4").exists())
        result = self.animate(self.tmp / "nowhere", status=2)
        self.assertIn("nowhere: not a directory", result.stderr)

    def test_a_malformed_row_fails_and_a_cut_last_row_is_left_out_saying_so(self):
        out = self.simulate()
        text = (out / "trajectory.csv").read_text()
        lines = text.splitlines()
        (out / "trajectory.csv").write_text("\n".join(lines[:5] + ["0.1,abc" + lines[5][lines[5].index(",", 4):]]
                                                      + lines[6:]) + "\n")
        result = self.animate(out, status=2)
        self.assertIn("trajectory.csv:6: malformed row", result.stderr)
        (out / "trajectory.csv").write_text(text[:-len(lines[-1]) // 2 - 1])  # the last row half written
        result = self.animate(out, "--fps", 10)
        self.assertIn(f"trajectory.csv:{len(lines)}: the last row is cut short: left out", result.stderr)
        stream, _ = ffprobe(out / "animation.mp4")
        self.assertEqual(int(stream["nb_read_frames"]), 80)  # t = 0 to 7.9 s: the row of 8 s is cut, 7.99 s kept

    def test_a_run_that_stopped_early_is_animated_as_far_as_it_goes_saying_so(self):
        out = self.simulate(PUSHED)
        summary = read_json(out / "summary.json")
        summary["status"], summary["reason"] = "failed", "plant stopped at step 300 (killed)"
        (out / "summary.json").write_text(json.dumps(summary))
        lines = (out / "trajectory.csv").read_text().splitlines(keepends=True)
        (out / "trajectory.csv").write_text("".join(lines[:302]))  # rows of t = 0 to 3.00 s
        result = self.animate(out, "--fps", 10)
        self.assertIn("the run did not complete (status: failed: plant stopped at step 300 (killed)); its rows end "
                      "at t = 3 s of 8 s: animating what exists", result.stderr)
        self.assertEqual(int(ffprobe(out / "animation.mp4")[0]["nb_read_frames"]), 31)
        result = self.animate(out, "--from", 4, status=2)
        self.assertIn("--from 4: expected an instant in [0, 3) s, the rows of the run", result.stderr)


def content(raw, width, x0, y0, x1, y1):
    """(share of non-white pixels, number of distinct colours) in a rectangle of a screenshot."""
    colours, ink, total = set(), 0, 0
    for y in range(y0, y1, 2):
        row = raw[3 * (y * width + x0):3 * (y * width + x1)]
        for i in range(0, len(row), 6):
            pixel = row[i:i + 3]
            colours.add(pixel)
            ink += pixel != b"\xff\xff\xff"
            total += 1
    return ink / total, len(colours)


class WatchTest(TempDirTestCase):
    def watch(self, procs, display, out, *args):
        env = dict(os.environ, DISPLAY=display)
        return procs.start("watch", [binary("barsim"), "watch", str(out), *map(str, args)], env=env)

    def test_watch_follows_a_realtime_barsim_run_draws_it_and_ends_with_it(self):
        out = self.tmp / "live"
        with Processes(self.tmp) as procs:
            xvfb = Xvfb(procs)
            self.addCleanup(xvfb.stop)
            watch = self.watch(procs, xvfb.display, out, "--wait", 30)  # before the run directory exists
            launcher = procs.start("run", [binary("barsim"), "run", str(INTEGRATION_SCENARIOS / "quick.toml"), "--out",
                                           str(out), "--clock", "realtime", "--domain", str(WATCH_DOMAIN),
                                           "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots"])
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and not self._rows_at_least(out, 200):
                time.sleep(0.1)
            self.assertTrue(self._rows_at_least(out, 200), procs.output(launcher))
            time.sleep(1.0)
            shot = xvfb.screenshot()
            ink, colours = content(shot, xvfb.width, 0, 0, 1280, 700)
            self.assertGreater(ink, 0.02, "the window is blank")
            self.assertGreater(colours, 30, "the window has too few colours to be the scene")
            for colour in (COLORS[1], COLORS[2], COLORS["bar"]):
                self.assertIn(bytes(colour), shot, f"no pixel of the scene's colour {colour}")
            first = shot[:3 * xvfb.width * 60]  # the overlay's rows: its time changes with every new row
            time.sleep(1.0)
            later = xvfb.screenshot()[:3 * xvfb.width * 60]
            self.assertEqual(procs.wait(launcher, 60), 0, procs.output(launcher))
            self.assertEqual(procs.wait(watch, 30), 0, procs.output(watch))
            rows = read_json(out / "summary.json")["rows"]
            self.assertIn(f"the run ended (completed): {rows} rows to t = 8 s", procs.output(watch))
            self.assertNotEqual(first, later, "the window did not follow the new rows")
            _, colours_after = content(xvfb.screenshot(), xvfb.width, 0, 0, 1280, 700)
            self.assertLessEqual(colours_after, 2, "the window is still there after the run ended")

    def run_to_write(self, name):
        """A run directory holding only the scenario, and the lines of the trajectory.csv a simulation of
        it wrote, for the test to write into the directory as a run would."""
        source = self.tmp / "source"
        result = run([binary("barsim"), "sim", str(INTEGRATION_SCENARIOS / "quick.toml"), "--out", str(source),
                      "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        out = self.tmp / name
        out.mkdir()
        (out / "scenario.toml").write_text((source / "scenario.toml").read_text())
        return out, (source / "trajectory.csv").read_text().splitlines(keepends=True)

    def test_watch_reads_half_written_rows_and_reports_a_run_that_stopped(self):
        out, lines = self.run_to_write("growing")
        stop = threading.Event()

        def grow():  # a writer that stops for good at t = 1 s, its last row half written
            with open(out / "trajectory.csv", "w") as f:
                for k, line in enumerate(lines[:102]):
                    cut = len(line) // 2 if k == 101 else len(line)
                    f.write(line[:cut])
                    f.flush()
                    if stop.wait(0.005):
                        return
        writer = threading.Thread(target=grow)
        with Processes(self.tmp) as procs:
            xvfb = Xvfb(procs)
            self.addCleanup(xvfb.stop)
            watch = self.watch(procs, xvfb.display, out, "--stall", 2)
            writer.start()
            try:
                self.assertEqual(procs.wait(watch, 40), 1, procs.output(watch))
            finally:
                stop.set()
                writer.join()
            self.assertIn("trajectory.csv has not grown for 2 s and the run wrote no summary.json: it stopped "
                          "early, at t = 0.99 s (100 rows", procs.output(watch))

    def test_watch_refuses_a_trajectory_written_anew_under_it(self):
        out, lines = self.run_to_write("reused")
        (out / "trajectory.csv").write_text("".join(lines[:400]))
        with Processes(self.tmp) as procs:
            xvfb = Xvfb(procs)
            self.addCleanup(xvfb.stop)
            watch = self.watch(procs, xvfb.display, out)
            deadline = time.monotonic() + 30  # until its window shows the 399 rows
            while time.monotonic() < deadline and content(xvfb.screenshot(), xvfb.width, 0, 0, 1280, 700)[1] < 30:
                time.sleep(0.2)
            self.assertIsNone(watch.poll(), procs.output(watch))
            (out / "trajectory.csv").write_text("".join(lines[:10]))  # another run starts in the directory
            self.assertEqual(procs.wait(watch, 30), 2, procs.output(watch))
            self.assertIn("trajectory.csv: shorter than the", procs.output(watch))
            self.assertIn("written anew (another run in this directory?)", procs.output(watch))

    def test_watch_reads_the_cable_columns_and_a_trajectory_without_them_as_taut(self):
        out, lines = self.run_to_write("cables")
        (out / "trajectory.csv").write_text("".join(lines))
        times = write_cable_columns(out, slack={2: [(1.0, 1.5)]})
        followed = cable_probe("follow", out / "trajectory.csv")
        self.assertEqual(followed["rows"], len(times))
        self.assertEqual(followed["taut2"], [0.0 if 1.0 <= t + 1e-9 < 1.5 else 1.0 for t in times])
        self.assertEqual(followed["taut1"], [1.0] * len(times))
        self.assertIn(0.0, followed["taut2"])
        make_old(out)
        followed = cable_probe("follow", out / "trajectory.csv")
        self.assertEqual((followed["taut1"], followed["taut2"]), ([1.0] * len(times), [1.0] * len(times)))

    def test_watch_without_a_display_or_a_run_fails_clearly(self):
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
        result = run([binary("barsim"), "watch", str(self.tmp)], env=env)
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("no display (DISPLAY is not set)", result.stderr)
        with Processes(self.tmp) as procs:
            xvfb = Xvfb(procs)
            self.addCleanup(xvfb.stop)
            watch = self.watch(procs, xvfb.display, self.tmp, "--wait", 1)
            self.assertEqual(procs.wait(watch, 30), 2, procs.output(watch))
            self.assertIn("no scenario.toml and trajectory.csv rows appeared within 1 s", procs.output(watch))

    @staticmethod
    def _rows_at_least(out, count):
        try:
            with open(out / "trajectory.csv") as f:
                return sum(1 for _ in f) > count
        except FileNotFoundError:
            return False


if __name__ == "__main__":
    unittest.main()
