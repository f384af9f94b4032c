#!/usr/bin/python3
"""barsim-watch RUN_DIR [options]: a live window that follows a barsim run while it is written.

The scene of barsim-animate (tools/plot/barsim_scene.py) at the newest row of RUN_DIR/trajectory.csv,
and below it the bar's position error |p - p*| against time, redrawn at --fps as the recorder adds
rows (it flushes every 20 ms). It works for any writer of the run directory: barsim run, processes
started by hand, a compose run whose run directory is a bind mount. It waits up to --wait seconds
for scenario.toml and the first rows, and ends with the run: when summary.json is written for the
rows it has read (exit status 0 if the run completed, 1 if not), or when the file has not grown for
--stall seconds without a summary (exit status 1). Closing the window ends it too (exit status 0).
Exit status 2 with a message: no display, a directory that never becomes a run, a malformed row,
a trajectory.csv written anew (shorter than what was read).
"""
import argparse
import os
import sys
import time
from pathlib import Path

from barsim_rundir import (COLUMNS, RunDirError, TrajectoryLines, load_scenario, load_summary, outcome_text,
                            run_directory)

try:
    import numpy as np

    from barsim_scene import VIEWS, Camera, Geometry, Scene, Trajectory, bounds, thinned
except ImportError as missing:
    print(f"barsim-watch: {missing.name} is not installed (Debian: apt install python3-matplotlib)", file=sys.stderr)
    sys.exit(2)

SCENE_MARGIN = 0.5  # m around the scenario's setpoints and the first row; the box grows if the bar leaves it


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="barsim-watch", description=__doc__.split("\n")[0])
    parser.add_argument("directory", type=Path, help="run directory being written (barsim run --out DIR, ...)")
    parser.add_argument("--view", choices=sorted(VIEWS), default="iso", help="camera direction (default iso)")
    parser.add_argument("--fps", type=int, default=25, choices=range(1, 61), metavar="N",
                        help="redraws per second at most (default 25)")
    parser.add_argument("--wait", type=float, default=60.0, help="seconds to wait for the run to start (default 60)")
    parser.add_argument("--stall", type=float, default=30.0,
                        help="seconds without a new row after which the run counts as stopped (default 30)")
    parser.add_argument("--hold", action="store_true", help="keep the window open after the run ends, until closed")
    return parser.parse_args(argv)


class GrowingTable:
    """Rows appended to a numpy table whose capacity doubles, so that each poll costs its new rows only
    (a 1 kHz run of 130 s has 130,000 rows)."""

    def __init__(self, width):
        self._data, self.count = np.empty((1024, width)), 0

    def append(self, rows):
        needed = self.count + len(rows)
        if needed > len(self._data):
            grown = np.empty((max(2 * len(self._data), needed), self._data.shape[1]))
            grown[:self.count] = self._data[:self.count]
            self._data = grown
        self._data[self.count:needed] = rows
        self.count = needed

    def rows(self):
        """A view of the rows so far."""
        return self._data[:self.count]


class Follower:
    """The rows of a trajectory.csv being written: poll() reads what was appended since the last call,
    whole lines only (the recorder's last line may be half-written)."""

    def __init__(self, path):
        self.path, self.lines, self.table = path, TrajectoryLines(path), GrowingTable(len(COLUMNS))
        self.offset, self.partial, self.last_growth = 0, b"", time.monotonic()

    def __len__(self):
        return self.table.count

    def trajectory(self):
        return Trajectory(self.table.rows())

    def poll(self):
        """True if new rows arrived."""
        try:
            with open(self.path, "rb") as f:
                if os.fstat(f.fileno()).st_size < self.offset:
                    raise RunDirError(f"{self.path}: shorter than the {self.offset} bytes already read: written "
                                      "anew (another run in this directory?)")
                f.seek(self.offset)
                chunk = f.read()
        except FileNotFoundError:
            return False
        if not chunk:
            return False
        self.offset += len(chunk)
        self.last_growth = time.monotonic()
        lines = (self.partial + chunk).split(b"\n")
        self.partial = lines.pop()
        rows = [v for v in (self.lines.parse(line.decode()) for line in lines) if v is not None]
        if rows:
            self.table.append(np.array(rows))
        return bool(rows)


def ended(run, rows):
    """summary.json of the rows read (the recorder writes it after its last row), or None."""
    path = run / "summary.json"
    try:
        fresh = path.stat().st_mtime >= (run / "trajectory.csv").stat().st_mtime
    except FileNotFoundError:
        return None
    summary = load_summary(path) if fresh else {}
    return summary if summary.get("rows") == rows else None


def wait_for_start(run, wait):
    """The geometry and a follower with at least one row, or RunDirError after wait seconds."""
    deadline = time.monotonic() + wait
    follower = Follower(run / "trajectory.csv")
    while True:
        if run.exists() and (run_directory(run) / "scenario.toml").is_file():
            follower.poll()
            if len(follower) >= 1:
                return Geometry(load_scenario(run / "scenario.toml"), run / "scenario.toml"), follower
        if time.monotonic() > deadline:
            raise RunDirError(f"{run}: no scenario.toml and trajectory.csv rows appeared within {wait:g} s "
                              "(is a run writing to this directory?)")
        time.sleep(0.05)


def scenario_bounds(geometry, trajectory):
    """The box of the setpoints' ghosts, the vehicles above them and the first row, with a margin."""
    low, high = bounds(geometry, trajectory, slice(0, 1), SCENE_MARGIN)
    for s in geometry.setpoints:
        for i in (1, 2):
            height = geometry.cable_length[i] + SCENE_MARGIN
            above = s.position + geometry.attachment[i] * s.direction + [0.0, 0.0, height]
            low, high = np.minimum(low, above - SCENE_MARGIN), np.maximum(high, above)
    return low, high


class Window:
    """The figure: the scene above, the position error below; blitted over a cached background."""

    def __init__(self, plt, run, geometry, trajectory, view):
        self.plt, self.geometry = plt, geometry
        self.figure = plt.figure(figsize=(12.8, 7.2), dpi=100)
        self.figure.canvas.manager.set_window_title(f"barsim watch: {run}")
        grid = self.figure.add_gridspec(2, 1, height_ratios=[3, 1], hspace=0.05, left=0.06, right=0.99,
                                        top=0.99, bottom=0.08)
        self.scene_ax, self.error_ax = self.figure.add_subplot(grid[0]), self.figure.add_subplot(grid[1])
        self.box = scenario_bounds(geometry, trajectory)
        self.scene = Scene(self.scene_ax, geometry, trajectory, Camera(view), self.box)
        self.error_line, = self.error_ax.plot([], [], color="C0", linewidth=1.2)
        self.error_ax.set(xlabel="time [s]", ylabel="|p - p*| [m]", xlim=(0, max(geometry.duration, 1.0)),
                          ylim=(0, 0.1))
        self.error_ax.grid(True, alpha=0.3)
        self.errors, self.closed, self.background, self.frames = GrowingTable(1), False, None, 0
        for artist in [*self.scene.moving_artists(), self.error_line]:
            artist.set_animated(True)
        self.figure.canvas.mpl_connect("close_event", lambda _: setattr(self, "closed", True))
        self.figure.canvas.mpl_connect("resize_event", lambda _: setattr(self, "background", None))
        plt.show(block=False)

    def update(self, trajectory):
        """Moves the scene to the newest row and extends the error curve."""
        self.scene.set_trajectory(trajectory)
        new = slice(self.errors.count, len(trajectory))
        errors = np.linalg.norm(trajectory.p[new] - self.geometry.targets(trajectory.t[new]), axis=1)
        self.errors.append(errors[:, None])
        self.error_line.set_data(*thinned(np.column_stack([trajectory.t, self.errors.rows()[:, 0]])).T)
        self.scene.show(len(trajectory) - 1)
        self._fit(trajectory)

    def _fit(self, trajectory):
        """Widens the error axes or the scene's box when a value leaves them (a full redraw then)."""
        top, right = self.error_ax.get_ylim()[1], self.error_ax.get_xlim()[1]
        error = self.errors.rows()[-1, 0]
        if error > top or trajectory.t[-1] > right:
            self.error_ax.set_ylim(0, max(top, 2 * error))
            self.error_ax.set_xlim(0, max(right, 1.5 * trajectory.t[-1]))
            self.background = None
        last = slice(len(trajectory) - 1, len(trajectory))
        low, high = bounds(self.geometry, trajectory, last, 0.0)
        if np.any(low < self.box[0]) or np.any(high > self.box[1]):
            self.box = (np.minimum(low - SCENE_MARGIN, self.box[0]), np.maximum(high + SCENE_MARGIN, self.box[1]))
            self.scene.frame(self.box)
            self.background = None

    def draw(self):
        canvas = self.figure.canvas
        if self.background is None:
            canvas.draw()
            self.background = canvas.copy_from_bbox(self.figure.bbox)
        canvas.restore_region(self.background)
        for artist in self.scene.moving_artists():
            self.scene_ax.draw_artist(artist)
        self.error_ax.draw_artist(self.error_line)
        canvas.blit(self.figure.bbox)
        canvas.flush_events()
        self.frames += 1


def watch(args, plt):
    run = args.directory
    geometry, follower = wait_for_start(run, args.wait)
    window = Window(plt, run, geometry, follower.trajectory(), args.view)
    period, start, changed = 1.0 / args.fps, time.monotonic(), True
    while not window.closed:
        tick = time.monotonic()
        changed = follower.poll() or changed
        if changed:
            window.update(follower.trajectory())
            window.draw()
            changed = False
        summary = ended(run, len(follower))
        if summary is not None or tick - follower.last_growth > args.stall:
            return finish(args, window, follower, summary, time.monotonic() - start)
        window.figure.canvas.flush_events()
        time.sleep(max(0.0, period - (time.monotonic() - tick)))
    print(f"barsim-watch: window closed at t = {follower.trajectory().t[-1]:g} s")
    return 0


def finish(args, window, follower, summary, seconds):
    rows, t = len(follower), follower.trajectory().t[-1]
    rate = window.frames / max(seconds, 1e-9)
    if summary is None:
        print(f"barsim-watch: {follower.path} has not grown for {args.stall:g} s and the run wrote no summary.json: "
              f"it stopped early, at t = {t:g} s ({rows} rows; {window.frames} frames drawn, {rate:.1f} per second)",
              file=sys.stderr)
        status = 1
    else:
        print(f"barsim-watch: the run ended ({outcome_text(summary)}): {rows} rows to t = {t:g} s; "
              f"{window.frames} frames drawn, {rate:.1f} per second")
        status = 0 if summary.get("status") == "completed" else 1
    if args.hold:
        while not window.closed:
            window.figure.canvas.flush_events()
            time.sleep(0.05)
    return status


def main(argv):
    args = parse_arguments(argv[1:])
    if not os.environ.get("DISPLAY"):
        print("barsim-watch: no display (DISPLAY is not set): run it in a desktop session, over ssh -X, or under "
              "xvfb-run", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("TkAgg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"barsim-watch: {e.name} is not installed (Debian: apt install python3-matplotlib python3-tk)",
              file=sys.stderr)
        return 2
    try:
        return watch(args, plt)
    except RunDirError as e:
        print(f"barsim-watch: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
