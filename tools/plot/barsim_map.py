#!/usr/bin/python3
"""barsim-map-plot MAP_DIR [--quiet]: map.png from the map.csv and map.json
that `barsim map` wrote.

A heat map of the largest real part of the closed loop's eigenvalues over the
grid (blue: stable, red: unstable, white at 0, each side on its own scale), the stability
boundary (its zero contour) in black, the zero contours of the theory's
stability conditions (companion (88), (94), (100) and the base gains' signs)
dashed where they cross the map, hatched cells where the point could not be
analysed (no equilibrium with taut cables, an invalid scenario), the
scenario's own point as a star, and the points given with --mark as
diamonds. Exit status 0, or 2 with a message.
"""
import csv
import json
import math
import re
import sys
from pathlib import Path


class MapDirError(Exception):
    pass


# The unit of each key a map can vary, as docs/scenario.md gives it ("1": a number without one), by its
# table and name without the vehicle's index: world.vehicle[1].cable_length is world.vehicle.cable_length.
UNITS = {"world.g": "m/s²", "world.bar.mass": "kg", "world.bar.inertia": "kg m²", "world.vehicle.mass": "kg",
         "world.vehicle.cable_length": "m", "world.vehicle.attachment": "m", "control.bar_mass_estimate": "kg",
         "control.saturation.position_x": "m", "control.saturation.position_y": "m",
         "control.saturation.position_z": "m", "control.saturation.velocity_x": "m/s",
         "control.saturation.velocity_y": "m/s", "control.saturation.velocity_z": "m/s",
         "control.saturation.yaw_rate": "rad/s", "control.saturation.integral": "m/s²",
         "control.vehicle.mass_estimate": "kg", "simulation.control_period": "s", "simulation.substeps": "1",
         "simulation.duration": "s", "simulation.record_every": "1", "analysis.lambda": "1/s",
         "pitch_deg": "deg", "normal_force": "N", "normal_force_ratio": "1"}
for table in ("control", "control.vehicle"):
    UNITS.update({f"{table}.kp_{a}": "1/s²" for a in "xyz"} | {f"{table}.kd_{a}": "1/s" for a in "xyz"}
                 | {f"{table}.ki_z": "1/s³", f"{table}.k_r": "1/s"})
UNITS.update({"control.vehicle.kp_psi": "1/s²", "control.vehicle.kd_psi": "1/s"})


def axis_label(key):
    """The key with its unit, "world.vehicle[1].cable_length [m]"; the key alone when it has none here."""
    unit = UNITS.get(re.sub(r"\[\d+\]", "", key))
    return f"{key} [{unit}]" if unit else key


def load(directory):
    csv_path, json_path = directory / "map.csv", directory / "map.json"
    for p in (csv_path, json_path):
        if not p.is_file():
            raise MapDirError(f"{p}: missing (expected the output of barsim map)")
    meta = json.loads(json_path.read_text())
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    nx, ny = meta["x"]["n"], meta["y"]["n"]
    if len(rows) != nx * ny:
        raise MapDirError(f"{csv_path}: {len(rows)} rows, expected {nx} x {ny} = {nx * ny}")
    return meta, rows


def grid(rows, nx, ny, column):
    values = [[math.nan] * nx for _ in range(ny)]
    for k, row in enumerate(rows):
        text = row.get(column, "")
        values[k // nx][k % nx] = float(text) if text not in ("", None) else math.nan
    return values


def main(argv):
    quiet = "--quiet" in argv
    args = [a for a in argv if a != "--quiet"]
    if len(args) != 1:
        print("usage: barsim-map-plot MAP_DIR [--quiet]", file=sys.stderr)
        return 2
    directory = Path(args[0])
    try:
        meta, rows = load(directory)
    except (MapDirError, ValueError, KeyError) as e:
        print(f"barsim-map-plot: {e}", file=sys.stderr)
        return 2
    fig = map_figure(meta, rows)
    out = directory / "map.png"
    fig.savefig(out)
    if not quiet:
        print(f"barsim-map-plot: wrote {out}")
    return 0


def map_figure(meta, rows):
    """map.png's figure, not saved, from map.json's meta and map.csv's rows."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    x, y = meta["x"], meta["y"]
    xs = np.linspace(x["lo"], x["hi"], x["n"])
    ys = np.linspace(y["lo"], y["hi"], y["n"])
    metric = np.array(grid(rows, x["n"], y["n"], "max_real_part"))
    fig = Figure(figsize=(9, 7), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    ax, key = fig.subplots(2, 1, gridspec_kw={"height_ratios": [5, 1]})
    finite = metric[np.isfinite(metric)]
    low = float(np.min(finite)) if finite.size else -1.0
    high = float(np.max(finite)) if finite.size else 1.0
    # White at 0, each side on its own scale: a stable region close to the
    # boundary stays visibly blue beside a strongly unstable one.
    norm = TwoSlopeNorm(vmin=min(low, -1e-9), vcenter=0.0, vmax=max(high, 1e-9))
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(metric), cmap="RdBu_r", norm=norm, shading="nearest")
    bar = fig.colorbar(mesh, ax=ax, label="largest real part of the closed loop's eigenvalues [1/s]")
    # Each side of 0 fills half the bar, whatever its range: ticks on both halves (the default may give
    # the shorter range none).
    bar.set_ticks(np.concatenate([np.linspace(low, 0.0, 5) if low < 0 else [0.0],
                                  np.linspace(0.0, high, 5)[1:] if high > 0 else []]))
    failed = np.array([[0.0] * x["n"] for _ in range(y["n"])])
    for k, row in enumerate(rows):
        if row["status"] != "ok":
            failed[k // x["n"]][k % x["n"]] = 1.0
    extra_handles = []
    if failed.any():
        ax.contourf(xs, ys, failed, levels=[0.5, 1.5], colors="none", hatches=["//"])
        extra_handles.append(Patch(facecolor="none", edgecolor="black", hatch="//",
                                   label="not analysed (see map.csv status: no equilibrium, invalid scenario)"))
    if finite.size and np.nanmin(metric) < 0 < np.nanmax(metric):
        ax.contour(xs, ys, metric, levels=[0.0], colors="black", linewidths=2.0)
        ax.plot([], [], color="black", linewidth=2.0, label="stability boundary (largest real part 0)")
    styles = ["--", ":", "-."]
    for k, name in enumerate(meta["conditions"]):
        margin = np.array(grid(rows, x["n"], y["n"], f"margin: {name}"))
        if np.isfinite(margin).sum() < 4 or not (np.nanmin(margin) < 0 < np.nanmax(margin)):
            continue
        ax.contour(xs, ys, margin, levels=[0.0], colors=f"C{k % 10}", linestyles=styles[k % 3], linewidths=1.2)
        ax.plot([], [], color=f"C{k % 10}", linestyle=styles[k % 3], label=f"boundary of {name}")
    if x.get("scenario_value") is not None and y.get("scenario_value") is not None:
        ax.plot([x["scenario_value"]], [y["scenario_value"]], marker="*", markersize=16, color="gold",
                markeredgecolor="black", linestyle="none", label="the scenario")
    for k, mark in enumerate(meta.get("marks", [])):
        ax.plot([mark["x"]], [mark["y"]], marker="D", markersize=10, color=f"C{(k + 4) % 10}",
                markeredgecolor="black", linestyle="none", label=mark["label"])
    ax.set_xlabel(axis_label(x["key"]))
    ax.set_ylabel(axis_label(y["key"]))
    ax.set_title(f"{Path(meta['scenario']).name}: stability at the equilibrium of setpoint {meta['setpoint']}")
    handles, _ = ax.get_legend_handles_labels()
    key.axis("off")  # the legend's strip under the map, off the data
    key.legend(handles=handles + extra_handles, loc="upper center", ncol=2, fontsize=8, frameon=False)
    return fig


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
