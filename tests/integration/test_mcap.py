"""barsim export --mcap and --mcap on barsim sim and run: the file is read back by
independent readers (tests/mcap_reader/check_mcap.js: npm's @mcap/core for the
records, chunks, CRCs and index, @foxglove/rosmsg and
@foxglove/rosmsg2-serialization for the schemas and every message), and what
they decode is compared with trajectory.csv, events.csv, scenario.toml and
summary.json. ctest installs the readers first (the mcap_reader_install
fixture, tests/mcap_reader/install.sh); without node the tests skip, saying
so. barsim run uses DDS domain 76."""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import unittest

from barsim_testlib import (BIN_DIR, INTEGRATION_SCENARIOS, SCENARIOS, SOURCE_DIR, ProcessTestCase, TempDirTestCase,
                            binary, run)

READER_SOURCE = SOURCE_DIR / "tests" / "mcap_reader"
READER_DIR = BIN_DIR.parent / "mcap_reader"  # npm ci's node_modules, in the build tree
TOPICS = {"/barsim/trajectory": "barsim_msgs/msg/TrajectoryRow", "/bar/pose": "geometry_msgs/msg/PoseStamped",
          "/vehicle1/pose": "geometry_msgs/msg/PoseStamped", "/vehicle2/pose": "geometry_msgs/msg/PoseStamped",
          "/bar/setpoint": "geometry_msgs/msg/PoseStamped", "/bar/error": "geometry_msgs/msg/Vector3Stamped",
          "/tf": "tf2_msgs/msg/TFMessage", "/scene": "visualization_msgs/msg/MarkerArray",
          "/barsim/events": "rcl_interfaces/msg/Log", "/rosout": "rcl_interfaces/msg/Log"}
PER_ROW = ("/barsim/trajectory", "/bar/pose", "/vehicle1/pose", "/vehicle2/pose", "/bar/setpoint", "/bar/error", "/tf",
           "/scene")
OPCODES = {"Schema": 3, "Channel": 4, "ChunkIndex": 8, "Statistics": 11, "MetadataIndex": 13}


def reader_or_skip(test):
    """The node readers' directory, installed if they are not yet (this needs the network); skips without node."""
    if shutil.which("node") is None:
        test.skipTest("node is missing: the MCAP file is checked with npm's readers (scripts/install-deps.sh test "
                      "installs nodejs)")
    install = subprocess.run(["bash", str(READER_SOURCE / "install.sh"), str(READER_DIR)], capture_output=True,
                             text=True, timeout=600)
    test.assertEqual(install.returncode, 0, f"npm ci of tests/mcap_reader into {READER_DIR} failed (it needs the "
                                            f"network; ctest's mcap_reader_install runs it outside the namespace):\n"
                                            f"{install.stdout}{install.stderr}")
    return READER_DIR


def read_mcap(test, path, scene_times=(), seek=None):
    """What check_mcap.js found in the file (it fails on any record or message it cannot read); seek: the
    (start, end) [ns] of /bar/pose messages to read through the index."""
    env = dict(os.environ, NODE_PATH=str(reader_or_skip(test) / "node_modules"))
    window = f"{seek[0]}:{seek[1]}" if seek else ""
    result = run(["node", str(READER_SOURCE / "check_mcap.js"), str(path), ",".join(map(str, scene_times)), window],
                 timeout=300, env=env)
    test.assertEqual(result.returncode, 0, result)
    return json.loads(result.stdout)


def csv_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def nanoseconds(t):
    return round(float(t) * 1e9)


def rotate(q, v):
    """v rotated by the unit quaternion q (a geometry_msgs/Quaternion as decoded)."""
    w, x, y, z = q["w"], q["x"], q["y"], q["z"]
    u = (x, y, z)
    cross = lambda a, b: (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    t = [2 * c for c in cross(u, v)]
    return [v[k] + w * t[k] + cross(u, t)[k] for k in range(3)]


def xyz(p):
    return [p["x"], p["y"], p["z"]]


class ExportTest(TempDirTestCase):
    def sim(self, scenario=INTEGRATION_SCENARIOS / "quick.toml", *extra):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        return out

    def export(self, out, *extra):
        result = run([binary("barsim"), "export", str(out), "--mcap", *extra])
        self.assertEqual(result.returncode, 0, result)
        return result

    def test_the_file_is_indexed_compressed_and_every_message_decodes(self):
        out = self.sim()
        said = re.search(r"wrote .*run\.mcap \(801 rows, \d+ messages in \d+ (zstd|uncompressed) chunks",
                         self.export(out).stdout)
        self.assertIsNotNone(said)
        # zstd whenever the build has it (CMake says so when it has not: "libzstd not found").
        compression = "" if said.group(1) == "uncompressed" else said.group(1)
        found = read_mcap(self, out / "run.mcap")
        self.assertEqual(found["header"]["profile"], "ros2")
        self.assertTrue(found["stream"]["done"], found["stream"])
        records = found["stream"]["records"]
        self.assertGreaterEqual(records["Chunk"], 1, records)
        self.assertEqual(records["ChunkIndex"], records["Chunk"], records)
        self.assertGreaterEqual(records["MessageIndex"], records["Chunk"], records)
        self.assertEqual((records["DataEnd"], records["Footer"]), (1, 1), records)
        self.assertTrue(set(OPCODES.values()) <= set(found["summary_offsets"]), found["summary_offsets"])
        self.assertNotEqual(found["data_section_crc"], 0)
        self.assertEqual(found["data_section_crc"], found["data_section_crc_recomputed"])
        self.assertEqual({c["compression"] for c in found["chunks"]}, {compression})
        for chunk in found["chunks"]:
            if compression:
                self.assertLess(int(chunk["compressed"]), int(chunk["uncompressed"]), chunk)
            else:
                self.assertEqual(chunk["compressed"], chunk["uncompressed"], chunk)
        self.assertEqual({name: s["encoding"] for name, s in found["schemas"].items()},
                         dict.fromkeys(TOPICS.values(), "ros2msg"))
        self.assertEqual({t: (c["schema"], c["message_encoding"]) for t, c in found["channels"].items()},
                         {t: (s, "cdr") for t, s in TOPICS.items()})
        counts = {t: c["count"] for t, c in found["channels"].items()}
        stats = found["statistics"]
        self.assertEqual(int(stats["messageCount"]), sum(counts.values()))
        self.assertEqual(records["Message"], sum(counts.values()))
        self.assertTrue(found["messages_in_time_order"])
        self.assertLess((out / "run.mcap").stat().st_size, (out / "trajectory.csv").stat().st_size)

    def test_one_pose_per_row_stamped_with_simulated_time_equal_to_the_csv(self):
        out = self.sim()
        self.export(out)
        found = read_mcap(self, out / "run.mcap")
        rows = csv_rows(out / "trajectory.csv")
        channels = found["channels"]
        for topic in PER_ROW:
            self.assertEqual(channels[topic]["count"], len(rows), topic)
        self.assertEqual(channels["/bar/pose"]["log_times"], [str(nanoseconds(r["t"])) for r in rows])
        first, last = rows[0], rows[-1]
        for pose, row in ((channels["/bar/pose"]["first"], first), (channels["/bar/pose"]["last"], last)):
            self.assertEqual(pose["header"]["frame_id"], "world")
            self.assertEqual(xyz(pose["pose"]["position"]), [float(row[f"p_{a}"]) for a in "xyz"])
            n = [float(row[f"n_{a}"]) for a in "xyz"]
            for got, want in zip(rotate(pose["pose"]["orientation"], (1.0, 0.0, 0.0)), n):
                self.assertAlmostEqual(got, want, places=12)  # the bar's x axis is n
        stamp = channels["/bar/pose"]["last"]["header"]["stamp"]
        self.assertEqual(stamp["sec"] * 10**9 + stamp["nanosec"], nanoseconds(last["t"]))
        for i in (1, 2):
            pose = channels[f"/vehicle{i}/pose"]["first"]["pose"]
            self.assertEqual(xyz(pose["position"]), [float(first[f"p{i}_{a}"]) for a in "xyz"])
            r = [float(first[f"r{i}_{a}"]) for a in "xyz"]
            for got, want in zip(rotate(pose["orientation"], (0.0, 0.0, 1.0)), r):
                self.assertAlmostEqual(got, want, places=12)  # the vehicle's z axis is its thrust direction
        setpoint = channels["/bar/setpoint"]["first"]["pose"]
        self.assertEqual(xyz(setpoint["position"]), [0.0, 0.0, 0.5])  # quick.toml's one setpoint, yaw 0
        self.assertEqual(setpoint["orientation"], {"x": 0, "y": 0, "z": 0, "w": 1})
        error = channels["/bar/error"]["first"]["vector"]
        self.assertEqual(xyz(error), [float(first["p_x"]), float(first["p_y"]), float(first["p_z"]) - 0.5])
        tf = channels["/tf"]["first"]["transforms"]
        self.assertEqual([(t["header"]["frame_id"], t["child_frame_id"]) for t in tf],
                         [("world", "bar"), ("world", "vehicle1"), ("world", "vehicle2")])
        self.assertEqual(xyz(tf[0]["transform"]["translation"]), [float(first[f"p_{a}"]) for a in "xyz"])

    def test_a_reader_seeks_through_the_index(self):
        out = self.sim(SCENARIOS / "experiment.toml", "--duration", "60")
        self.export(out)
        start, end = nanoseconds(30.0), nanoseconds(31.0)
        found = read_mcap(self, out / "run.mcap", seek=(start, end))
        wanted = [str(nanoseconds(r["t"])) for r in csv_rows(out / "trajectory.csv")
                  if start <= nanoseconds(r["t"]) <= end]
        self.assertEqual(len(wanted), 101)
        self.assertEqual(found["seek"]["log_times"], wanted)
        # One second of sixty: the chunks around it, not the file.
        self.assertLess(found["seek"]["bytes_read"], found["seek"]["file_size"] / 10, found["seek"])

    def test_every_trajectory_column_is_a_field_of_the_row_message(self):
        out = self.sim()
        self.export(out)
        found = read_mcap(self, out / "run.mcap")
        rows = csv_rows(out / "trajectory.csv")
        for decoded, row in ((found["channels"]["/barsim/trajectory"]["first"], rows[0]),
                             (found["channels"]["/barsim/trajectory"]["last"], rows[-1])):
            self.assertEqual({k: v for k, v in decoded.items() if k != "stamp"},
                             {name.lower(): float(value) for name, value in row.items()})

    def test_a_scenario_with_sensing_has_its_measured_columns_as_fields(self):
        out = self.sim(SCENARIOS / "experiment-realistic.toml", "--duration", "2")
        self.export(out)
        row = csv_rows(out / "trajectory.csv")[-1]
        self.assertIn("meas2_wz", row)
        decoded = read_mcap(self, out / "run.mcap")["channels"]["/barsim/trajectory"]["last"]
        self.assertEqual({k: v for k, v in decoded.items() if k != "stamp"},
                         {name.lower(): float(value) for name, value in row.items()})

    def test_the_scene_draws_the_bar_vehicles_cables_and_setpoint(self):
        out = self.sim()
        self.export(out)
        found = read_mcap(self, out / "run.mcap")
        row = csv_rows(out / "trajectory.csv")[0]
        markers = {(m["ns"], m["id"]): m for m in found["channels"]["/scene"]["first"]["markers"]}
        self.assertEqual(sorted(markers), [("bar", 0), ("cables", 1), ("cables", 2), ("setpoint", 0),
                                           ("vehicles", 1), ("vehicles", 2)])
        bar = markers["bar", 0]
        self.assertEqual((bar["type"], bar["scale"]["z"]), (3, 2.0))  # a cylinder between d1 = 1 and d2 = -1
        p = [float(row[f"p_{a}"]) for a in "xyz"]
        n = [float(row[f"n_{a}"]) for a in "xyz"]
        for got, want in zip(rotate(bar["pose"]["orientation"], (0.0, 0.0, 1.0)), n):
            self.assertAlmostEqual(got, want, places=12)
        for i, d in ((1, 1.0), (2, -1.0)):
            cable = markers["cables", i]
            self.assertEqual(cable["type"], 4)
            self.assertEqual(len(cable["points"]), 2)  # taut: a straight line
            for got, want in zip(xyz(cable["points"][0]), [p[k] + d * n[k] for k in range(3)]):
                self.assertAlmostEqual(got, want, places=12)
            self.assertEqual(xyz(cable["points"][1]), [float(row[f"p{i}_{a}"]) for a in "xyz"])
            self.assertEqual(markers["vehicles", i]["type"], 1)
        arrow = markers["setpoint", 0]
        self.assertEqual(arrow["type"], 0)
        self.assertEqual([xyz(q) for q in arrow["points"]], [[-1.0, 0.0, 0.5], [1.0, 0.0, 0.5]])  # p* + d_i n*

    def test_a_slack_cable_hangs_with_its_length(self):
        # The throw of slack-recovery is straight up: a slack cable 1 hangs down from both of its ends
        # (the catenary's limit; tests/unit/mcap/test_cable_curve.cpp checks the catenary itself).
        out = self.sim(SCENARIOS / "slack-recovery.toml", "--duration", "6")
        rows = csv_rows(out / "trajectory.csv")
        slack = next(r for r in rows if r["taut1"] == "0" and float(r["t"]) > 3.1)
        self.export(out)
        found = read_mcap(self, out / "run.mcap", [nanoseconds(slack["t"])])
        scene = found["scene_at"][str(nanoseconds(slack["t"]))]
        cable = next(m for m in scene["markers"] if (m["ns"], m["id"]) == ("cables", 1))
        points = [xyz(q) for q in cable["points"]]
        self.assertEqual(len(points), 3)
        self.assertEqual(points[-1], [float(slack[f"p1_{a}"]) for a in "xyz"])
        self.assertLess(math.dist(points[0], points[-1]), 1.45 - 0.01)  # slack: its ends closer than its length
        length = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
        self.assertAlmostEqual(length, 1.45, places=9)  # cable 1 of slack-recovery.toml
        self.assertLess(points[1][2], min(points[0][2], points[-1][2]))  # it hangs below both ends

    def test_events_and_metadata(self):
        out = self.sim()
        self.export(out)
        found = read_mcap(self, out / "run.mcap")
        events = csv_rows(out / "events.csv")
        decoded = found["channels"]["/barsim/events"]["decoded"]
        self.assertEqual(len(decoded), len(events))
        for got, want in zip(decoded, events):
            self.assertEqual(int(got["log_time"]), nanoseconds(want["time"]))
            self.assertEqual(got["message"]["name"], want["by"])
            self.assertIn(want["label"], got["message"]["msg"])
            self.assertEqual(got["message"]["level"], 20 if want["kind"] in ("setpoint", "applied") else 30)
        self.assertEqual(found["metadata"]["scenario"]["scenario.toml"], (out / "scenario.toml").read_text())
        self.assertEqual(found["metadata"]["summary"]["summary.json"], (out / "summary.json").read_text())
        self.assertEqual(found["channels"]["/rosout"]["count"], 0)  # barsim sim has no logs/

    def test_sim_with_mcap_writes_run_mcap_and_out_chooses_the_file(self):
        out = self.sim(INTEGRATION_SCENARIOS / "quick.toml", "--mcap", "--duration", "1")
        self.assertTrue((out / "run.mcap").exists())
        self.export(out, "--out", str(self.tmp / "other.mcap"), "--quiet")
        self.assertEqual((self.tmp / "other.mcap").read_bytes(), (out / "run.mcap").read_bytes())
        found = read_mcap(self, self.tmp / "other.mcap")
        self.assertEqual(found["channels"]["/bar/pose"]["count"], 101)

    def test_a_run_that_stopped_keeps_its_exit_status_and_is_exported(self):
        # With rigid cables the throw of slack-recovery stops barsim sim on a fault (test_slack_cables).
        scenario = self.write_scenario("rigid.toml", (SCENARIOS / "slack-recovery.toml").read_text().replace(
            'model = "hybrid"', 'model = "rigid"'))
        out = self.tmp / "rigid"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots", "--mcap",
                      "--duration", "6"])
        self.assertEqual(result.returncode, 1, result)
        self.assertIn("barsim sim: stopped:", result.stderr)
        found = read_mcap(self, out / "run.mcap")
        self.assertEqual(found["channels"]["/bar/pose"]["count"], len(csv_rows(out / "trajectory.csv")))
        faults = [e for e in found["channels"]["/barsim/events"]["decoded"] if e["message"]["level"] == 40]
        self.assertEqual(len(faults), 1, found["channels"]["/barsim/events"]["decoded"])
        self.assertIn("went slack in the step to t = 3.010 s", faults[0]["message"]["msg"])
        self.assertIn('"status": "stopped"', found["metadata"]["summary"]["summary.json"])

    def test_bad_input_fails_clearly(self):
        result = run([binary("barsim"), "export", str(self.tmp / "nowhere"), "--mcap"])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("nowhere: expected a run directory", result.stderr)
        out = self.sim(INTEGRATION_SCENARIOS / "quick.toml", "--duration", "1")
        result = run([binary("barsim"), "export", str(out)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("expected --mcap", result.stderr)
        text = (out / "trajectory.csv").read_text()
        (out / "trajectory.csv").write_text(text[:-20])  # the last row cut short, as by a recorder killed
        result = self.export(out)
        self.assertIn("trajectory.csv:102: the last row is cut short; left out", result.stderr)
        self.assertIn("(100 rows", result.stdout)
        lines = text.splitlines()
        (out / "run.mcap").unlink()
        (out / "trajectory.csv").write_text("\n".join(lines[:5] + ["0.05,abc" + lines[5][lines[5].index(",", 5):]]
                                                      + lines[6:]) + "\n")
        result = run([binary("barsim"), "export", str(out), "--mcap"])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("trajectory.csv:6: expected 55 numbers separated by commas", result.stderr)
        (out / "trajectory.csv").write_text(text)
        events = (out / "events.csv").read_text().splitlines()
        (out / "events.csv").write_text("\n".join(events[:2] + ["x" + events[2][events[2].index(","):]]) + "\n")
        result = run([binary("barsim"), "export", str(out), "--mcap"])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("events.csv:3: expected a time in seconds, found 'x'", result.stderr)
        self.assertEqual(sorted(p.name for p in out.iterdir()), ["events.csv", "scenario.toml", "summary.json",
                                                                 "trajectory.csv"])  # no file, whole or partial


class RunMcapTest(ProcessTestCase):
    def test_run_with_mcap_has_the_processes_logs(self):
        out = self.tmp / "run"
        result = run(self.barsim_run(INTEGRATION_SCENARIOS / "quick.toml", out, 76, "--duration", "1", "--quiet",
                                     "--no-plots", "--mcap"), timeout=300)
        self.assertEqual(result.returncode, 0, result)
        found = read_mcap(self, out / "run.mcap")
        self.assertEqual(found["channels"]["/bar/pose"]["count"], 101)
        logs = found["channels"]["/rosout"]["decoded"]
        lines = sum(len((out / "logs" / f).read_text().splitlines()) for f in os.listdir(out / "logs")
                    if f.endswith(".log"))
        self.assertEqual(len(logs), lines)
        self.assertGreater(lines, 0)
        self.assertTrue({m["message"]["name"] for m in logs} <= {"plant", "recorder", "agent-1", "agent-2",
                                                                 "supervisor"})
        self.assertEqual({m["log_time"] for m in logs}, {"0"})


if __name__ == "__main__":
    unittest.main()
