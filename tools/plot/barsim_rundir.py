"""The files of a barsim run directory, as barsim-plot, barsim-animate and barsim-watch read them.

  trajectory.csv  one row per recorded step (docs/runtime.md); grows while a run is written
  events.csv      the timeline and what happened (written when the run ends)
  summary.json    the run's outcome (written when the run ends), with its cables' slack intervals and snaps
  scenario.toml   the scenario the run was started with (written when it starts)

Every error is a RunDirError whose message names the file (and line) and what was expected.
"""
import csv
import json
import tomllib

REQUIRED = ["t", "p_x", "p_y", "p_z", "n_x", "n_y", "n_z", "p1_x", "p1_y", "p1_z", "p2_x", "p2_y", "p2_z",
            "xi1", "xi2", "T1", "T2", "u1_x", "u1_y", "u1_z", "u2_x", "u2_y", "u2_z",
            "thrust1_x", "thrust1_y", "thrust1_z", "thrust2_x", "thrust2_y", "thrust2_z"]
# The cables' columns, and their values in a run directory written before they existed (taut, no snap):
# taut_i is 1 when cable i is taut at the row's time, 0 when slack; impulse_i [N s] what a snap of cable i
# delivered in the step that ended at the row.
CABLE_DEFAULTS = {"taut1": 1.0, "taut2": 1.0, "impulse1": 0.0, "impulse2": 0.0}
COLUMNS = REQUIRED + list(CABLE_DEFAULTS)


class RunDirError(Exception):
    pass


def run_directory(path):
    if not path.is_dir():
        raise RunDirError(f"{path}: not a directory (expected a barsim run directory)")
    return path


class TrajectoryLines:
    """Parses the lines of a trajectory.csv one by one: the header, then each row into the values of
    COLUMNS, in that order (CABLE_DEFAULTS' values for cable columns the file lacks). So it reads a
    finished file as well as one being written (barsim watch parses each new line as it arrives)."""

    def __init__(self, path):
        self.path = path
        self.lines = 0
        self._index = None  # per column of COLUMNS, its field in the file's rows, or None: not there

    def parse(self, line):
        """The row's values (floats, in COLUMNS' order), or None for the header."""
        self.lines += 1
        fields = line.rstrip("\r").split(",")  # no field of a trajectory is quoted
        if self._index is None:
            missing = [c for c in REQUIRED if c not in fields]
            if missing:
                raise RunDirError(f"{self.path}: not a barsim trajectory: missing columns {', '.join(missing)}")
            self._index = [fields.index(c) if c in fields else None for c in COLUMNS]
            return None
        try:
            return [float(fields[k]) if k is not None else CABLE_DEFAULTS[c] for c, k in zip(COLUMNS, self._index)]
        except (IndexError, ValueError):
            raise RunDirError(f"{self.path}:{self.lines}: malformed row (expected numbers in every column)")


def load_trajectory(path, cut_last_row_allowed=False):
    """The columns of a trajectory.csv (lists of floats by name). With cut_last_row_allowed, a last line
    without its newline that does not parse (a file still being written, or a recorder killed mid-row)
    is left out and its line number returned as the second value (else None)."""
    if not path.is_file():
        raise RunDirError(f"{path}: missing (expected the trajectory.csv of a barsim run)")
    text = path.read_text()
    lines = text.splitlines()
    parser, rows, cut = TrajectoryLines(path), [], None
    for number, line in enumerate(lines, start=1):
        try:
            values = parser.parse(line)
        except RunDirError:
            if not (cut_last_row_allowed and number == len(lines) and not text.endswith("\n")):
                raise
            cut = number
            continue
        if values is not None:
            rows.append(values)
    if len(rows) < 2:
        raise RunDirError(f"{path}: fewer than two rows, nothing to draw")
    columns = {c: [row[j] for row in rows] for j, c in enumerate(COLUMNS)}
    return (columns, cut) if cut_last_row_allowed else columns


def load_events(path):
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        events = []
        for line, row in enumerate(csv.DictReader(f), start=2):
            try:
                row["time"] = float(row["time"])
                for key in ["x", "y", "z", "yaw_deg", "pitch_deg", "duration"]:
                    row[key] = float(row[key]) if row.get(key) not in (None, "") else None
            except (KeyError, ValueError):
                raise RunDirError(f"{path}:{line}: malformed event row")
            events.append(row)
        return events


def load_summary(path):
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise RunDirError(f"{path}: malformed JSON ({e})")


def outcome_text(summary):
    """How the run ended, as barsim run prints it: summary.json's status word, then its reason when
    there is one ("failed: the plant (4290@host) is gone: ...")."""
    reason = summary.get("reason")
    return f"{summary['status']}: {reason}" if reason else summary["status"]


def load_scenario(path):
    """scenario.toml as a dictionary."""
    if not path.is_file():
        raise RunDirError(f"{path}: missing (expected the scenario.toml that barsim sim and run copy into the "
                          "run directory: the cable lengths and attachments come from it)")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as e:
        raise RunDirError(f"{path}: malformed TOML ({e})")
