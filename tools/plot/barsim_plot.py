#!/usr/bin/python3
"""barsim-plot RUN_DIR [--quiet]: figures of a barsim run directory, as PNG files in it.

Reads trajectory.csv (required), events.csv and summary.json (optional) and
writes, each 1200 x 650 px:
  bar_position.png      bar position with the setpoints
  bar_attitude.png      bar yaw and pitch with the setpoints
  vehicle_positions.png each vehicle's position
  inputs.png            each vehicle's commanded input u and thrust magnitude
  integrators.png       the integral terms with their equilibrium values xi*
  tensions.png          the cable tensions, each cable's slack intervals shaded in
                        its colour, its snaps as ticks on the zero line
and overview.png (1600 x 1500 px), all of them on one page in the manner of
the paper's Fig. 4. Setpoint changes are dashed grey lines, impulses red bands,
their labels in rows above the axes (not over the curves); every axis has its
unit, every legend sits beside its axes.
For a realtime run (summary.json with step_lateness), also
  timing.png            histograms of the plant's step lateness and of each
                        vehicle's command age, with the control period
                        (the legends in a strip under the histograms)
Exit status 0, or 2 with a message naming what is missing or malformed.
"""
import math
import sys
from pathlib import Path

from barsim_cables import slack_intervals, snaps
from barsim_rundir import RunDirError, load_events, load_summary, load_trajectory, run_directory

FIGSIZE, DPI = (12, 6.5), 100
OVERVIEW_FIGSIZE = (16, 15)
LABEL_PT, LABEL_GAP_PT, LABEL_ROW_PT = 8, 2, 11  # the event labels above the axes: size, gap, row height
VEHICLES = {1: "vehicle 1", 2: "vehicle 2"}
CABLE_COLORS = {1: "C0", 2: "C1"}
SLACK_ALPHA = 0.15
SNAPS_LISTED = 3  # a cable's snap impulses listed in its legend entry, at most; else their number and largest


def setpoint_series(events, t, key):
    """The setpoint value in force at each time, as a step function."""
    setpoints = [e for e in events if e["kind"] == "setpoint"]
    if not setpoints:
        return None
    out, k = [], 0
    for time in t:
        while k + 1 < len(setpoints) and setpoints[k + 1]["time"] <= time + 1e-9:
            k += 1
        out.append(setpoints[k][key])
    return out


def mark_events(ax, events, labels=False):
    """Setpoint changes as dashed lines, impulses as red bands; with labels, their names in a strip above the
    axes (placed by stack_labels), not over the curves. Returns the labels."""
    texts = []
    for e in events:
        if e["kind"] == "setpoint" and e["time"] > 0:
            ax.axvline(e["time"], color="0.5", linestyle="--", linewidth=0.8)
        elif e["kind"] == "disturbance":
            ax.axvspan(e["time"], e["time"] + max(e["duration"] or 0.0, 0.3), color="red", alpha=0.25, linewidth=0)
        else:
            continue  # "applied" rows and the like: acknowledgements of the setpoints and pulses above
        if labels and e.get("label") and (e["kind"] == "disturbance" or e["time"] > 0):
            texts.append(ax.annotate(e["label"], (e["time"], 1.0), xycoords=("data", "axes fraction"),
                                     xytext=(LABEL_GAP_PT, LABEL_GAP_PT), textcoords="offset points",
                                     fontsize=LABEL_PT, va="bottom", ha="left", color="0.3"))
    return texts


def stack_labels(fig, labelled):
    """Puts each axes' event labels (labelled: {axes: [annotation]}) in rows above it: a label goes to the
    lowest row where it clears the labels already there, to the left of its time when it would run past
    the axes' right end; the title rises above the rows. Needs the figure laid out once (a draw)."""
    renderer = fig.canvas.get_renderer()
    fig.canvas.draw()
    gap_px = LABEL_GAP_PT * fig.dpi / 72
    for ax, texts in labelled.items():
        rows = []
        for text in sorted(texts, key=lambda a: a.xy[0]):
            box = text.get_window_extent(renderer)
            x = ax.transData.transform((text.xy[0], 0))[0]
            span = (x + gap_px, x + gap_px + box.width)
            if span[1] > ax.bbox.x1:
                text.set_ha("right")
                text.set_x(-LABEL_GAP_PT)
                span = (x - gap_px - box.width, x - gap_px)
            row = next((k for k, taken in enumerate(rows)
                        if all(span[0] > b + gap_px or span[1] < a - gap_px for a, b in taken)), len(rows))
            if row == len(rows):
                rows.append([])
            rows[row].append(span)
            text.set_y(LABEL_GAP_PT + row * LABEL_ROW_PT)
        ax.set_title(ax.get_title(), pad=6 + len(rows) * LABEL_ROW_PT)


def legend_outside(ax):
    """The legend to the right of the axes, off the data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, fontsize=8)


def degrees(values):
    return [math.degrees(v) for v in values]


def yaw_pitch(d):
    yaw = [math.atan2(y, x) for x, y in zip(d["n_x"], d["n_y"])]
    # unwrap so that a rotation through +-180 deg does not jump
    for k in range(1, len(yaw)):
        while yaw[k] - yaw[k - 1] > math.pi:
            yaw[k] -= 2 * math.pi
        while yaw[k] - yaw[k - 1] < -math.pi:
            yaw[k] += 2 * math.pi
    pitch = [math.asin(max(-1.0, min(1.0, z / math.sqrt(x * x + y * y + z * z))))
             for x, y, z in zip(d["n_x"], d["n_y"], d["n_z"])]
    return degrees(yaw), degrees(pitch)


def plot_bar_position(ax, d, events):
    for axis, color in zip("xyz", ["C0", "C1", "C2"]):
        ax.plot(d["t"], d[f"p_{axis}"], color=color, label=f"$p_{axis}$")
        target = setpoint_series(events, d["t"], axis)
        if target:
            ax.plot(d["t"], target, color=color, linestyle=":", linewidth=1.2, label=f"$p^*_{axis}$")
    ax.set(title="Bar position and setpoints", xlabel="time [s]", ylabel="position [m]")


def plot_bar_attitude(ax, d, events):
    yaw, pitch = yaw_pitch(d)
    ax.plot(d["t"], yaw, color="C0", label=r"yaw $\psi$")
    ax.plot(d["t"], pitch, color="C3", label=r"pitch $\theta$")
    for key, color, name in [("yaw_deg", "C0", r"$\psi^*$"), ("pitch_deg", "C3", r"$\theta^*$")]:
        target = setpoint_series(events, d["t"], key)
        if target:
            ax.plot(d["t"], target, color=color, linestyle=":", linewidth=1.2, label=name)
    ax.set(title="Bar attitude and setpoints", xlabel="time [s]", ylabel="angle [deg]")


def plot_vehicle(ax, d, j):
    for axis, color in zip("xyz", ["C0", "C1", "C2"]):
        ax.plot(d["t"], d[f"p{j}_{axis}"], color=color, label=f"$p_{{{j},{axis}}}$")
    ax.set(title=f"Position of {VEHICLES[j]}", xlabel="time [s]", ylabel="position [m]")


def plot_inputs(ax, d, j):
    for axis, color in zip("xyz", ["C0", "C1", "C2"]):
        ax.plot(d["t"], d[f"u{j}_{axis}"], color=color, label=f"$u_{{{j},{axis}}}$")
    thrust = [math.sqrt(x * x + y * y + z * z)
              for x, y, z in zip(d[f"thrust{j}_x"], d[f"thrust{j}_y"], d[f"thrust{j}_z"])]
    ax.plot(d["t"], thrust, color="k", linewidth=0.8, linestyle="--", label=rf"$|\bar u_{j}|$ (thrust)")
    ax.set(title=f"Commanded input of {VEHICLES[j]}", xlabel="time [s]", ylabel="force [N]")


def plot_integrators(ax, d, summary):
    vehicles = summary.get("vehicles", {})
    for j, color in [(1, "C0"), (2, "C1")]:
        ax.plot(d["t"], d[f"xi{j}"], color=color, label=rf"$\xi_{j}$ ({VEHICLES[j]})")
        star = vehicles.get(str(j), {}).get("xi_equilibrium")
        if star is not None:
            ax.axhline(star, color=color, linestyle=":", linewidth=1.2, label=rf"$\xi_{j}^*$")
    ax.set(title="Integral terms", xlabel="time [s]", ylabel=r"$\xi$ [m s]")


def plot_tensions(ax, d, cables):
    """The tensions; cables: the run's (slack intervals, snaps) (barsim_cables)."""
    for i in (1, 2):
        ax.plot(d["t"], d[f"T{i}"], color=CABLE_COLORS[i], label=f"$T_{i}$ (cable of vehicle {i})")
    ax.axhline(0.0, color="k", linewidth=0.6)
    mark_slack(ax, cables[0], d["t"][-1])
    mark_snaps(ax, cables[1])
    ax.set(title="Cable tensions", xlabel="time [s]", ylabel="tension [N]")


def mark_slack(ax, intervals, last_t):
    """Each slack interval as a band in its cable's colour (one that lasts to the end, to last_t [s]),
    named "cable i slack" once in the legend."""
    named = set()
    for s in intervals:
        label = {} if s.cable in named else {"label": f"cable {s.cable} slack"}
        ax.axvspan(s.start, last_t if s.end is None else s.end, color=CABLE_COLORS[s.cable], alpha=SLACK_ALPHA,
                   linewidth=0, **label)
        named.add(s.cable)


def mark_snaps(ax, found):
    """Each cable's snaps as vertical ticks on the zero line at their times, one legend entry per cable
    with their impulses."""
    for i in (1, 2):
        mine = [s for s in found if s.cable == i]
        if mine:
            ax.plot([s.t for s in mine], [0.0] * len(mine), linestyle="none", marker="|", markersize=14,
                    markeredgewidth=2, color=CABLE_COLORS[i], label=snap_label(i, [s.impulse for s in mine]))


def snap_label(cable, impulses):
    """'cable 1 snap: 0.42 N s', 'cable 1 snaps: 0.42, 0.13 N s', or 'cable 1: 7 snaps, up to 0.42 N s'."""
    if len(impulses) > SNAPS_LISTED:
        return f"cable {cable}: {len(impulses)} snaps, up to {max(impulses):.3g} N s"
    plural = "s" if len(impulses) > 1 else ""
    return f"cable {cable} snap{plural}: {', '.join(f'{j:.3g}' for j in impulses)} N s"


def plot_histogram(ax, histogram, color, label):
    """A summary.json histogram ({"upper_ms": [...], "count": [...]}) as steps over log-log axes."""
    upper, count = histogram.get("upper_ms", []), histogram.get("count", [])
    if upper:
        ax.step(upper, count, where="pre", color=color, label=label)


def whole_decades(ax):
    """Log axes from just below the decade below the data to just above the decade above, labelled at the
    decades only: data within one decade would otherwise get a label at every minor tick, one over the
    other."""
    from matplotlib.ticker import NullFormatter
    (x0, y0), (x1, y1) = ax.dataLim.get_points()
    for axis, lo, hi, set_lim in ((ax.xaxis, x0, x1, ax.set_xlim), (ax.yaxis, y0, y1, ax.set_ylim)):
        if not (math.isfinite(lo) and math.isfinite(hi) and lo > 0):
            continue
        low, high = 10.0 ** math.floor(math.log10(lo)), 10.0 ** math.ceil(math.log10(hi))
        # A little past the decades: a decade's label at the corner would meet the other axis's.
        set_lim(low / 1.5, 1.5 * (high if high > low else 10.0 * low))
        axis.set_minor_formatter(NullFormatter())


def plot_timing(summary, title):
    """The realtime run's timing: step lateness and command ages (timing.png), each legend in a strip
    under its histogram."""
    fig = new_figure(FIGSIZE)
    (late, age), keys = fig.subplots(2, 2, gridspec_kw={"height_ratios": [6, 1]})
    lateness = summary["step_lateness"]
    plot_histogram(late, lateness.get("histogram", {}), "C2",
                   f"p99 {lateness.get('p99_ms', 0):.3f} ms, max {lateness.get('max_ms', 0):.2f} ms")
    late.set(title="Plant: how late each step began after its deadline", xlabel="lateness [ms]",
             ylabel="steps [count]")
    period_ms = 1e3 * summary.get("control_period_s", 0.0)
    for j, color in [(1, "C0"), (2, "C1")]:
        c = summary.get("commands", {}).get(str(j), {})
        plot_histogram(age, c.get("age_histogram", {}), color,
                       f"{VEHICLES[j]}: p99 {c.get('age_p99_ms', 0):.2f} ms, "
                       f"{c.get('deadline_misses', 0)} deadline misses in {c.get('steps', 0)} steps")
    if period_ms > 0:
        age.axvline(period_ms, color="k", linestyle=":", label=f"control period {period_ms:g} ms")
    age.set(title="Command age when applied", xlabel="age [ms]", ylabel="steps [count]")
    for ax, key in zip((late, age), keys):
        ax.set_xscale("log")
        ax.set_yscale("log")
        whole_decades(ax)
        ax.grid(True, alpha=0.3)
        key.axis("off")
        key.legend(*ax.get_legend_handles_labels(), loc="upper center", fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10, color="0.3")
    return fig


def finish(ax, events, labels=True):
    """Events, grid and legend of a panel; returns its event labels."""
    texts = mark_events(ax, events, labels)
    ax.grid(True, alpha=0.3)
    legend_outside(ax)
    return texts


def new_figure(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def run_figures(run):
    """The figures of a run directory, {file name: Figure}, not saved; RunDirError when a file is missing
    or malformed."""
    d = load_trajectory(run_directory(run) / "trajectory.csv")
    events = load_events(run / "events.csv")
    summary = load_summary(run / "summary.json")
    cables = slack_intervals(summary, d, run / "summary.json"), snaps(summary, d, run / "summary.json")
    panels = [
        ("bar_position.png", lambda ax: plot_bar_position(ax, d, events)),
        ("bar_attitude.png", lambda ax: plot_bar_attitude(ax, d, events)),
        ("vehicle_positions.png", None),
        ("inputs.png", None),
        ("integrators.png", lambda ax: plot_integrators(ax, d, summary)),
        ("tensions.png", lambda ax: plot_tensions(ax, d, cables)),
    ]
    pairs = {"vehicle_positions.png": lambda ax, j: plot_vehicle(ax, d, j),
             "inputs.png": lambda ax, j: plot_inputs(ax, d, j)}
    title = summary.get("scenario", run.name)
    figures = {}
    for name, draw in panels:
        fig = new_figure(FIGSIZE)
        if draw is not None:
            ax = fig.subplots()
            draw(ax)
            stack_labels(fig, {ax: finish(ax, events)})
        else:
            axes = fig.subplots(1, 2, sharey=True)
            for j, ax in zip((1, 2), axes):
                pairs[name](ax, j)
                finish(ax, events, labels=False)
        fig.suptitle(title, fontsize=10, color="0.3")
        figures[name] = fig

    fig = new_figure(OVERVIEW_FIGSIZE)
    axes = fig.subplots(4, 2)
    layout = [(axes[0][0], lambda ax: plot_bar_position(ax, d, events)),
              (axes[0][1], lambda ax: plot_bar_attitude(ax, d, events)),
              (axes[1][0], lambda ax: plot_vehicle(ax, d, 1)), (axes[1][1], lambda ax: plot_vehicle(ax, d, 2)),
              (axes[2][0], lambda ax: plot_inputs(ax, d, 1)), (axes[2][1], lambda ax: plot_inputs(ax, d, 2)),
              (axes[3][0], lambda ax: plot_integrators(ax, d, summary)),
              (axes[3][1], lambda ax: plot_tensions(ax, d, cables))]
    labelled = {}
    for ax, draw in layout:
        draw(ax)
        labelled[ax] = finish(ax, events, labels=ax in (axes[0][0], axes[0][1]))
    fig.suptitle(f"{title}: bar carried by two different UAVs", fontsize=13)
    stack_labels(fig, labelled)
    figures["overview.png"] = fig
    if summary.get("step_lateness"):  # a realtime run
        figures["timing.png"] = plot_timing(summary, title)
    return figures


def main(argv):
    args = [a for a in argv[1:] if a != "--quiet"]
    quiet = len(args) != len(argv) - 1
    if len(args) != 1 or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if args and args[0] in ("-h", "--help") else 2
    run = Path(args[0])
    try:
        import matplotlib  # noqa: F401 (only to say so when it is missing)
    except ImportError:
        print("barsim-plot: matplotlib is not installed (Debian: apt install python3-matplotlib)", file=sys.stderr)
        return 2
    try:
        figures = run_figures(run)
    except RunDirError as e:
        print(f"barsim-plot: {e}", file=sys.stderr)
        return 2
    for name, fig in figures.items():
        fig.savefig(run / name)
    if not quiet:
        print(f"barsim-plot: wrote {len(figures)} figures to {run}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
