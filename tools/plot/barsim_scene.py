"""The 3D scene of a barsim run, drawn on a 2D matplotlib axes through a fixed orthographic camera.

Shared by barsim-animate (a video of a run directory) and barsim-watch (a live window).
What is drawn, for a trajectory row (docs/runtime.md lists the columns):
  - the bar between its attachment points a_i = p + d_i n (paper, Fig. 2: the cables hold the bar at
    d_i along its direction n from its centre of mass p), and the centre p;
  - the cables, from a_i to vehicle i at p_i: a straight line while taut, a catenary of the cable's length l_i
    while slack (barsim_sag.py; the row's taut_i column, taut in a run directory without it);
  - the vehicles, as a cross of arms in the plane normal to their thrust, and their thrust vectors
    (the thrust columns of the row, scaled by one fixed factor, labelled in N);
  - the setpoint in force as a ghost of the bar: p* + d_i n*, n* = (cos th cos psi, cos th sin psi, sin th)
    (companion, the desired attitude from yaw psi* and pitch th*);
  - each disturbance pulse, as an arrow on its body while it acts, [time, time + duration);
  - the floor (z = 0) and the trace of the bar's centre.
The geometry (d_i, l_i, the timeline) comes from the run directory's scenario.toml.
"""
import math
from collections import namedtuple

import numpy as np
from matplotlib.patches import FancyArrowPatch

from barsim_rundir import COLUMNS, RunDirError
from barsim_sag import cable_curve

# Camera directions: azimuth and elevation [deg] of the eye, as matplotlib's 3D axes name them.
VIEWS = {"iso": (-60.0, 28.0), "top": (-90.0, 90.0), "side": (-90.0, 0.0)}
COLORS = {"bar": "#202020", "ghost": "#8c8c8c", "trace": "#2ca02c", "floor": "#d9d9d9",
          1: "#1f5fbf", 2: "#e8590c", "disturbance": "#d62728"}
VEHICLE_NAMES = {1: "vehicle 1", 2: "vehicle 2"}
ARM = 0.22  # m: the drawn half-span of a vehicle
DISTURBANCE_ARROW = 0.6  # m: the drawn length of a disturbance arrow, whatever its force

# A setpoint of the timeline: from time [s], p* [m], n* (unit), its label.
Setpoint = namedtuple("Setpoint", "time position direction label")
# A disturbance pulse: over [time, time + duration) [s], on target ("bar", "vehicle1", "vehicle2"), force [N]
# (world frame) at bar_offset [m] along n when on the bar, its label.
Pulse = namedtuple("Pulse", "time duration target force bar_offset label")


def unit_direction(yaw, pitch):
    """n* of a setpoint's yaw and pitch [rad]."""
    return np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), math.sin(pitch)])


class Geometry:
    """What the drawing needs of the scenario: attachments d_i and cable lengths l_i, the timeline."""

    def __init__(self, scenario, path="scenario.toml"):
        try:
            vehicles = {int(v["id"]): v for v in scenario["world"]["vehicle"]}
            self.attachment = self._attachments(scenario["world"].get("bar", {}), vehicles)
            self.cable_length = {i: float(vehicles[i]["cable_length"]) for i in (1, 2)}
        except (KeyError, TypeError, ValueError) as e:
            raise RunDirError(f"{path}: world.vehicle: expected vehicles 1 and 2 with cable_length, and attachment "
                              f"or [world.bar] length "
                              f"({e!r} is missing or wrong)")
        self.name = scenario.get("scenario", {}).get("name", "")
        self.duration = float(scenario.get("simulation", {}).get("duration", 0.0))
        timeline = scenario.get("timeline", {})
        try:
            self.setpoints = self._setpoints(timeline.get("setpoint", []))
            self.disturbances = [Pulse(float(e["time"]), float(e["duration"]), e["target"],
                                       np.array(e["force"], dtype=float), float(e.get("bar_offset", 0.0)),
                                       e.get("label", "")) for e in timeline.get("disturbance", [])]
        except (KeyError, TypeError, ValueError) as e:
            raise RunDirError(f"{path}: timeline: expected setpoints with time and position, disturbances with time, "
                              f"duration, target and force ({e!r} is missing or wrong)")

    @staticmethod
    def _attachments(bar, vehicles):
        """d_i [m]: as given, else at the tips of a bar of length L, d_1 = +L/2 and d_2 = -L/2 (docs/scenario.md)."""
        tips = {1: float(bar["length"]) / 2, 2: -float(bar["length"]) / 2} if "length" in bar else {}
        return {i: float(vehicles[i]["attachment"]) if "attachment" in vehicles[i] else tips[i] for i in (1, 2)}

    @staticmethod
    def _setpoints(entries):
        """(time, p*, n*, label), sorted by time (stable: equal times keep their file order); without any,
        the scenario's default: the origin, yaw and pitch 0 (docs/scenario.md). An entry with offset,
        yaw_offset_deg or pitch_offset_deg is relative to the setpoint before it and keeps what it does not give."""
        out = []
        position, yaw, pitch = np.zeros(3), 0.0, 0.0  # [m], [deg]: the setpoint before
        for e in sorted(entries, key=lambda e: float(e["time"])):
            relative = any(key in e for key in ("offset", "yaw_offset_deg", "pitch_offset_deg"))
            position = (position + np.array(e.get("offset", [0, 0, 0]), dtype=float) if "position" not in e and relative
                        else np.array(e["position"], dtype=float))
            yaw = e["yaw_deg"] if "yaw_deg" in e else yaw + e.get("yaw_offset_deg", 0.0) if relative else 0.0
            pitch = e["pitch_deg"] if "pitch_deg" in e else pitch + e.get("pitch_offset_deg", 0.0) if relative else 0.0
            out.append(Setpoint(float(e["time"]), position, unit_direction(math.radians(yaw), math.radians(pitch)),
                                e.get("label", "")))
        return out or [Setpoint(0.0, np.zeros(3), unit_direction(0, 0), "")]

    def setpoint_at(self, t):
        """The setpoint in force at time t, and its number (1, 2, ...)."""
        k = 0
        while k + 1 < len(self.setpoints) and self.setpoints[k + 1].time <= t + 1e-9:
            k += 1
        return k + 1, self.setpoints[k]

    def targets(self, t):
        """p* of the setpoint in force at each of the times t (an array), as (N x 3)."""
        starts = np.array([s.time for s in self.setpoints])
        index = np.maximum(np.searchsorted(starts, np.asarray(t) + 1e-9, side="right") - 1, 0)
        return np.array([s.position for s in self.setpoints])[index]

    def acting(self, t):
        return [d for d in self.disturbances if d.time <= t + 1e-9 < d.time + d.duration]


class Trajectory:
    """The rows of trajectory.csv as arrays: t (N), p, n, p1, p2, thrust1, thrust2 (N x 3), T1, T2, taut1,
    taut2 (N), views of one table of N rows by COLUMNS' columns (so a growing table costs no copy)."""

    def __init__(self, table):
        def columns(name, count=1):
            j = COLUMNS.index(name)
            return table[:, j] if count == 1 else table[:, j:j + count]  # x, y, z are adjacent in COLUMNS

        self.t = columns("t")
        self.p, self.n = columns("p_x", 3), columns("n_x", 3)
        self.vehicle = {1: columns("p1_x", 3), 2: columns("p2_x", 3)}
        self.thrust = {1: columns("thrust1_x", 3), 2: columns("thrust2_x", 3)}
        self.tension = {1: columns("T1"), 2: columns("T2")}
        self.taut = {1: columns("taut1"), 2: columns("taut2")}  # 1 taut, 0 slack

    @classmethod
    def of_columns(cls, columns):
        """From load_trajectory's columns."""
        return cls(np.column_stack([np.asarray(columns[c], dtype=float) for c in COLUMNS]))

    def __len__(self):
        return len(self.t)

    def attachment(self, geometry, i, rows=slice(None)):
        """a_i = p + d_i n at the given rows."""
        return self.p[rows] + geometry.attachment[i] * self.n[rows]

    def row_at(self, t):
        """The last row at or before time t."""
        return max(0, int(np.searchsorted(self.t, t + 1e-9, side="right")) - 1)


class Camera:
    """An orthographic camera: screen coordinates (u, v) [m] of world points, u to the right, v up."""

    def __init__(self, view):
        azimuth, elevation = (math.radians(a) for a in VIEWS[view])
        self.view = view
        eye = np.array([math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth),
                        math.sin(elevation)])
        right = np.array([-math.sin(azimuth), math.cos(azimuth), 0.0])
        self.basis = np.vstack([right, np.cross(eye, right)])  # 2 x 3

    def project(self, points_W):
        """(N x 3) world points -> (N x 2) screen points; one point (3,) -> (2,)."""
        return np.asarray(points_W, dtype=float) @ self.basis.T


def thrust_scale(trajectory):
    """m/N: a round factor (1 m = 1, 2, 5, 10, 20, ... N) that draws the largest thrust of the first row
    at most 0.6 m long."""
    largest = max(float(np.linalg.norm(trajectory.thrust[i][0])) for i in (1, 2))
    decade = 10.0 ** math.floor(math.log10(max(largest / 0.6, 1.0)))
    newtons_per_metre = next(m * decade for m in (1, 2, 5, 10) if m * decade * 0.6 >= largest)
    return 1.0 / newtons_per_metre


def thinned(points, most=2000):
    """At most about `most` of the points, evenly spaced, and the last one: a curve to draw (a 1 kHz run
    has 130,000 rows, more than any window has pixels)."""
    stride = -(-len(points) // most)
    return points if stride <= 1 else np.vstack([points[::stride], points[-1:]])


def vehicle_arms(p_W, thrust_W):
    """The two arms of a vehicle through p_W, normal to its thrust, as a polyline with a gap (NaN row)."""
    b3 = thrust_W / (np.linalg.norm(thrust_W) or 1.0)
    side = np.cross(b3, [1.0, 0.0, 0.0])
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(b3, [0.0, 1.0, 0.0])
    a1 = side / np.linalg.norm(side)
    a2 = np.cross(b3, a1)
    gap = np.full(3, np.nan)
    return np.vstack([p_W - ARM * a1, p_W + ARM * a1, gap, p_W - ARM * a2, p_W + ARM * a2])


class Scene:
    """The artists of the scene on one axes, created once; show(k) moves them to row k."""

    def __init__(self, ax, geometry, trajectory, camera, bounds_W):
        self.ax, self.geometry, self.trajectory, self.camera = ax, geometry, trajectory, camera
        self.scale = thrust_scale(trajectory)
        self.set_trajectory(trajectory)
        self.frame(bounds_W)
        self._floor(bounds_W)
        self.trace, = ax.plot([], [], color=COLORS["trace"], linewidth=1.0, alpha=0.8, zorder=2)
        self.ghost, = ax.plot([], [], color=COLORS["ghost"], linestyle="--", linewidth=3, alpha=0.7, zorder=3,
                              marker="o", markevery=[1], markersize=5)
        self.cables = {i: ax.plot([], [], color=COLORS[i], linewidth=1.2, zorder=4)[0] for i in (1, 2)}
        self.bar, = ax.plot([], [], color=COLORS["bar"], linewidth=5, solid_capstyle="round", zorder=5)
        self.centre, = ax.plot([], [], "o", color="white", markeredgecolor=COLORS["bar"], markersize=6, zorder=6)
        self.ends = {i: ax.plot([], [], "o", color=COLORS[i], markersize=5, zorder=6)[0] for i in (1, 2)}
        self.arms = {i: ax.plot([], [], color=COLORS[i], linewidth=3, solid_capstyle="round", zorder=7)[0]
                     for i in (1, 2)}
        self.thrusts = {i: self._arrow(COLORS[i], 8) for i in (1, 2)}
        self.thrust_labels = {i: self._label("", COLORS[i], (4, 2), "left") for i in (1, 2)}
        self.names = {i: self._label(VEHICLE_NAMES[i], COLORS[i], (-10, -14), "right") for i in (1, 2)}
        self.pushes = [self._arrow(COLORS["disturbance"], 10) for _ in geometry.disturbances]
        self.push_labels = [self._label("", COLORS["disturbance"], (0, -14), "center") for _ in geometry.disturbances]
        self.overlay = ax.text(0.01, 0.99, "", transform=ax.transAxes, va="top", ha="left", fontsize=11,
                               family="monospace", zorder=11,
                               bbox=dict(facecolor="white", alpha=0.8, edgecolor="0.8"))
        self.note = ""
        ax.text(0.99, 0.01, f"{geometry.name}  view: {camera.view}  thrust arrows: 1 m = {1 / self.scale:g} N",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=8, color="0.4")
        self._legend()

    def _legend(self):
        keys = [([], [], dict(color=COLORS["bar"], linewidth=5), "bar"),
                ([], [], dict(color=COLORS["ghost"], linestyle="--", linewidth=3), "setpoint"),
                ([], [], dict(color=COLORS["trace"]), "trace of the centre"),
                ([], [], dict(color=COLORS["disturbance"], linewidth=2), "disturbance")]
        handles = [self.ax.plot(x, y, **style, label=name)[0] for x, y, style, name in keys]
        self.ax.legend(handles=handles, loc="lower left", fontsize=8, frameon=False)

    def set_trajectory(self, trajectory):
        """The rows to draw from (barsim watch gives a longer trajectory as the run goes on)."""
        self.trajectory = trajectory

    def _label(self, text, color, offset_points, ha):
        return self.ax.annotate(text, xy=(0, 0), xytext=offset_points, textcoords="offset points", color=color,
                                fontsize=9, zorder=9, ha=ha, va="bottom")

    def _arrow(self, color, zorder):
        """An arrow patch (not an annotation: one without text costs a text layout per frame)."""
        arrow = FancyArrowPatch((0, 0), (0, 0), arrowstyle="-|>", color=color, linewidth=2, mutation_scale=14,
                                shrinkA=0, shrinkB=0, zorder=zorder)
        self.ax.add_patch(arrow)
        return arrow

    def frame(self, bounds_W):
        """Fits the view to the projection of the world box bounds_W = (low, high), one metre the same
        number of pixels across and up (the wider side of the box fills the axes)."""
        low, high = bounds_W
        corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])
        uv = self.camera.project(corners)
        centre, extent = (uv.min(axis=0) + uv.max(axis=0)) / 2, uv.max(axis=0) - uv.min(axis=0)
        box = self.ax.get_position()
        width, height = self.ax.figure.get_size_inches() * [box.width, box.height]
        metres_per_inch = max(extent[0] / width, extent[1] / height)
        half = 1.04 * metres_per_inch * np.array([width, height]) / 2  # and a 4 % border
        self.ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
        self.ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
        self.ax.set_axis_off()

    def _floor(self, bounds_W):
        """A grid on z = 0 over the bounds' x-y extent: its edges, and lines every 0.5 m."""
        low, high = bounds_W

        def lines(a, b):
            return np.unique(np.concatenate([[a, b], np.arange(math.ceil(a * 2) / 2, b, 0.5)]))

        xs, ys = lines(low[0], high[0]), lines(low[1], high[1])
        for x in xs:
            uv = self.camera.project([[x, ys[0], 0.0], [x, ys[-1], 0.0]])
            self.ax.plot(uv[:, 0], uv[:, 1], color=COLORS["floor"], linewidth=0.8, zorder=1)
        for y in ys:
            uv = self.camera.project([[xs[0], y, 0.0], [xs[-1], y, 0.0]])
            self.ax.plot(uv[:, 0], uv[:, 1], color=COLORS["floor"], linewidth=0.8, zorder=1)

    def moving_artists(self):
        return ([self.trace, self.ghost, *self.cables.values(), self.bar, self.centre, *self.ends.values(),
                 *self.arms.values(), *self.thrusts.values(), *self.thrust_labels.values(), *self.names.values(),
                 *self.pushes, *self.push_labels, self.overlay])

    def show(self, k, first=0):
        """Moves every artist to row k; the trace runs from row first."""
        tr, g, cam = self.trajectory, self.geometry, self.camera
        t, p, n = tr.t[k], tr.p[k], tr.n[k]
        ends = {i: p + g.attachment[i] * n for i in (1, 2)}
        self.bar.set_data(*cam.project([ends[1], ends[2]]).T)
        self.centre.set_data(*cam.project([p]).T)
        self.trace.set_data(*cam.project(thinned(tr.p[first:k + 1])).T)
        for i in (1, 2):
            vehicle, thrust = tr.vehicle[i][k], tr.thrust[i][k]
            self.ends[i].set_data(*cam.project([ends[i]]).T)
            taut = bool(tr.taut[i][k] >= 0.5)
            self.cables[i].set_data(*cam.project(cable_curve(ends[i], vehicle, g.cable_length[i], taut)).T)
            self.arms[i].set_data(*cam.project(vehicle_arms(vehicle, thrust)).T)
            tip = vehicle + self.scale * thrust
            self._aim(self.thrusts[i], cam.project(vehicle), cam.project(tip))
            self.thrust_labels[i].xy = tuple(cam.project(tip))
            self.thrust_labels[i].set_text(f"{np.linalg.norm(thrust):.1f} N")
            self.names[i].xy = tuple(cam.project(vehicle))
        number, target = g.setpoint_at(t)
        p_star, n_star = target.position, target.direction
        ghost = [p_star + g.attachment[1] * n_star, p_star, p_star + g.attachment[2] * n_star]
        self.ghost.set_data(*cam.project(ghost).T)
        self._show_pushes(t, p, n, k)
        acting = "".join(f"\n{d.label or 'disturbance'}: {np.linalg.norm(d.force):g} N for {d.duration:g} s"
                         for d in g.acting(t))
        label = f": {target.label}" if target.label else ""
        tensions = "   ".join(f"T{i} = {tr.tension[i][k]:6.2f} N{'' if tr.taut[i][k] >= 0.5 else ' (slack)'}"
                               for i in (1, 2))
        self.overlay.set_text(f"t = {t:7.2f} s   phase {number}{label}\n{tensions}{acting}{self.note}")

    def _show_pushes(self, t, p, n, k):
        for arrow, text, pulse in zip(self.pushes, self.push_labels, self.geometry.disturbances):
            on = bool(pulse.time <= t + 1e-9 < pulse.time + pulse.duration)
            arrow.set_visible(on)
            text.set_visible(on)
            if not on:
                continue
            on_vehicle = pulse.target.startswith("vehicle")
            body = self.trajectory.vehicle[int(pulse.target[-1])][k] if on_vehicle else p + pulse.bar_offset * n
            tail = body - DISTURBANCE_ARROW * pulse.force / (np.linalg.norm(pulse.force) or 1.0)
            self._aim(arrow, self.camera.project(tail), self.camera.project(body))
            text.xy = tuple(self.camera.project(tail))
            text.set_text(f"{np.linalg.norm(pulse.force):g} N")

    @staticmethod
    def _aim(arrow, tail_uv, tip_uv):
        """An arrow from tail to tip (screen coordinates), which it keeps as ends (tail, tip)."""
        arrow.ends = (tuple(tail_uv), tuple(tip_uv))
        arrow.set_positions(*arrow.ends)


def bounds(geometry, trajectory, rows, margin=0.3):
    """The world box [low, high] holding, over the given rows, the bar, the vehicles, their thrust arrows,
    the slack cables, the ghosts of the setpoints in force and the floor under them."""
    scale = thrust_scale(trajectory)
    points = [trajectory.p[rows], *(trajectory.attachment(geometry, i, rows) for i in (1, 2))]
    for i in (1, 2):
        points += [trajectory.vehicle[i][rows], trajectory.vehicle[i][rows] + scale * trajectory.thrust[i][rows]]
        points.append(slack_lowest(trajectory.attachment(geometry, i, rows), trajectory.vehicle[i][rows],
                                   geometry.cable_length[i], trajectory.taut[i][rows] < 0.5))
    t = trajectory.t[rows]
    ends = [s.time for s in geometry.setpoints[1:]] + [math.inf]
    for s, end in zip(geometry.setpoints, ends):
        if s.time <= t[-1] + 1e-9 and end > t[0] + 1e-9:  # in force at some row
            points.append(np.array([s.position + geometry.attachment[i] * s.direction for i in (1, 2)]))
    stacked = np.vstack(points)
    low, high = stacked.min(axis=0) - margin, stacked.max(axis=0) + margin
    low[2] = min(low[2], 0.0)
    return low, high


def slack_lowest(a_W, b_W, length, slack):
    """(M x 3): for each of the rows where slack, a point at a's x, y no higher than a slack cable from a to b
    hangs: (l - |v|) / 2 below the lower end, v the height of b over a (between them the cable is l long)."""
    a_W, b_W = a_W[slack], b_W[slack]
    v = b_W[:, 2] - a_W[:, 2]
    depth = np.maximum(length - np.abs(v), 0.0) / 2
    return np.column_stack([a_W[:, :2], np.minimum(a_W[:, 2], b_W[:, 2]) - depth])
