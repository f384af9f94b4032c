#!/usr/bin/python3
"""barsim-animate RUN_DIR [options]: a video of a barsim run directory, RUN_DIR/animation.mp4.

The 3D scene of tools/plot/barsim_scene.py (bar, cables, vehicles and their thrust, the setpoint's
ghost, disturbance arrows, floor, the trace of the bar's centre) with time, phase and tensions as an
overlay, through a camera fixed on the box that holds the scene over the animated interval. H.264
through Debian's ffmpeg; --gif also writes RUN_DIR/animation.gif (at most 640 px wide and 10 frames/s).
Reads trajectory.csv and scenario.toml (required) and summary.json (optional). A run that stopped
early, or a trajectory whose last row is cut short, is animated as far as it goes, saying so.
Exit status 0, or 2 with a message naming what is missing or malformed.
"""
import argparse
import shutil
import subprocess
import sys
import time
from pathlib import Path

from barsim_rundir import RunDirError, load_scenario, load_summary, load_trajectory, outcome_text, run_directory

try:
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from barsim_scene import VIEWS, Camera, Geometry, Scene, Trajectory, bounds
except ImportError as missing:
    print(f"barsim-animate: {missing.name} is not installed (Debian: apt install python3-matplotlib)", file=sys.stderr)
    sys.exit(2)

GIF_WIDTH, GIF_FPS = 640, 10  # at most


def size(text):
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected WIDTHxHEIGHT, e.g. 1280x720")
    if not (160 <= width <= 3840 and 120 <= height <= 2160 and width % 2 == 0 and height % 2 == 0):
        raise argparse.ArgumentTypeError(f"{text}: expected even sizes from 160x120 to 3840x2160 (H.264 needs even)")
    return width, height


def bounded(low, high, kind=float):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a number")
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{text}: expected a value in [{low:g}, {high:g}]")
        return value
    return parse


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="barsim-animate", description=__doc__.split("\n")[0])
    parser.add_argument("directory", type=Path, help="run directory (from barsim sim or run)")
    parser.add_argument("--view", choices=sorted(VIEWS), default="iso", help="camera direction (default iso)")
    parser.add_argument("--gif", action="store_true", help="also write animation.gif")
    parser.add_argument("--speed", type=bounded(0.01, 100.0), default=1.0,
                        help="seconds of the run per second of video (default 1: real time)")
    parser.add_argument("--from", dest="t_from", type=bounded(0.0, 1e7),
                        help="first instant [s] (default: the first row)")
    parser.add_argument("--to", dest="t_to", type=bounded(0.0, 1e7), help="last instant [s] (default: the last row)")
    parser.add_argument("--fps", type=bounded(1, 120, int), default=30, help="video frames per second (default 30)")
    parser.add_argument("--size", type=size, default=(1280, 720), help="WIDTHxHEIGHT in pixels (default 1280x720)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors and warnings")
    return parser.parse_args(argv)


def interval(args, trajectory):
    """[from, to] within the rows, or RunDirError naming the bound that is outside them."""
    first, last = float(trajectory.t[0]), float(trajectory.t[-1])
    t_from = first if args.t_from is None else args.t_from
    t_to = last if args.t_to is None else args.t_to
    if not first - 1e-9 <= t_from < last:
        raise RunDirError(f"--from {t_from:g}: expected an instant in [{first:g}, {last:g}) s, the rows of the run")
    if not t_from < t_to <= last + 1e-9:
        raise RunDirError(f"--to {t_to:g}: expected an instant in ({t_from:g}, {last:g}] s (after --from, "
                          "within the rows of the run)")
    return t_from, t_to


def stopped_early(summary, trajectory, geometry):
    """Why the rows end before the scenario's end, or "" for a completed run."""
    status = summary.get("status")
    if status == "completed":
        return ""
    last = float(trajectory.t[-1])
    why = (f"status: {outcome_text(summary)}" if status
           else "no summary.json: still being written, or its recorder was killed")
    return f"the run did not complete ({why}); its rows end at t = {last:g} s of {geometry.duration:g} s"


def encoder(path, width, height, fps):
    return subprocess.Popen(["ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo",
                             "-pix_fmt", "rgba", "-s", f"{width}x{height}", "-r", str(fps), "-i", "-",
                             "-c:v", "libx264", "-preset", "veryfast", "-crf", "23", "-pix_fmt", "yuv420p",
                             "-movflags", "+faststart", str(path)], stdin=subprocess.PIPE)


def write_gif(video, gif, fps):
    rate = min(fps, GIF_FPS)
    graph = (f"fps={rate},scale='min({GIF_WIDTH},iw)':-2:flags=lanczos,split[a][b];[a]palettegen=max_colors=96[p];"
             "[b][p]paletteuse=dither=bayer:bayer_scale=3")
    subprocess.run(["ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-i", str(video), "-vf", graph, str(gif)],
                   check=True)


def render(animation, args):
    """Draws each frame over the cached still background and pipes it to ffmpeg; returns frames/s."""
    scene, canvas = animation.scene, animation.canvas
    moving = scene.moving_artists()
    for artist in moving:
        artist.set_animated(True)
    canvas.draw()
    background = canvas.copy_from_bbox(canvas.figure.bbox)
    ffmpeg = encoder(animation.video, *args.size, args.fps)
    start = time.monotonic()
    try:
        for t in animation.times:
            scene.show(scene.trajectory.row_at(t), animation.first)
            canvas.restore_region(background)
            for artist in moving:
                scene.ax.draw_artist(artist)
            ffmpeg.stdin.write(canvas.buffer_rgba())
        ffmpeg.stdin.close()
    except BrokenPipeError:
        pass
    if ffmpeg.wait() != 0:
        raise RunDirError(f"{animation.video}: ffmpeg failed (exit status {ffmpeg.returncode}; see above)")
    return len(animation.times) / max(time.monotonic() - start, 1e-9)


class Animation:
    """A run directory made ready to render: its scene on an Agg canvas of --size, the frames' instants."""

    def __init__(self, args):
        run = run_directory(args.directory)
        columns, cut = load_trajectory(run / "trajectory.csv", cut_last_row_allowed=True)
        geometry = Geometry(load_scenario(run / "scenario.toml"), run / "scenario.toml")
        trajectory = Trajectory.of_columns(columns)
        self.t_from, self.t_to = interval(args, trajectory)
        self.warnings = [f"{run / 'trajectory.csv'}:{cut}: the last row is cut short: left out"] if cut else []
        early = stopped_early(load_summary(run / "summary.json"), trajectory, geometry)
        self.warnings += [f"{early}: animating what exists"] if early else []
        count = int(np.floor((self.t_to - self.t_from) * args.fps / args.speed + 1e-9)) + 1
        self.times = self.t_from + np.arange(count) * args.speed / args.fps
        self.first = trajectory.row_at(self.t_from)
        width, height = args.size
        self.canvas = FigureCanvasAgg(Figure(figsize=(width / 100, height / 100), dpi=100))
        ax = self.canvas.figure.add_axes([0, 0, 1, 1])
        box = bounds(geometry, trajectory, slice(self.first, trajectory.row_at(self.t_to) + 1))
        self.scene = Scene(ax, geometry, trajectory, Camera(args.view), box)
        if early:
            self.scene.note = f"\nrun stopped early at t = {trajectory.t[-1]:.2f} s"
        self.video = run / "animation.mp4"


def animate(args):
    animation = Animation(args)
    for w in animation.warnings:
        print(f"barsim-animate: {w}", file=sys.stderr)
    rate = render(animation, args)
    if args.gif:
        write_gif(animation.video, animation.video.with_suffix(".gif"), args.fps)
    if not args.quiet:
        print(f"barsim-animate: wrote {animation.video}{' and animation.gif' if args.gif else ''}: "
              f"{len(animation.times)} frames, {args.size[0]}x{args.size[1]} at {args.fps} frames/s, "
              f"t = {animation.t_from:g} to {animation.times[-1]:.6g} s of the run at x{args.speed:g} "
              f"({rate:.0f} frames drawn per second)")
    return 0


def main(argv):
    args = parse_arguments(argv[1:])
    if shutil.which("ffmpeg") is None:
        print("barsim-animate: ffmpeg is not installed (Debian: apt install ffmpeg)", file=sys.stderr)
        return 2
    try:
        return animate(args)
    except RunDirError as e:
        print(f"barsim-animate: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
