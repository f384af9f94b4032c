"""Is a matplotlib figure readable at its saved size? The checks of test_figures, on the Figure objects that
the plot scripts build (not on their PNGs):
  - no two drawn texts overlap (titles, axis and tick labels, legend texts, annotations, colour-bar labels,
    offset texts: every Text the figure draws, with its extent in pixels), none is cut off at the figure's
    edge, none is smaller than MIN_FONT_PT;
  - every visible axis of a drawn axes has a label with a unit in brackets ("time [s]"), and so has every
    colour bar;
  - a legend either lies outside every axes' data area or covers none of its data (lines, markers, patches,
    contours; a heat map fills its axes).
It needs matplotlib, so it runs under the interpreter of the installed scripts (their #! line, Debian's
python3-matplotlib), called by test_figures as
  figure_check.py BIN_DIR plot RUN_DIR        the figures of barsim-plot
  figure_check.py BIN_DIR map MAP_DIR         map.png of barsim-map-plot
  figure_check.py BIN_DIR campaign DIR        the figures of barsim-campaign-plot
  figure_check.py BIN_DIR animate RUN_DIR T.. the frames of barsim-animate at times T [s]
  figure_check.py BIN_DIR selftest            figures made to fail each check
and prints {figure: [problem, ...]} as JSON; or
  figure_check.py BIN_DIR texts RUN_DIR NAME  every text figure NAME of barsim-plot draws, with its extent
and prints [[text, x0, y0, x1, y1], ...] [px] as JSON.
"""
import importlib.machinery
import importlib.util
import itertools
import json
import re
import sys
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.text import Text
from matplotlib.transforms import Bbox

TOLERANCE_PX = 1.0  # an overlap of at most this much, across and up, is a touch
MIN_FONT_PT = 7.0
UNIT = re.compile(r"\[[^\]]+\]$")  # at the end: "world.vehicle[1].cable_length" has none


def drawn_texts(fig):
    """Every non-empty visible Text the figure draws, with its extent [px], from one draw of the figure."""
    drawn, original = [], Text.draw

    def record(self, renderer):
        original(self, renderer)
        if self.get_visible() and self.get_text().strip():
            drawn.append((self, self.get_window_extent(renderer)))

    Text.draw = record
    try:
        fig.canvas.draw()
    finally:
        Text.draw = original
    return drawn


def describe(text):
    return f"{text.get_text()!r}"


def overlap(a, b):
    """How far two boxes overlap across and up [px] (negative: apart)."""
    return min(a.x1, b.x1) - max(a.x0, b.x0), min(a.y1, b.y1) - max(a.y0, b.y0)


def text_problems(fig, drawn):
    problems = []
    for (a, box_a), (b, box_b) in itertools.combinations(drawn, 2):
        across, up = overlap(box_a, box_b)
        if across > TOLERANCE_PX and up > TOLERANCE_PX:
            problems.append(f"text {describe(a)} overlaps text {describe(b)} by {across:.0f} x {up:.0f} px")
    edge = fig.bbox
    for text, box in drawn:
        if (box.x0 < edge.x0 - TOLERANCE_PX or box.y0 < edge.y0 - TOLERANCE_PX or box.x1 > edge.x1 + TOLERANCE_PX
                or box.y1 > edge.y1 + TOLERANCE_PX):
            problems.append(f"text {describe(text)} is cut off at the figure's edge")
        if text.get_fontsize() < MIN_FONT_PT:
            problems.append(f"text {describe(text)} is {text.get_fontsize():g} pt, below {MIN_FONT_PT:g} pt")
    return problems


def axis_problems(fig):
    problems = []
    for ax in fig.axes:
        colorbar = getattr(ax, "_colorbar", None)
        if colorbar is not None:
            long_axis = ax.yaxis if colorbar.orientation == "vertical" else ax.xaxis
            if not UNIT.search(long_axis.get_label_text()):
                problems.append(f"colour bar {long_axis.get_label_text()!r}: expected a label with a unit in brackets")
            continue
        if not ax.axison or not ax.get_visible():
            continue
        name = ax.get_title() or "an axes"
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if axis.get_visible() and not UNIT.search(axis.get_label_text()):
                problems.append(f"axes {name!r}: {which} label {axis.get_label_text()!r}: expected a unit in brackets")
    return problems


def covers(artist, box, filled):
    path = artist.get_transform().transform_path(artist.get_path())
    return len(path.vertices) > 0 and path.intersects_bbox(box, filled=filled)


def data_under(ax, box):
    """What of the axes' data lies under the box (pixels), as a description, or None."""
    if ax.images or any(type(c).__name__ == "QuadMesh" for c in ax.collections):
        return "its heat map"
    for line in ax.lines:
        if line.get_visible() and len(line.get_xdata()) and covers(line, box, filled=False):
            return f"line {line.get_label()!r}"
    for patch in ax.patches:
        if patch.get_visible() and covers(patch, box, filled=True):
            return f"a patch ({type(patch).__name__})"
    for collection in ax.collections:
        transform = collection.get_transform()
        for path in collection.get_paths():
            if len(path.vertices) and transform.transform_path(path).intersects_bbox(box, filled=False):
                return f"a {type(collection).__name__} (contour or band)"
    return None


def legend_problems(fig, renderer):
    problems = []
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    data_axes = [ax for ax in fig.axes if getattr(ax, "_colorbar", None) is None]
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in data_axes:
            across, up = overlap(box, ax.bbox)
            if across <= TOLERANCE_PX or up <= TOLERANCE_PX:
                continue
            inside = Bbox.intersection(box, ax.bbox)
            under = data_under(ax, inside)
            if under is not None:
                first = legend.get_texts()[0].get_text() if legend.get_texts() else ""
                problems.append(f"legend ({first!r}, ...) covers {under} of axes {ax.get_title()!r}")
    return problems


def text_extents(fig):
    """Every text the figure draws, [text, x0, y0, x1, y1] in pixels, drawn as savefig draws a PNG."""
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    return [[text.get_text(), *box.extents] for text, box in drawn_texts(fig)]


def problems(fig):
    """Every reason the figure is hard to read, as sentences ([] when none), drawn as savefig draws a PNG."""
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    drawn = drawn_texts(fig)
    renderer = fig.canvas.get_renderer()
    return text_problems(fig, drawn) + axis_problems(fig) + legend_problems(fig, renderer)


def load_script(bin_dir, program, module):
    """An installed script (no .py) as a module, with its shared modules importable beside it."""
    sys.path.insert(0, str(bin_dir))
    loader = importlib.machinery.SourceFileLoader(module, str(Path(bin_dir) / program))
    script = importlib.util.module_from_spec(importlib.util.spec_from_loader(module, loader))
    loader.exec_module(script)
    return script


def plot_figures(bin_dir, run):
    return load_script(bin_dir, "barsim-plot", "barsim_plot").run_figures(Path(run))


def map_figures(bin_dir, directory):
    barsim_map = load_script(bin_dir, "barsim-map-plot", "barsim_map")
    return {"map.png": barsim_map.map_figure(*barsim_map.load(Path(directory)))}


def campaign_figures(bin_dir, directory):
    return load_script(bin_dir, "barsim-campaign-plot", "barsim_campaign").campaign_figures(Path(directory))


def animate_figures(bin_dir, run, *times):
    """One figure per instant: the scene of barsim-animate moved to the row at that time."""
    animate = load_script(bin_dir, "barsim-animate", "barsim_animate")
    animation = animate.Animation(animate.parse_arguments([str(run), "--quiet"]))
    figures = {}
    for t in times:
        animation.scene.show(animation.scene.trajectory.row_at(float(t)), animation.first)
        figures[f"animation at t = {t} s"] = problems(animation.canvas.figure)
    return figures


def selftest_figures():
    """Figures each of which breaks one check, so that a check that finds nothing is seen not to work."""
    def figure(xlabel="time [s]"):
        fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")
        ax = fig.add_subplot()
        ax.set(xlabel=xlabel, ylabel="position [m]")
        return fig, ax

    figures = {}
    fig, ax = figures["overlapping texts"] = figure()
    ax.text(0.1, 0.5, "first label", transform=ax.transAxes)
    ax.text(0.12, 0.51, "second label", transform=ax.transAxes)
    figures["a label without a unit"] = figure(xlabel="time")
    fig, ax = figures["a legend over the line"] = figure()
    ax.plot([0, 1], [0, 1], label="rising")
    ax.legend(loc="center")
    fig, ax = figures["a colour bar without a unit"] = figure()
    fig.colorbar(ax.pcolormesh([[0.0, 1.0], [1.0, 0.0]]), ax=ax, label="largest real part")
    fig, ax = figures["a text off the figure"] = figure()
    ax.text(1.5, 0.5, "far right", transform=ax.transAxes, fontsize=5)
    return {name: fig for name, (fig, ax) in figures.items()}


def main(argv):
    bin_dir, kind, *args = argv[1:]
    if kind == "animate":
        print(json.dumps(animate_figures(bin_dir, *args)))
        return 0
    if kind == "texts":
        run, name = args
        print(json.dumps(text_extents(plot_figures(bin_dir, run)[name])))
        return 0
    build = {"plot": lambda: plot_figures(bin_dir, *args), "map": lambda: map_figures(bin_dir, *args),
             "campaign": lambda: campaign_figures(bin_dir, *args),
             "selftest": selftest_figures}[kind]
    print(json.dumps({name: problems(fig) for name, fig in build().items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
