"""The believed seam: what the robot knows of the seam from a scanner's readings.

:class:`SeamTracker` keeps a buffer of measured seam points ahead of the torch, each
mapped into the world through the scanner's pose *as the platform believed it at the
exposure* (its odometry), and stored as the drawing's arc length u and the measured
deviation from the drawing there: (u_i, a_i, b_i), a across the seam (left of the
travel), b along U = T x N (up on a level seam), exactly as a
:class:`~wmm.paths.DeviatedSeam` is built. At time t the believed seam around the
reference is the drawing displaced by a local fit of the buffer:

- **seen** (points on both sides of u within ``window``, at least 3): a least-squares
  quadratic in (u_i - u) over [u - window, u + window], giving a, da/du, d2a/du2 (and b);
  with N points of noise sigma each, the estimate's standard deviation is
  sigma sqrt([1, 0, 0] (X^T X)^-1 [1, 0, 0]^T), X the fit's design (about
  sigma sqrt(9 / 4N) for evenly spaced points): :meth:`predicted_std`.
- **coasting** (a gap in the readings longer than ``window``, or u beyond the last
  point): a least-squares quadratic over the points within ``window`` on either side of
  the stretch with no readings (interpolating across it with the curvature both sides
  agree on, so that the reference's heading and turn rate do not jump where coasting
  begins; a line with fewer than 3 points beyond), or a line over the last 2 ``window``
  of points (extrapolating the last estimate's deviation and its rate); the drawing
  itself before any reading.

The believed reference runs at the welding speed along the believed seam's own arc
length: u advances by v dt / |dp/du| at the believed seam, so the believed point keeps
pace with the true one (the true seam is longer than its drawing).

**Outliers** (a tack weld's bead, spatter): a reading whose vertical deviation departs
from the recent believed seam by more than ``gate`` is rejected (not put in the buffer)
and counted (:attr:`SeamTracker.rejected`). The recent believed seam is a line through
the last 16 accepted points (at most 2 ``window`` behind), extrapolated to the reading;
the gate holds while the readings it rejects span at most ``gate_span`` (longer than a
tack weld, 10 to 30 mm) and start within ``window`` of the last accepted point: a
longer run is a real step of the seam, accepted from there on (the fit starts afresh).
The default gate, 0.2 mm, is 4 times the scanner's default noise (the README's
tack-weld run rejects 19 readings and no sine reading); a tack's bead
stands 1 to 3 mm. Its rejected stretch is coasted as a gap is.

The tracker also measures how long the scanner has been blind: the drawing's arc length
from the last seam point seen to the scan line's centre at the latest reading that saw
nothing. Beyond ``lost_limit`` the seam is lost (:meth:`check` raises :class:`SeamLost`).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass

import numpy as np

from wmm.exceptions import SeamLost, check_positive
from wmm.paths.displaced_point import ReferenceParts, displaced_parts, reference_from_parts
from wmm.paths.reference import SeamReference
from wmm.paths.sampled import SampledSeam
from wmm.paths.seam import FloatArray, Seam
from wmm.sensors.laser_scanner import LaserReading
from wmm.sensors.window_fit import WindowFit

#: Default half-width of the fit's window [m of drawing].
DEFAULT_WINDOW = 0.01
#: Default blind distance after which the seam is lost [m of drawing]: twice a 50 mm gap.
DEFAULT_LOST_LIMIT = 0.1
#: Default outlier gate on the vertical residual [m]: 4 x the scanner's default noise.
DEFAULT_GATE = 0.2e-3
#: Longest run of rejected readings the gate keeps rejecting [m of drawing]: beyond a tack's 30 mm.
DEFAULT_GATE_SPAN = 0.04
_GATE_POINTS = 16  # accepted points the gate's line goes through
#: Residuals nearer the gate than this [m] are taken again from the line fitted afresh:
#: far above the round-off of the sliding sums' line (1e-10 m at worst), far below the noise.
_GATE_MARGIN = 1e-8
#: A believed deviation at a point: its value [m], first [-] and second [1/m] derivatives by u.
Deviation = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class ScanPose:
    """Where the platform believes the scan line is at an exposure.

    Attributes:
        centre: the line's centre (3,) [m], world frame (the odometry's).
        heading: the platform's heading [rad]: the line runs along (-sin, cos, 0).
    """

    centre: tuple[float, float, float]
    heading: float


class SeamTracker:
    """The believed seam, built from scanner readings over the drawing ``drawing``.

    Args:
        drawing: the nominal seam the readings are referred to.
        window: half-width of the local fit [m of drawing], > 0.
        lost_limit: blind distance beyond which the seam is lost [m of drawing], > 0.
        gate: outlier gate on the vertical residual [m], > 0, or None to take every reading.
        gate_span: longest run of readings the gate rejects [m of drawing], > 0.
    """

    def __init__(
        self,
        drawing: Seam,
        *,
        window: float = DEFAULT_WINDOW,
        lost_limit: float = DEFAULT_LOST_LIMIT,
        gate: float | None = DEFAULT_GATE,
        gate_span: float = DEFAULT_GATE_SPAN,
    ) -> None:
        self.drawing = drawing
        self.window = check_positive("window", window)
        self.lost_limit = check_positive("lost_limit", lost_limit)
        self.gate = None if gate is None else check_positive("gate", gate)
        self.gate_span = check_positive("gate_span", gate_span)
        self._table = SampledSeam(drawing)
        self.reset()

    def reset(self) -> None:
        """Forget every reading; restart the believed reference at the drawing's start."""
        # the buffer, as plain floats (the per-period fits and gate run over a few of them)
        self._us: list[float] = []  # drawing arc lengths u_i [m], increasing
        self._a: list[float] = []  # deviations across a_i [m]
        self._b: list[float] = []  # and along U, b_i [m]
        self._n = 0
        self._window = WindowFit(self.window)
        self._gate_window = WindowFit(2.0 * self.window)  # the gate's line (its points span 2 windows)
        self._guess = 0
        self._time: float | None = None
        self._at = 0.0  # the believed reference's drawing arc length [m]
        self._ratio = 1.0  # |dp/du| there
        self.coasting = True
        self.blind = 0.0
        self.last_seen = math.nan
        self.deviation = (math.nan, math.nan)
        self.rejected = 0  # readings rejected by the gate
        self._run: float | None = None  # where the current run of rejected readings began [m]
        self._anchor = -math.inf  # the gate's line uses the points from here on [m]

    # -- readings ------------------------------------------------------------------------

    @property
    def points(self) -> tuple[FloatArray, FloatArray]:
        """The buffer: drawing arc lengths u_i (n,) [m] and deviations (a_i, b_i) (n, 2) [m]."""
        values = np.array([self._a, self._b], dtype=float).T.reshape(-1, 2)
        return np.array(self._us, dtype=float), values

    def add(self, reading: LaserReading) -> None:
        """Take one reading; its ``pose`` must be the :class:`ScanPose` at its exposure."""
        pose = reading.pose
        if not isinstance(pose, ScanPose):
            raise TypeError("a reading for the tracker carries a ScanPose")
        x, y, z = pose.centre
        table = self._table
        if not reading.seen:
            u, self._guess = table.crossing(pose.centre, None, self._guess)
            if self._n:
                self.blind = max(self.blind, u - self.last_seen)
            return
        heading, lateral = pose.heading, reading.lateral
        c, s = math.cos(heading), math.sin(heading)
        x, y, z = x - s * lateral, y + c * lateral, z + reading.vertical
        u, guess = table.crossing((x, y, z), None, self._guess)
        self._guess = guess
        if self._n and u <= self._us[-1]:
            return  # a point behind the buffer's front: the scanner went back; keep the first
        base, normal, up = table.interpolate(u, guess)
        ox, oy, oz = x - base[0], y - base[1], z - base[2]
        vertical = ox * up[0] + oy * up[1] + oz * up[2]
        if self._outlier(u, vertical):
            self.rejected += 1
            return
        self._us.append(u)
        self._a.append(ox * normal[0] + oy * normal[1] + oz * normal[2])
        self._b.append(vertical)
        self._n += 1
        self.last_seen, self.blind = u, 0.0

    def _outlier(self, u: float, vertical: float) -> bool:
        """Whether a reading at u with vertical deviation ``vertical`` [m] is rejected by the gate."""
        n = self._n
        if self.gate is None or n < 2:
            return False
        us = self._us
        last = us[n - 1]
        start = u if self._run is None else self._run
        if start - last > self.window or u - start > self.gate_span:
            if self._run is not None:  # a long run: a step of the seam, not a bead; start afresh
                self._anchor = u
            self._run = None
            return False
        lo = bisect_left(us, max(last - 2.0 * self.window, self._anchor), max(n - _GATE_POINTS, 0), n)
        if n - lo < 2:
            self._run = None
            return False
        # the line from the gate's sliding sums decides unless the residual is within round-off
        # of the gate (or the sums cannot say); then the line fitted afresh (the gate's definition)
        line = self._gate_window.line(us, self._a, self._b, lo, n, u)
        if line is None or abs(abs(vertical - line) - self.gate) <= _GATE_MARGIN:
            line = _fit(us, self._a, self._b, lo, n, u, 1)[1][0]
        if abs(vertical - line) <= self.gate:
            self._run = None
            return False
        self._run = start
        return True

    @property
    def lost(self) -> bool:
        """Whether the scanner has been blind for longer than ``lost_limit``."""
        return self.blind > self.lost_limit

    def check(self) -> None:
        """Raise :class:`SeamLost` if the seam is lost."""
        if self.lost:
            raise SeamLost(
                f"the seam sensor has seen no seam for {self.blind * 1e3:.1f} mm of seam since "
                f"u = {self.last_seen:.4f} m of the drawing (the limit is {self.lost_limit * 1e3:.1f} mm)",
                arc_length=self.last_seen,
                blind=self.blind,
            )

    # -- the believed seam ---------------------------------------------------------------

    def estimate(self, u: float) -> tuple[Deviation, Deviation, bool]:
        """The believed deviations at drawing arc length u [m]: (a, a', a''), (b, b', b''), coasting."""
        us, n, w = self._us, self._n, self.window
        if n == 0:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), True
        i0, i1 = bisect_left(us, u - w), bisect_right(us, u + w)
        behind = i0 < n and us[i0] <= u
        ahead = i1 > 0 and us[i1 - 1] >= u
        last = bisect_right(us, u) - 1  # the last point at or before u
        hole = 0 <= last < n - 1 and us[last + 1] - us[last] > w  # no quadratic over two clusters
        if i1 - i0 >= 3 and behind and ahead and not hole:
            fitted = self._window.fit(us, self._a, self._b, i0, i1, u)
            if fitted is not None:
                return (*fitted, False)
            return (*_fit(us, self._a, self._b, i0, i1, u, 2), False)
        degree = 1
        if 0 <= last < n - 1:  # a stretch without readings: a quadratic across it (a line if 2 points beyond)
            lo, hi = bisect_left(us, us[last] - w), bisect_right(us, us[last + 1] + w)
            degree = 2 if hi - last - 1 >= 3 else 1
        elif last == n - 1:  # beyond the last reading: extrapolate the last estimate
            lo, hi = bisect_left(us, us[last] - 2.0 * w), n
        else:  # before the first reading
            lo, hi = 0, bisect_right(us, us[0] + 2.0 * w)
        return (*_fit(us, self._a, self._b, lo, hi, u, degree), True)

    def predicted_std(self, u: float, noise: float) -> float:
        """Predicted standard deviation [m] of the seen estimate at u for reading noise ``noise`` [m rms]."""
        us, n, w = np.array(self._us, dtype=float), self._n, self.window
        i0, i1 = int(np.searchsorted(us, u - w)), int(np.searchsorted(us, u + w, side="right"))
        d = us[i0:i1] - u
        if n == 0 or d.size < 3:
            return math.nan
        design = np.column_stack([np.ones(d.size), d, d * d])
        return noise * math.sqrt(float(np.linalg.inv(design.T @ design)[0, 0]))

    def reference(self, time: float) -> SeamReference:
        """The believed seam's reference at ``time`` [s] (calls in increasing time)."""
        return reference_from_parts(self.reference_parts(time))

    def reference_parts(self, time: float) -> ReferenceParts:
        """:meth:`reference` as its fields in plain floats (a ``ReferenceParts``)."""
        speed = self.drawing.speed
        if self._time is not None:
            self._at += speed * (time - self._time) / self._ratio
        self._time = time
        table = self._table
        u = min(max(self._at, 0.0), table.end)
        a, b, self.coasting = self.estimate(u)
        self.deviation = (a[0], b[0])
        frame, drawn = table.flat_frame_at(u, table.index_near(u))
        parts, self._ratio = displaced_parts(
            frame, drawn, a, b, speed=speed, time=time, arc_length=speed * time, straight=table.straight
        )
        return parts

    @property
    def arc_length(self) -> float:
        """The drawing's arc length [m] of the latest believed reference."""
        return self._at


def _fit(
    us: list[float], a: list[float], b: list[float], lo: int, hi: int, u: float, degree: int
) -> tuple[Deviation, Deviation]:
    """Least-squares polynomial of ``degree`` (1 or 2) in d = u_i - u of the points [lo, hi) of both columns.

    Solved from the normal equations in d scaled to [-1, 1] (plain floats: the fit runs
    every control period on a few tens of points).

    Returns:
        (a, a', a'') and (b, b', b'') at d = 0. With one point, the constant; with none, zeros.
    """
    n = hi - lo
    degree = min(degree, n - 1)
    if degree < 0:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    scale = max(abs(us[lo] - u), abs(us[hi - 1] - u), 1e-12)
    s1 = s2 = s3 = s4 = 0.0
    ta = [0.0, 0.0, 0.0]
    tb = [0.0, 0.0, 0.0]
    for i in range(lo, hi):
        x, p, q = (us[i] - u) / scale, a[i], b[i]
        x2 = x * x
        s1, s2, s3, s4 = s1 + x, s2 + x2, s3 + x2 * x, s4 + x2 * x2
        ta[0], ta[1], ta[2] = ta[0] + p, ta[1] + p * x, ta[2] + p * x2
        tb[0], tb[1], tb[2] = tb[0] + q, tb[1] + q * x, tb[2] + q * x2
    s0 = float(n)
    if degree == 0:
        coefficients = [(ta[0] / s0, 0.0, 0.0), (tb[0] / s0, 0.0, 0.0)]
    elif degree == 1:
        det = s0 * s2 - s1 * s1
        if det <= 1e-12 * s0 * s2:
            return _fit(us, a, b, lo, hi, u, 0)
        coefficients = [((s2 * t[0] - s1 * t[1]) / det, (s0 * t[1] - s1 * t[0]) / det, 0.0) for t in (ta, tb)]
    else:  # the symmetric normal matrix [[s0, s1, s2], [s1, s2, s3], [s2, s3, s4]], by cofactors
        c00, c01, c02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
        c11, c12, c22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
        det = s0 * c00 + s1 * c01 + s2 * c02
        if abs(det) <= 1e-12 * s0 * s2 * s4:
            return _fit(us, a, b, lo, hi, u, 1)
        coefficients = [
            ((c00 * t[0] + c01 * t[1] + c02 * t[2]) / det, (c01 * t[0] + c11 * t[1] + c12 * t[2]) / det,
             (c02 * t[0] + c12 * t[1] + c22 * t[2]) / det)
            for t in (ta, tb)
        ]  # fmt: skip
    (a0, a1, a2), (b0, b1, b2) = coefficients
    scale2 = scale * scale
    return (a0, a1 / scale, 2.0 * a2 / scale2), (b0, b1 / scale, 2.0 * b2 / scale2)
