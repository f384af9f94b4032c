"""When a run's cables were slack, and when they snapped taut, as barsim-plot marks them.

From summary.json's "cables" object when it has one ("slack_intervals": [{cable, start_s, end_s (null: slack
to the end)}], "snaps": [{t_s, cable, impulse_N_s}]); else from trajectory.csv's columns taut1, taut2 (a slack
interval runs from the first row with the cable slack to the next row with it taut, to the rows'
resolution) and impulse1, impulse2 (a snap at each row with an impulse). A run directory written before
either existed reads as taut cables without a snap (barsim_rundir.CABLE_DEFAULTS).
"""
from collections import namedtuple

from barsim_rundir import RunDirError

CABLES = (1, 2)
# Cable 1 or 2 slack over [start, end] [s]; end None: slack to the last row.
SlackInterval = namedtuple("SlackInterval", "cable start end")
# A slack cable that reached its length at time t [s] and snapped taut, delivering impulse [N s].
Snap = namedtuple("Snap", "t cable impulse")


def slack_intervals(summary, columns, path="summary.json"):
    """The SlackIntervals of the run, ordered by start."""
    record = summary.get("cables", {})
    if "slack_intervals" not in record:
        return sorted((i for cable in CABLES for i in _column_intervals(columns, cable)), key=lambda s: s.start)
    try:
        intervals = [SlackInterval(_cable(e["cable"]), float(e["start_s"]),
                                   None if e["end_s"] is None else float(e["end_s"])) for e in record["slack_intervals"]]
    except (KeyError, TypeError, ValueError) as e:
        raise RunDirError(f"{path}: cables.slack_intervals: expected entries with cable (1 or 2), start_s and "
                          f"end_s [s] (null: slack to the end) ({e!r} is missing or wrong)")
    return sorted(intervals, key=lambda s: s.start)


def snaps(summary, columns, path="summary.json"):
    """The Snaps of the run, ordered by time."""
    record = summary.get("cables", {})
    if "snaps" not in record:
        t = columns["t"]
        return sorted(Snap(t[k], cable, j) for cable in CABLES
                      for k, j in enumerate(columns[f"impulse{cable}"]) if j != 0.0)
    try:
        found = [Snap(float(e["t_s"]), _cable(e["cable"]), float(e["impulse_N_s"])) for e in record["snaps"]]
    except (KeyError, TypeError, ValueError) as e:
        raise RunDirError(f"{path}: cables.snaps: expected entries with t_s [s], cable (1 or 2) and impulse_N_s "
                          f"({e!r} is missing or wrong)")
    return sorted(found)


def _cable(value):
    if value not in CABLES:
        raise ValueError(f"cable {value!r}, not 1 or 2")
    return int(value)


def _column_intervals(columns, cable):
    """The intervals of the rows with taut{cable} 0: from the first such row to the next taut row."""
    t, start = columns["t"], None
    for k, taut in enumerate(columns[f"taut{cable}"]):
        if taut < 0.5 and start is None:
            start = t[k]
        elif taut >= 0.5 and start is not None:
            yield SlackInterval(cable, start, t[k])
            start = None
    if start is not None:
        yield SlackInterval(cable, start, None)
