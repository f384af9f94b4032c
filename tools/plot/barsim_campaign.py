#!/usr/bin/python3
"""barsim-campaign-plot DIR [--quiet]: the figures of a campaign directory, from
the campaign.csv and summary.json that `barsim campaign` wrote (docs/campaigns.md).

  campaign-success-KEY.png  for each varied key that takes more than one
                            value: the success rate of each of summary.json's
                            bins of the key (a numeric key's quantile bins,
                            drawn over their range of values) or of each of its
                            values (a key whose values are not numbers; arrays
                            of numbers drawn at their length, e.g. a wind
                            velocity at its speed), with the Wilson 95 %
                            interval; under it, every sample at its value,
                            succeeded or failed (refused apart)
  campaign-scatter.png      the two most influential keys drawn on a numeric
                            axis (numbers, arrays at their length) against each
                            other, one marker per sample, succeeded or failed;
                            with one such key, that key against each sample's
                            smallest cable tension; none without one

KEY in a file name is the key as written with `[N]` as `.N` and any character
other than letters, digits, '.', '_' and '-' as '_'
(world.vehicle[2].cable_length: campaign-success-world.vehicle.2.cable_length.png).
Exit status 0, or 2 with a message naming what is missing or malformed.
"""
import csv
import importlib.machinery
import importlib.util
import json
import math
import re
import sys
from pathlib import Path

FIGSIZE, DPI = (9, 6), 100
COLORS = {"succeeded": "tab:green", "failed": "tab:red", "refused": "0.5"}
MARKERS = {"succeeded": "o", "failed": "x", "refused": "s"}
REQUIRED = ["sample", "seed", "outcome", "reason", "success"]


class CampaignDirError(Exception):
    pass


def map_units():
    """barsim-map-plot's units of the scenario's keys, beside this script installed or in the source tree."""
    here = Path(__file__).resolve().parent
    for name in ("barsim-map-plot", "barsim_map.py"):
        if (here / name).is_file():
            loader = importlib.machinery.SourceFileLoader("barsim_map", str(here / name))
            module = importlib.util.module_from_spec(importlib.util.spec_from_loader("barsim_map", loader))
            loader.exec_module(module)
            return module.UNITS
    return {}


UNITS = map_units()
UNITS.update({"wind.velocity": "m/s", "wind.gust_intensity": "m/s", "wind.gust_length": "m",
              "control.believed.bar_mass": "kg", "control.believed.bar_inertia": "kg m²",
              "control.believed.vehicle.mass": "kg", "control.believed.vehicle.cable_length": "m",
              "control.believed.vehicle.attachment": "m"})


def unit_of(key):
    """The key's unit ("1" when it has none here); an entry's index, [2] or .2, does not count."""
    return UNITS.get(re.sub(r"\[\d+\]|\.\d+(?=\.)", "", key), "1")


def file_key(key):
    return re.sub(r"[^A-Za-z0-9._-]", "_", re.sub(r"\[(\d+)\]", r".\1", key))


def load(directory):
    """(rows of campaign.csv, summary.json, the varied keys in the file's order)."""
    csv_path, json_path = directory / "campaign.csv", directory / "summary.json"
    for p in (csv_path, json_path):
        if not p.is_file():
            raise CampaignDirError(f"{p}: missing (expected the output of barsim campaign)")
    summary = json.loads(json_path.read_text())
    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        rows = list(reader)
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise CampaignDirError(f"{csv_path}: no column {', '.join(missing)} (expected barsim campaign's columns)")
    keys = header[header.index("seed") + 1:header.index("outcome")]
    documented = [s["key"] for s in summary.get("sensitivity", [])]
    if documented != keys:
        raise CampaignDirError(f"{json_path}: sensitivity of {documented}, but {csv_path} varies {keys}")
    if len(rows) != summary.get("samples"):
        raise CampaignDirError(f"{csv_path}: {len(rows)} rows, but {json_path} says {summary.get('samples')} samples")
    return rows, summary, keys


def verdict(row):
    return "refused" if row["outcome"] == "refused" else "succeeded" if row["success"] == "1" else "failed"


def array_length(text):
    """The Euclidean length of a TOML array of numbers, or None when the text is not one."""
    m = re.fullmatch(r"\s*\[([^\[\]]*)\]\s*", text)
    try:
        return math.hypot(*(float(x) for x in m.group(1).split(","))) if m and m.group(1).strip() else None
    except ValueError:
        return None


def groups_of(sensitivity):
    """The key's groups as (x, x_low, x_high, group) and the axis: numeric, by length, or by position."""
    if sensitivity["kind"] == "numeric":
        return [((b["low"] + b["high"]) / 2, b["low"], b["high"], b) for b in sensitivity["bins"]], "numeric"
    lengths = [array_length(v["value"]) for v in sensitivity["values"]]
    if lengths and all(x is not None for x in lengths):
        return [(x, x, x, v) for x, v in zip(lengths, sensitivity["values"])], "length"
    return [(k, k, k, v) for k, v in enumerate(sensitivity["values"])], "position"


def sample_x(row, key, axis, positions):
    text = row[key]
    return float(text) if axis == "numeric" else array_length(text) if axis == "length" else positions[text]


def new_figure(rows=1, ratios=None):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGSIZE, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(rows, 1, sharex=True, gridspec_kw={"height_ratios": ratios} if ratios else None)


def success_figure(rows, summary, sensitivity):
    """campaign-success-KEY.png's figure, not saved."""
    key = sensitivity["key"]
    groups, axis = groups_of(sensitivity)
    fig, (ax, strip) = new_figure(2, [3, 1])
    for x, low, high, g in groups:
        w = g["wilson_95"]
        ax.errorbar([x], [g["success_rate"]], yerr=[[g["success_rate"] - w["low"]], [w["high"] - g["success_rate"]]],
                    color="black", marker="o", capsize=4, linestyle="none")
        if high > low:
            ax.hlines(g["success_rate"], low, high, color="black", linewidth=2.5)
    ax.plot([], [], color="black", marker="o", linestyle="none",
            label="success rate, Wilson 95 % interval" + (" (bar: the bin's values)" if axis == "numeric" else ""))
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("success rate [1]")
    overall = summary["wilson_95"]
    ax.axhspan(overall["low"], overall["high"], color="tab:blue", alpha=0.12, linewidth=0,
               label=f"all {summary['samples']} samples: {summary['succeeded']} succeeded")
    ax.set_title(f"success of {summary['samples']} samples against {key} (spread {sensitivity['spread']:.2f})")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    positions = {g["value"]: k for k, (_, _, _, g) in enumerate(groups)} if axis == "position" else {}
    levels = {"succeeded": 2, "failed": 1, "refused": 0}
    for name, level in levels.items():
        xs = [sample_x(r, key, axis, positions) for r in rows if verdict(r) == name]
        strip.plot(xs, [level] * len(xs), linestyle="none", marker=MARKERS[name], color=COLORS[name], alpha=0.5,
                   markersize=5, label=f"{name} ({len(xs)})")
    strip.set_yticks(list(levels.values()), list(levels))
    strip.set_ylim(-0.6, 2.6)
    strip.set_ylabel("sample [1]")
    strip.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    if axis == "position":
        strip.set_xticks(range(len(groups)), [g["value"] for _, _, _, g in groups], rotation=20, fontsize=8)
        strip.set_xlim(-0.5, len(groups) - 0.5)
    label = axis_label(key, axis)
    for a in (ax, strip):  # each its own x axis, readable on its own
        a.tick_params(labelbottom=True)
        a.set_xlabel(label)
    return fig


def axis_label(key, axis):
    return f"{'|' + key + '|' if axis == 'length' else key} [{unit_of(key)}]"


def scatter_figure(rows, summary):
    """campaign-scatter.png's figure, not saved; None without a key on a numeric axis."""
    axes = {s["key"]: groups_of(s)[1] for s in summary["sensitivity"] if len(groups_of(s)[0]) > 1}
    keys = [k for k in summary["most_influential"] if axes.get(k) in ("numeric", "length")][:2]
    if not keys:
        return None
    fig, ax = new_figure()

    def y_of(r):
        return sample_x(r, keys[1], axes[keys[1]], {}) if len(keys) == 2 else float(r["min_tension"])

    for name in COLORS:
        chosen = [r for r in rows if verdict(r) == name and (len(keys) == 2 or r["min_tension"] != "")]
        ax.plot([sample_x(r, keys[0], axes[keys[0]], {}) for r in chosen], [y_of(r) for r in chosen],
                linestyle="none", marker=MARKERS[name], color=COLORS[name], alpha=0.7, label=f"{name} ({len(chosen)})")
    ax.set_xlabel(axis_label(keys[0], axes[keys[0]]))
    ax.set_ylabel(axis_label(keys[1], axes[keys[1]]) if len(keys) == 2 else "smallest cable tension over the run [N]")
    ax.set_title(f"{summary['samples']} samples: {summary['succeeded']} succeeded")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    return fig


def campaign_figures(directory):
    """{file name: figure} of every figure of the campaign directory."""
    rows, summary, _ = load(directory)
    figures = {f"campaign-success-{file_key(s['key'])}.png": success_figure(rows, summary, s)
               for s in summary["sensitivity"] if len(groups_of(s)[0]) > 1}
    scatter = scatter_figure(rows, summary)
    if scatter is not None:
        figures["campaign-scatter.png"] = scatter
    return figures


def main(argv):
    quiet = "--quiet" in argv
    args = [a for a in argv if a != "--quiet"]
    if len(args) != 1:
        print("usage: barsim-campaign-plot DIR [--quiet]", file=sys.stderr)
        return 2
    directory = Path(args[0])
    try:
        figures = campaign_figures(directory)
    except (CampaignDirError, ValueError, KeyError, TypeError) as e:
        print(f"barsim-campaign-plot: {directory}: {e}", file=sys.stderr)
        return 2
    for name, fig in figures.items():
        fig.savefig(directory / name)
        if not quiet:
            print(f"barsim-campaign-plot: wrote {directory / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
