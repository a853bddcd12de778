"""The floor under the platform as a cubic B-spline over a window of knots that slides with the travel.

The floor height is ``f(x) = sum_j h_j B((x - x_j) / spacing)`` over knots
``x_j = first + j * spacing``, with ``B`` the uniform cubic B-spline (support
four knot intervals, C2). A point ``x`` in the interval ``[x_i, x_i+1)`` at
``t = (x - x_i) / spacing`` draws on the four knots ``i - 1 .. i + 2`` with the
weights of :func:`basis` (and their derivatives over x). The window keeps
``count`` knots, enough to cover the axle at s and the caster's contact c behind
it, with a margin for the sensors' delays and short reversals.

The knots are the floor's unknowns in :class:`~wmm.estimation.observer.TerrainObserver`:
a linear reading of the floor (a height, a chord, a curvature) is one row of
weights over them, built by :meth:`KnotWindow.row`.
"""

from __future__ import annotations

import math

import numpy as np

from wmm.exceptions import ParameterError, check_positive
from wmm.terrain.profile import FloatArray

#: The weights of the four knots ``i - 1 .. i + 2`` of a point in interval i.
Weights = tuple[float, float, float, float]


def basis(t: float, order: int) -> Weights:
    """Weights of the knots ``i - 1 .. i + 2`` at ``t`` in [0, 1) of interval i, per unit spacing.

    Args:
        t: position within the interval, 0 at knot i, 1 at knot i + 1.
        order: 0 (height), 1 (slope) or 2 (curvature): divide by ``spacing**order``.
    """
    u = 1.0 - t
    if order == 0:
        t2 = t * t
        t3 = t2 * t
        return (
            u * u * u / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        )
    if order == 1:
        t2 = t * t
        return (-0.5 * u * u, 1.5 * t2 - 2.0 * t, -1.5 * t2 + t + 0.5, 0.5 * t2)
    if order == 2:
        return (u, 3.0 * t - 2.0, 1.0 - 3.0 * t, t)
    raise ParameterError("order", order, "0, 1 or 2")


def bases(t: float) -> tuple[Weights, Weights, Weights]:
    """The weights of :func:`basis` of orders 0, 1 and 2 at ``t`` at once (the same arithmetic)."""
    u = 1.0 - t
    t2 = t * t
    t3 = t2 * t
    return (
        (
            u * u * u / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ),
        (-0.5 * u * u, 1.5 * t2 - 2.0 * t, -1.5 * t2 + t + 0.5, 0.5 * t2),
        (u, 3.0 * t - 2.0, 1.0 - 3.0 * t, t),
    )


class KnotWindow:
    """The positions of a sliding window of B-spline knots over the travel.

    Args:
        spacing: distance between knots [m], > 0.
        behind: how far behind the axle the window must reach [m], > 0 (the
            caster offset plus a margin).
        ahead_knots: knots kept ahead of the axle's interval (at least 2, the
            spline's support).
    """

    def __init__(self, spacing: float, behind: float, *, ahead_knots: int = 3) -> None:
        self.spacing = check_positive("spacing", spacing)
        self.behind = check_positive("behind", behind)
        if isinstance(ahead_knots, bool) or not isinstance(ahead_knots, int) or ahead_knots < 2:
            raise ParameterError("ahead_knots", ahead_knots, "an integer >= 2")
        self.ahead_knots = ahead_knots
        # two spare knots behind (the back point's i - 1, and one of hysteresis)
        self.count = math.ceil(behind / spacing) + ahead_knots + 3
        self.reset()

    def reset(self) -> None:
        """Centre the window on s = 0: the axle half an interval into its place."""
        self.first = -(self.count - self.ahead_knots - 0.5) * self.spacing  # [m], knot 0

    @property
    def positions(self) -> FloatArray:
        """The knots' positions [m]."""
        return np.asarray(self.first + self.spacing * np.arange(self.count), dtype=np.float64)

    def interval(self, x: float) -> tuple[int, float]:
        """Return (i, t): ``x`` lies at ``t`` in [0, 1) of interval ``i`` (knot i to i + 1)."""
        position = (x - self.first) / self.spacing
        i = math.floor(position)
        return i, position - i

    def covers(self, x: float) -> bool:
        """Whether the knots ``i - 1 .. i + 2`` of the point ``x`` are all in the window."""
        i, _ = self.interval(x)
        return 1 <= i <= self.count - 3

    def shifts_needed(self, s: float) -> int:
        """Knots to slide forward (> 0) or back (< 0) to cover the axle at ``s`` and ``s - behind``."""
        i, _ = self.interval(s)
        forward = i - (self.count - self.ahead_knots)
        if forward > 0:
            return forward
        back, _ = self.interval(s - self.behind)
        return min(0, back - 1)

    def row(self, out: FloatArray, x: float, order: int, scale: float) -> None:
        """Add ``scale`` times the weights of ``d^order f / dx^order`` at ``x`` into ``out``.

        Raises:
            ParameterError: ``x`` not covered by the window.
        """
        i, t = self.interval(x)
        if not 1 <= i <= self.count - 3:
            raise ParameterError("x", x, f"a point within the knot window [{self.first:g}, ...] m")
        weights = basis(t, order)
        factor = scale / self.spacing**order
        out[i - 1] += factor * weights[0]
        out[i] += factor * weights[1]
        out[i + 1] += factor * weights[2]
        out[i + 2] += factor * weights[3]
