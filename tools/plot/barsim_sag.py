"""The shape of a slack cable, as barsim-animate and barsim-watch draw it: a catenary of the cable's length.

A slack cable of length l between its attachment point a and its vehicle at b, chord c = |b - a| < l,
hangs in the vertical plane through a and b as the catenary (a uniform chain under gravity)
    z(x) = k cosh((x - x0) / k) + z0,
x the horizontal distance from a along the plane, through a and b, of arc length l. With h the horizontal
and v the vertical distance from a to b, its parameter k solves (e.g. Wikipedia, "Catenary", determining
the parameters from the ends and the length)
    sqrt(l^2 - v^2) = 2 k sinh(h / (2 k)),
that is sinh(xi) / xi = sqrt(l^2 - v^2) / h for xi = h / (2 k), found here by bisection in a bounded number
of steps; its vertex is at x0 = h / 2 - k atanh(v / l). The points are spaced evenly in arc length s from
the vertex: x = x0 + k asinh(s / k), z - z0 = sqrt(k^2 + s^2). A cable straight above or below its
attachment (h = 0) hangs as the limit of the catenary: down from both ends to a point (l - |v|) / 2 below
the lower one. A taut cable, or one whose chord reaches its length, is the straight line from a to b.
"""
import math

import numpy as np

POINTS = 24  # along a slack cable: enough for a smooth curve at any window size, cheap at 25 frames/s
BISECTIONS = 60  # halvings of xi's bracket: to the last bits of a double
STRAIGHT = 1e-9  # a chord within this fraction of the length, or a horizontal distance below it, is a limit case


def cable_curve(a_W, b_W, length, taut=False, points=POINTS):
    """(N x 3) points [m] of the cable from a_W to b_W (world frame, z up) of the given length [m]: the
    straight line (two points) when taut or when |b - a| >= length, else the catenary of that length."""
    a_W, b_W = np.asarray(a_W, dtype=float), np.asarray(b_W, dtype=float)
    chord = b_W - a_W
    if taut or float(np.linalg.norm(chord)) >= length * (1.0 - STRAIGHT):
        return np.vstack([a_W, b_W])
    h, v = math.hypot(chord[0], chord[1]), float(chord[2])
    if h <= length * STRAIGHT:
        return _hanging_down(a_W, b_W, length, v)
    along = np.array([chord[0] / h, chord[1] / h, 0.0])  # the horizontal direction from a to b
    x, z = _catenary(h, v, length, points)
    curve = a_W + np.outer(x, along) + np.outer(z, [0.0, 0.0, 1.0])
    curve[0], curve[-1] = a_W, b_W  # exact ends, not ends up to rounding
    return curve


def _hanging_down(a_W, b_W, length, v):
    """The limit h = 0: from a straight down, and up again to b, l long."""
    bottom = (a_W + b_W) / 2
    bottom[2] = min(a_W[2], b_W[2]) - (length - abs(v)) / 2
    return np.vstack([a_W, bottom, b_W])


def _catenary(h, v, length, points):
    """x, z [m] (from a) of `points` points evenly spaced in arc length along the catenary from (0, 0) to
    (h, v) of the given length (0 < h, sqrt(h^2 + v^2) < length)."""
    xi = _solve_xi(math.sqrt(length * length - v * v) / h)
    k = h / (2.0 * xi)
    x0 = h / 2.0 - k * math.atanh(v / length)
    s_a = -k * math.sinh(x0 / k)  # arc length from the vertex to a (negative: a left of the vertex)
    s = s_a + np.linspace(0.0, length, points)
    x = x0 + k * np.arcsinh(s / k)
    # sqrt(k^2 + s^2) - sqrt(k^2 + s_a^2), written without the difference of two large numbers (large k)
    z = (s - s_a) * (s + s_a) / (np.sqrt(k * k + s * s) + math.sqrt(k * k + s_a * s_a))
    return x, z


def _solve_xi(ratio):
    """xi > 0 with sinh(xi) / xi = ratio (> 1), by bisection: a bracket doubled up to it, then halved."""
    def excess(xi):
        return math.sinh(xi) / xi - ratio

    low, high = 0.0, 1.0
    while excess(high) < 0.0:  # ratio <= 1 / STRAIGHT bounds xi below 30: at most 5 doublings
        low, high = high, 2.0 * high
    for _ in range(BISECTIONS):
        middle = (low + high) / 2.0
        if middle == low or middle == high:
            break
        low, high = (middle, high) if excess(middle) < 0.0 else (low, middle)
    return (low + high) / 2.0
