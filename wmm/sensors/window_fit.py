"""A least-squares quadratic over a window sliding along a sorted buffer: :class:`WindowFit`.

The believed seam (:class:`~wmm.sensors.SeamTracker`) fits, every control period, a
quadratic in (u_i - u) to the buffer's points within a window around u, two columns at
once (the horizontal and the vertical deviation). From one period to the next the
window slides by about one reading: refitting its few tens of points in Python costs
tens of microseconds, while keeping the fit's power sums and adding the points that
enter and removing those that leave costs a few.

The sums are taken in x = (u_i - o) / scale about an origin o near the window, so
they are of order one and their round-off stays at a few ulps; the origin moves to
u (and the sums are taken afresh) whenever u is more than ``scale`` from it, and
every :data:`REFRESH` updates, which bounds the round-off that adding and removing
accumulates. The fit is the same least-squares problem as one made from scratch
(solved by cofactors of the normal matrix), so it agrees with it to round-off.
:meth:`WindowFit.line` is the straight line of the second column from the same sums
(the tracker's outlier gate, every reading).
"""

from __future__ import annotations

#: Updates after which the sums are taken afresh.
REFRESH = 64


class WindowFit:
    """Power sums of the points ``[lo, hi)`` of a buffer, and their quadratic fit.

    Args:
        scale: the length [m] the abscissae are scaled by (the window's half-width).
    """

    def __init__(self, scale: float) -> None:
        self.scale = scale
        self._inv = 1.0 / scale
        self.clear()

    def clear(self) -> None:
        """Forget the window."""
        self.lo = self.hi = 0
        self._origin = 0.0
        self._updates = 0
        self._sums = [0.0] * 10  # s1..s4, a0..a2, b0..b2 (s0 = hi - lo)

    def fit(
        self, us: list[float], a: list[float], b: list[float], lo: int, hi: int, u: float
    ) -> tuple[tuple[float, float, float], tuple[float, float, float]] | None:
        """The quadratic fit of points [lo, hi) at u: (a, da/du, d2a/du2), (b, ...); None if singular.

        Args:
            us: the buffer's abscissae [m], sorted.
            a: its first column [m].
            b: its second column [m].
            lo: first point of the window.
            hi: one past its last point (hi - lo >= 3).
            u: where the fit is evaluated [m].
        """
        self._move(us, a, b, lo, hi, u)
        s1, s2, s3, s4, ta0, ta1, ta2, tb0, tb1, tb2 = self._sums
        s0 = float(hi - lo)
        c00, c01, c02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
        c11, c12, c22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
        det = s0 * c00 + s1 * c01 + s2 * c02
        if abs(det) <= 1e-12 * s0 * s2 * s4:
            return None
        inv, x = self._inv, (u - self._origin) * self._inv
        inv2 = inv * inv
        # the coefficients k0 + k1 x + k2 x^2 of each column, then its value and derivatives at u
        k0, k1, k2 = (
            (c00 * ta0 + c01 * ta1 + c02 * ta2) / det,
            (c01 * ta0 + c11 * ta1 + c12 * ta2) / det,
            (c02 * ta0 + c12 * ta1 + c22 * ta2) / det,
        )
        across = (k0 + (k1 + k2 * x) * x, (k1 + 2.0 * k2 * x) * inv, 2.0 * k2 * inv2)
        k0, k1, k2 = (
            (c00 * tb0 + c01 * tb1 + c02 * tb2) / det,
            (c01 * tb0 + c11 * tb1 + c12 * tb2) / det,
            (c02 * tb0 + c12 * tb1 + c22 * tb2) / det,
        )
        return across, (k0 + (k1 + k2 * x) * x, (k1 + 2.0 * k2 * x) * inv, 2.0 * k2 * inv2)

    def line(
        self, us: list[float], a: list[float], b: list[float], lo: int, hi: int, u: float
    ) -> float | None:
        """The value at u of the least-squares line through the points [lo, hi) of the second column.

        None when the points are too close together for the sums' line to be trusted to
        round-off (the normal matrix's determinant below 1e-6 of its diagonal's product).

        Args:
            us: the buffer's abscissae [m], sorted.
            a: its first column [m] (its sums are kept, not used).
            b: its second column [m].
            lo: first point of the window.
            hi: one past its last point (hi - lo >= 2).
            u: where the line is evaluated [m].
        """
        self._move(us, a, b, lo, hi, u)
        sums = self._sums
        s1, s2, t0, t1 = sums[0], sums[1], sums[7], sums[8]
        s0 = float(hi - lo)
        det = s0 * s2 - s1 * s1
        if det <= 1e-6 * s0 * s2:
            return None
        x = (u - self._origin) * self._inv
        return ((s2 * t0 - s1 * t1) + (s0 * t1 - s1 * t0) * x) / det

    def _move(self, us: list[float], a: list[float], b: list[float], lo: int, hi: int, u: float) -> None:
        """Bring the sums to the points [lo, hi): slide them, or take them afresh about u.

        A point entering adds its terms x^k, a x^k, b x^k to the sums, one leaving
        subtracts them (the same floats as adding their negatives).
        """
        fresh = (
            hi <= self.lo or lo >= self.hi or abs(u - self._origin) > self.scale or self._updates >= REFRESH
        )
        if fresh:
            self._origin, self._updates = u, 0
            self._sums = [0.0] * 10
            self.lo = self.hi = lo
        origin, inv = self._origin, self._inv
        s1, s2, s3, s4, a0, a1, a2, b0, b1, b2 = self._sums
        for k in range(self.hi, hi):  # entering ahead
            x, p, q = (us[k] - origin) * inv, a[k], b[k]
            x2 = x * x
            s1, s2, s3, s4 = s1 + x, s2 + x2, s3 + x2 * x, s4 + x2 * x2
            a0, a1, a2, b0, b1, b2 = a0 + p, a1 + p * x, a2 + p * x2, b0 + q, b1 + q * x, b2 + q * x2
        for k in range(self.hi - 1, hi - 1, -1):  # leaving ahead (the window went back)
            x, p, q = (us[k] - origin) * inv, a[k], b[k]
            x2 = x * x
            s1, s2, s3, s4 = s1 - x, s2 - x2, s3 - x2 * x, s4 - x2 * x2
            a0, a1, a2, b0, b1, b2 = a0 - p, a1 - p * x, a2 - p * x2, b0 - q, b1 - q * x, b2 - q * x2
        for k in range(self.lo, lo):  # leaving behind
            x, p, q = (us[k] - origin) * inv, a[k], b[k]
            x2 = x * x
            s1, s2, s3, s4 = s1 - x, s2 - x2, s3 - x2 * x, s4 - x2 * x2
            a0, a1, a2, b0, b1, b2 = a0 - p, a1 - p * x, a2 - p * x2, b0 - q, b1 - q * x, b2 - q * x2
        for k in range(self.lo - 1, lo - 1, -1):  # entering behind
            x, p, q = (us[k] - origin) * inv, a[k], b[k]
            x2 = x * x
            s1, s2, s3, s4 = s1 + x, s2 + x2, s3 + x2 * x, s4 + x2 * x2
            a0, a1, a2, b0, b1, b2 = a0 + p, a1 + p * x, a2 + p * x2, b0 + q, b1 + q * x, b2 + q * x2
        self._sums = [s1, s2, s3, s4, a0, a1, a2, b0, b1, b2]
        self.lo, self.hi = lo, hi
        self._updates += 1
