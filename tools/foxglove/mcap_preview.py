#!/usr/bin/python3
"""docs/images/mcap-preview.png: what tools/foxglove/barsim-layout.json shows of a run.mcap in Foxglove (the
3D scene, the tension and error plots, the events), drawn with matplotlib from the file as npm's readers
decode it (tools/foxglove/mcap_series.js: @mcap/core and @foxglove/rosmsg2-serialization). It is not a
Foxglove screenshot: Foxglove does not run here.

Usage: tools/foxglove/mcap_preview.py RUN.mcap OUT.png [--at 100.3] [--readers build/ci/mcap_reader]
(the readers: tests/mcap_reader/install.sh DIR installs them)
"""
import argparse
import json
import os
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
LEVELS = {10: "DEBUG", 20: "INFO", 30: "WARN", 40: "ERROR", 50: "FATAL"}


def read_series(mcap, at, readers):
    env = dict(os.environ, NODE_PATH=str(Path(readers) / "node_modules"))
    result = subprocess.run(["node", str(HERE / "mcap_series.js"), str(mcap), str(at)], capture_output=True,
                            text=True, env=env, check=True)
    return json.loads(result.stdout)


def rotate(q, v):
    """v rotated by the geometry_msgs/Quaternion q."""
    u, w = np.array([q["x"], q["y"], q["z"]]), q["w"]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def xyz(p):
    return np.array([p["x"], p["y"], p["z"]])


def draw_scene(ax, markers, t):
    drawn = []
    for m in markers:
        color = (m["color"]["r"], m["color"]["g"], m["color"]["b"])
        centre, q = xyz(m["pose"]["position"]), m["pose"]["orientation"]
        if m["type"] == 3:  # the bar: a cylinder along its z axis
            half = rotate(q, np.array([0.0, 0.0, m["scale"]["z"] / 2]))
            ends = np.array([centre - half, centre + half])
            ax.plot(*ends.T, color=color, linewidth=5, solid_capstyle="round")
            drawn.extend(ends)
        elif m["type"] == 1:  # a vehicle: its box, drawn by its top face
            w = m["scale"]["x"] / 2
            corners = np.array([centre + rotate(q, np.array([sx * w, sy * w, 0.0]))
                                for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1), (1, 1))])
            ax.plot(*corners.T, color=color, linewidth=2.5)
            drawn.extend(corners)
            ax.plot(*np.array([centre, centre + rotate(q, np.array([0.0, 0.0, 0.25]))]).T, color=color, linewidth=1)
        elif m["type"] == 4:  # a cable
            points = np.array([xyz(p) for p in m["points"]])
            ax.plot(*points.T, color=color, linewidth=1.2)
            drawn.extend(points)
        elif m["type"] == 0:  # the setpoint
            a, b = (xyz(p) for p in m["points"])
            ax.plot(*np.array([a, b]).T, color=color, linewidth=1.5, linestyle="--")
            ax.quiver(*b, *(b - a) * 0.08, color=color, linewidth=1.5)
    ax.set_title(f"3D: /scene and /tf at t = {t:g} s", fontsize=11)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    drawn = np.array(drawn)
    centre, half = (drawn.max(axis=0) + drawn.min(axis=0)) / 2, (drawn.max(axis=0) - drawn.min(axis=0)).max() / 2 + 0.2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(max(0.0, centre[2] - half), max(0.0, centre[2] - half) + 2 * half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=-60)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mcap")
    parser.add_argument("out")
    parser.add_argument("--at", type=float, default=100.3, help="the scene's time [s] (default 100.3)")
    parser.add_argument("--readers", default=str(HERE.parents[1] / "build" / "ci" / "mcap_reader"))
    args = parser.parse_args()
    data = read_series(args.mcap, args.at, args.readers)
    t = np.array(data["t"])
    fig = plt.figure(figsize=(16, 9), dpi=100)
    grid = fig.add_gridspec(3, 2, width_ratios=(1.25, 1), height_ratios=(1, 1, 0.9), hspace=0.35, wspace=0.05)
    draw_scene(fig.add_subplot(grid[:, 0], projection="3d"), next(iter(data["scenes"].values())), args.at)
    tensions = fig.add_subplot(grid[0, 1])
    tensions.plot(t, data["t1"], label="/barsim/trajectory.t1")
    tensions.plot(t, data["t2"], label="/barsim/trajectory.t2")
    tensions.set_title("Plot: cable tensions [N]", fontsize=11)
    tensions.legend(loc="upper left", fontsize=8)
    error = fig.add_subplot(grid[1, 1], sharex=tensions)
    for k, axis in enumerate("xyz"):
        error.plot(t, np.array(data["error"])[:, k], label=f"/bar/error.vector.{axis}")
    error.set_title("Plot: the bar's position error p - p* [m]", fontsize=11)
    error.set_xlabel("simulated time [s]")
    error.legend(loc="upper left", fontsize=8)
    for ax in (tensions, error):
        ax.axvline(args.at, color="grey", linewidth=0.8)
        ax.grid(alpha=0.3)
    log = fig.add_subplot(grid[2, 1])
    log.axis("off")
    log.set_title("Log: /barsim/events", fontsize=11, loc="left")
    lines = [f"{e['t']:7.2f} s  {LEVELS.get(e['level'], e['level']):5}  [{e['name']}] {e['msg']}"
             for e in data["events"] if e["name"] == "supervisor" or e["level"] > 20]
    log.text(0.0, 1.0, "\n".join(lines[:12]), family="monospace", fontsize=8.5, va="top", transform=log.transAxes)
    fig.suptitle("run.mcap of the experiment, decoded by @mcap/core and @foxglove/rosmsg2-serialization and drawn "
                 "with matplotlib in the panels of tools/foxglove/barsim-layout.json (not a Foxglove screenshot)",
                 fontsize=11)
    fig.subplots_adjust(left=0.02, right=0.98, top=0.92, bottom=0.06)
    fig.savefig(args.out)


if __name__ == "__main__":
    main()
