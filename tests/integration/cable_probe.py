"""What the figure scripts draw of slack cables, read from their own objects. It needs numpy and matplotlib,
so it runs under the interpreter of the installed scripts (their #! line), called by test_figures and
test_animate as
  cable_probe.py BIN_DIR sag AX AY AZ BX BY BZ LENGTH POINTS   the points of barsim_sag.cable_curve for a
                                                               slack cable from a to b
  cable_probe.py BIN_DIR tensions RUN_DIR                      the "Cable tensions" axes of tensions.png and
                                                               overview.png of barsim-plot
  cable_probe.py BIN_DIR follow TRAJECTORY_CSV                 the taut columns of barsim-watch's Follower
                                                               after it polled the file
and prints what it found as JSON.
"""
import json
import sys
from pathlib import Path

from matplotlib.colors import to_hex

from figure_check import load_script


def sag(bin_dir, *numbers):
    sys.path.insert(0, bin_dir)
    from barsim_sag import cable_curve
    *ends, length, points = (float(x) for x in numbers)
    return cable_curve(ends[:3], ends[3:], length, taut=False, points=int(points)).tolist()


def tension_axes(bin_dir, run):
    """Per figure, its cable tension axes: the bands (x extent [s], colour, label), the labelled lines
    (label, colour, marker, and their points when they are few: the snaps) and the legend's texts."""
    figures = load_script(bin_dir, "barsim-plot", "barsim_plot").run_figures(Path(run))
    found = {}
    for name in ("tensions.png", "overview.png"):
        ax = next(ax for ax in figures[name].axes if ax.get_title() == "Cable tensions")
        spans = [{"x": [float(min(p.get_xy()[:, 0])), float(max(p.get_xy()[:, 0]))],
                  "colour": to_hex(p.get_facecolor()), "alpha": p.get_alpha(), "label": p.get_label()}
                 for p in ax.patches]
        lines = [{"label": line.get_label(), "colour": to_hex(line.get_color()), "marker": line.get_marker(),
                  "points": ([[float(x), float(y)] for x, y in zip(line.get_xdata(), line.get_ydata())]
                             if len(line.get_xdata()) < 50 else None)}
                 for line in ax.lines if not line.get_label().startswith("_")]
        found[name] = {"spans": spans, "lines": lines, "legend": [t.get_text() for t in ax.get_legend().get_texts()]}
    return found


def follow(bin_dir, path):
    watch = load_script(bin_dir, "barsim-watch", "barsim_watch")
    follower = watch.Follower(Path(path))
    follower.poll()
    trajectory = follower.trajectory()
    return {"rows": len(follower), "taut1": trajectory.taut[1].tolist(), "taut2": trajectory.taut[2].tolist()}


def main(argv):
    bin_dir, kind, *args = argv[1:]
    probe = {"sag": sag, "tensions": tension_axes, "follow": follow}[kind]
    print(json.dumps(probe(bin_dir, *args)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
