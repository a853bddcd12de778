"""A frozen copy of the laser seam sensor before it was made fast (the scanner and the believed seam).

Kept only for tests/test_laser_fast.py, which checks that a laser run with the fast
sensor records the same seam columns and summary, to round-off, as one with this
copy. Do not edit it: it is the record of the old behaviour. It is the scanner's
exposure, the sampled seam's look-ups and the tracker (its buffer, fit and believed
reference) as they were, with the deviated seam's drawing-frame helpers (the third
tangent derivative by a central difference) they used; the stage around them, its
recording and summary, is the live one (the speed-up left it alone). If the tracker's
algorithm changes (not its speed), freeze its new slow version here.
"""

# ruff: noqa
# mypy: ignore-errors

from __future__ import annotations

import math
from collections import deque

import numpy as np

from types import ModuleType

from wmm.exceptions import SeamLost, check_positive
from wmm.paths.seam import SeamGeometry
from wmm.paths.deviation import DeviatedSeam
from wmm.paths.frames import (
    arc_length_geometry,
    combine,
    components,
    cross,
    dot,
    heading_rates,
    stacked,
    unit_derivatives,
)
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam
from wmm.sensors.laser_scanner import LaserReading, LaserScanner
from wmm.sensors.seam_tracker import ScanPose
from wmm.sim.stages.seam import LaserStage

_DIFFERENCE_STEP = 1e-4
STEP = 5e-4
CHUNK = 1.0
_SLACK = 1e-9
DEFAULT_WINDOW = 0.01
DEFAULT_LOST_LIMIT = 0.1
DEFAULT_GATE = 0.2e-3
DEFAULT_GATE_SPAN = 0.04
_GATE_POINTS = 16


def drawing_frame(frame: tuple[Vec, Vec, Vec, Vec, Vec], xp: ModuleType = math) -> Frame:
    """The deviation directions N (z x T / |z x T|) and U = T x N with three derivatives by u.

    Args:
        frame: the drawing's P, T, dT/du, d2T/du2, d3T/du3 (components: floats or arrays).
        xp: ``math`` for floats, ``numpy`` for arrays.
    """
    position, t, t1, t2, t3 = frame

    def horizontal_normal(v: Vec) -> Vec:  # z x v
        return (-v[1], v[0], 0.0 * v[0])

    m = (horizontal_normal(t), horizontal_normal(t1), horizontal_normal(t2), horizontal_normal(t3))
    n, n1, n2, n3 = unit_derivatives(*m, xp=xp)
    up = cross(t, n)
    up1 = combine((1.0, cross(t1, n)), (1.0, cross(t, n1)))
    up2 = combine((1.0, cross(t2, n)), (2.0, cross(t1, n1)), (1.0, cross(t, n2)))
    up3 = combine((1.0, cross(t3, n)), (3.0, cross(t2, n1)), (3.0, cross(t1, n2)), (1.0, cross(t, n3)))
    return position, t, t1, t2, n, n1, n2, n3, up, up1, up2, up3


def displace(
    frame: Frame, horizontal: Derivatives | None, vertical: Derivatives | None
) -> tuple[Vec, Vec, Vec, Vec]:
    """P = P + a N + b U and its first three derivatives by u (Leibniz), vectors as components.

    Args:
        frame: the drawing's moving frame (:func:`drawing_frame`).
        horizontal: a and its first three derivatives by u, or None for 0.
        vertical: b and its first three derivatives by u, or None for 0.
    """
    p, p1, p2, p3 = frame[0], frame[1], frame[2], frame[3]
    for offset, e, e1, e2, e3 in ((horizontal, *frame[4:8]), (vertical, *frame[8:12])):
        if offset is None:
            continue
        a0, a1, a2, a3 = offset  # (a e)^(k) = sum C(k, j) a^(j) e^(k - j)
        p = combine((1.0, p), (a0, e))
        p1 = combine((1.0, p1), (a1, e), (a0, e1))
        p2 = combine((1.0, p2), (a2, e), (2.0 * a1, e1), (a0, e2))
        p3 = combine((1.0, p3), (a3, e), (3.0 * a2, e1), (3.0 * a1, e2), (a0, e3))
    return p, p1, p2, p3


def seam_frame(g: SeamGeometry) -> tuple[FloatArray, FloatArray]:
    """The drawing's horizontal normal N (left of the travel) and U = T x N, each (n, 3)."""
    t = g.tangent
    m = np.stack([-t[:, 1], t[:, 0], np.zeros(t.shape[0])], axis=1)
    n = m / np.linalg.norm(m, axis=1, keepdims=True)
    return n, np.cross(t, n)


def tangent_rate3(nominal: Seam, u: FloatArray) -> FloatArray:
    """d3T/du3 [1/m^3] of a seam at arc lengths u (n,): central difference of its tangent_rate2."""
    lo = np.maximum(u - _DIFFERENCE_STEP, 0.0)
    hi = np.minimum(u + _DIFFERENCE_STEP, nominal.length)
    rates = nominal._geometry(np.concatenate([lo, hi])).tangent_rate2
    return np.asarray((rates[u.size :] - rates[: u.size]) / (hi - lo)[:, None], dtype=float)


def reference_at(
    tangent: Vec,
    tangent_rate: Vec,
    tangent_rate2: Vec,
    *,
    position: Vec,
    heading: float,
    speed: float,
    time: float,
    arc_length: float,
) -> SeamReference:
    """The reference (float fields) at one point of a seam known by its geometry there.

    The relations of :meth:`Seam.reference`, for a seam known only around one point (a
    believed seam): vectors as float components, ``heading`` [rad] the tangent's,
    welded at ``speed`` [m/s].
    """
    v = speed
    heading_rate, heading_rate2 = heading_rates(tangent, tangent_rate, tangent_rate2)
    return SeamReference(
        time=time,
        arc_length=arc_length,
        position=np.array(position),
        velocity=np.array(combine((v, tangent))),
        acceleration=np.array(combine((v * v, tangent_rate))),
        heading=heading,
        speed=v * math.hypot(tangent[0], tangent[1]),
        turn_rate=v * heading_rate,
        turn_acceleration=v * v * heading_rate2,
        vertical_rate=v * tangent[2],
    )


class ReferenceSampledSeam:
    """Points of ``seam`` every ``step`` of its parameter, with its frame (T, N, U) and features.

    Attributes:
        seam: the seam sampled.
        step: spacing of the samples [m of parameter].
        end: the parameter's end [m] (``math.inf`` for a seam without end).
    """

    def __init__(self, seam: Seam, *, step: float = STEP, chunk: float = CHUNK) -> None:
        self.seam = seam
        self.step = check_positive("step", step)
        self._chunk = max(check_positive("chunk", chunk), 4.0 * step)
        self._deviated = isinstance(seam, DeviatedSeam)
        self.end = seam.extent if isinstance(seam, DeviatedSeam) else seam.length
        self.parameters: FloatArray = np.empty(0)
        self.positions: FloatArray = np.empty((0, 3))
        self.tangents: FloatArray = np.empty((0, 3))
        self.normals: FloatArray = np.empty((0, 3))
        self.ups: FloatArray = np.empty((0, 3))
        self.visible = np.empty(0, dtype=bool)
        self.tack: FloatArray = np.empty(0)
        self.frames: FloatArray = np.empty((0, 12, 3))  # a drawing's Frame (deviation.drawing_frame)
        self.headings: FloatArray = np.empty(0)
        self._points: list[list[float]] = []
        self._tangents: list[list[float]] = []
        self._normals: list[list[float]] = []
        self._ups: list[list[float]] = []
        self._values: list[float] = []
        self._extend(0.0)

    @property
    def size(self) -> int:
        """Number of samples so far."""
        return int(self.parameters.size)

    def _extend(self, upto: float) -> bool:
        """Sample up to parameter ``upto`` [m] (or the end); False when nothing could be added."""
        added = False
        while self.size == 0 or (self.parameters[-1] < min(upto, self.end) - 1e-15):
            first = self.size
            top = min((first + round(self._chunk / self.step)) * self.step, self.end)
            count = int(math.floor(top / self.step + 1e-9)) + 1 - first
            new = np.asarray((first + np.arange(max(count, 0))) * self.step, dtype=float)
            if new.size and new[-1] < top - 1e-12:
                new = np.append(new, top)
            if self.size and new.size and new[0] <= self.parameters[-1]:
                new = new[new > self.parameters[-1] + 1e-15]
            if new.size == 0:
                break
            self._append(new)
            added = True
        return added

    def _append(self, parameters: FloatArray) -> None:
        seam = self.seam
        if isinstance(seam, DeviatedSeam):
            g = seam.nominal._geometry(parameters)
            positions = seam.curve(parameters)[0]
            visible, tack = seam.visible(parameters), seam.tack_height(parameters)
        else:
            g = seam._geometry(parameters)
            positions = g.position
            visible, tack = np.ones(parameters.size, dtype=bool), np.zeros(parameters.size)
            drawing = (components(g.position), components(g.tangent), components(g.tangent_rate),
                       components(g.tangent_rate2), components(tangent_rate3(seam, parameters)))  # fmt: skip
            frames = np.stack([stacked(v) for v in drawing_frame(drawing, np)], axis=1)  # (n, 12, 3)
            self.frames = np.concatenate([self.frames, frames])
            self.headings = np.concatenate([self.headings, g.heading])
        normals, ups = seam_frame(g)
        self.parameters = np.concatenate([self.parameters, parameters])
        self.positions = np.vstack([self.positions, positions])
        self.tangents = np.vstack([self.tangents, g.tangent])  # the drawing's, for a deviated seam
        self.normals = np.vstack([self.normals, normals])
        self.ups = np.vstack([self.ups, ups])
        self.visible = np.concatenate([self.visible, visible])
        self.tack = np.concatenate([self.tack, tack])
        self._points += positions.tolist()  # plain floats for the scalar look-ups
        self._tangents += g.tangent.tolist()
        self._normals += normals.tolist()
        self._ups += ups.tolist()
        self._values += parameters.tolist()

    def index_near(self, parameter: float) -> int:
        """Index of the sample at or before ``parameter`` [m], sampling further if needed."""
        if parameter > self._values[-1]:
            self._extend(parameter + self.step)
        return min(max(int(parameter / self.step), 0), len(self._values) - 2)

    def crossing(self, centre: Vec, direction: Vec | None, guess: int) -> tuple[float, int]:
        """Where the seam crosses the plane through ``centre`` normal to ``direction``.

        With ``direction`` None the plane is normal to the seam's own (drawing's)
        tangent: the closest point of the seam to ``centre`` (a projection).

        Args:
            centre: a point (3,) [m].
            direction: the plane's unit normal (3,), or None.
            guess: index of a sample near the answer (the last answer).

        Returns:
            The parameter [m] (interpolated linearly between samples) and the index of
            the sample before it. At an end of the seam, the end.
        """
        j = min(max(int(guess), 0), len(self._values) - 2)
        for _ in range(100000):
            f0, f1 = self._side(j, centre, direction), self._side(j + 1, centre, direction)
            if f0 > 0.0 and j > 0:
                j -= 1
            elif f1 < 0.0:
                if j + 2 >= self.size and not self._extend(self.parameters[-1] + self._chunk):
                    return float(self.parameters[-1]), self.size - 2
                j += 1
            else:
                break
        if f0 > 0.0:  # before the start
            return float(self.parameters[0]), 0
        fraction = f0 / (f0 - f1) if f0 != f1 else 0.0
        p0, p1 = self._values[j], self._values[j + 1]
        return float(p0 + fraction * (p1 - p0)), j

    def _side(self, j: int, centre: Vec, direction: Vec | None) -> float:
        axis = self._tangents[j] if direction is None else direction
        point = self._points[j]
        return (
            (point[0] - centre[0]) * axis[0]
            + (point[1] - centre[1]) * axis[1]
            + (point[2] - centre[2]) * axis[2]
        )

    def interpolate(self, parameter: float, index: int) -> tuple[Vec, Vec, Vec]:
        """Position, N and U (float triples) at ``parameter`` [m], from samples index and index + 1."""
        p0, p1 = self._values[index], self._values[index + 1]
        w = (parameter - p0) / (p1 - p0)
        a, b = self._points[index], self._points[index + 1]
        position = (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]))
        n0, n1 = self._normals[index], self._normals[index + 1]
        u0, u1 = self._ups[index], self._ups[index + 1]
        normal = (n0[0] + w * (n1[0] - n0[0]), n0[1] + w * (n1[1] - n0[1]), n0[2] + w * (n1[2] - n0[2]))
        up = (u0[0] + w * (u1[0] - u0[0]), u0[1] + w * (u1[1] - u0[1]), u0[2] + w * (u1[2] - u0[2]))
        return position, normal, up

    def features(self, parameter: float, index: int) -> tuple[bool, float]:
        """Whether the groove is visible, and the tack's height [m], at ``parameter`` (nearer sample)."""
        p0 = self._values[index]
        k = index if parameter - p0 < 0.5 * self.step else index + 1
        return bool(self.visible[k]), float(self.tack[k])

    def frame_at(self, parameter: float, index: int) -> tuple[Frame, float]:
        """A drawing's moving frame (float triples, see ``drawing_frame``) and heading [rad] at ``parameter``.

        Interpolated linearly from the samples ``index`` and ``index + 1`` (errors of
        h^2 / 8 times the next derivative: 3e-8 relative on the 150 mm arc).
        """
        p0, p1 = self.parameters[index], self.parameters[index + 1]
        w = (parameter - p0) / (p1 - p0)
        a, b = self.frames[index], self.frames[index + 1]
        rows = (a + w * (b - a)).tolist()
        heading = self.headings[index] + w * (self.headings[index + 1] - self.headings[index])
        frame = tuple((row[0], row[1], row[2]) for row in rows)
        return frame, float(heading)  # type: ignore[return-value]


class ReferenceLaserScanner:
    """The scanner's exposure as it was, with the settings of a LaserScanner."""

    def __init__(self, scanner: LaserScanner) -> None:
        for name in ("lead", "rate", "latency", "noise", "field_of_view", "depth_range", "seed"):
            setattr(self, name, getattr(scanner, name))
        self.reset()

    def reset(self) -> None:
        """Forget pending readings and restart the noise and the profile clock."""
        self._rng = np.random.default_rng(self.seed)
        self._pending: deque[LaserReading] = deque()
        self._next = -math.inf
        self._guess = 0
        self._table: SampledSeam | None = None

    @property
    def table(self) -> None:
        """No table to share with the live stage's torch foot (the live stage's interface: it makes its own).

        Added when the live scanner began sharing its table; the old exposure untouched.
        """
        return None

    def scan(
        self,
        time: float,
        torch: np.ndarray,
        heading: float,
        seam: Seam,
        *,
        pose: object = None,
        hint: float | None = None,
    ) -> list[LaserReading]:
        """Expose a profile if one is due, and return the readings whose latency has passed.

        Args:
            time: now [s], not decreasing from call to call.
            torch: the torch tip's true position W (3,) [m], world frame.
            heading: the platform's true heading phi [rad].
            seam: the true seam.
            pose: the scanner's pose as the caller believes it now, returned with the reading.
            hint: an arc length [m] near the torch, to start the first search on a seam
                that passes the same place more than once (a circle); the closest point
                of the whole seam if None.

        Returns:
            The readings due, oldest first (none, one, or more after a pause).
        """
        if time >= self._next - _SLACK:
            self._pending.append(self._expose(time, torch, heading, seam, pose, hint))
            self._next = max(self._next + 1.0 / self.rate, time + 0.5 / self.rate)
        due = []
        while self._pending and self._pending[0].time + self.latency <= time + _SLACK:
            due.append(self._pending.popleft())
        return due

    def _expose(
        self, time: float, torch: np.ndarray, heading: float, seam: Seam, pose: object, hint: float | None
    ) -> LaserReading:
        c, s = math.cos(heading), math.sin(heading)
        centre = (float(torch[0]) + self.lead * c, float(torch[1]) + self.lead * s, float(torch[2]))
        table = self._table
        if table is None or table.seam is not seam:
            table = self._table = ReferenceSampledSeam(seam)
            start = seam.project(centre) if hint is None else hint + self.lead
            self._guess = table.crossing(centre, None, table.index_near(start))[1]
        parameter, self._guess = table.crossing(centre, (c, s, 0.0), self._guess)
        point, _, _ = table.interpolate(parameter, self._guess)
        visible, tack = table.features(parameter, self._guess)
        dx, dy = point[0] - centre[0], point[1] - centre[1]
        lateral, vertical = -s * dx + c * dy, point[2] - centre[2] + tack
        reason = ""
        if not visible:
            reason = "gap"
        elif abs(lateral) > 0.5 * self.field_of_view:
            reason = "field of view"
        elif abs(vertical) > 0.5 * self.depth_range:
            reason = "depth range"
        if reason:
            return LaserReading(time, math.nan, math.nan, False, reason, pose)
        if self.noise > 0.0:
            lateral += self.noise * float(self._rng.standard_normal())
            vertical += self.noise * float(self._rng.standard_normal())
        return LaserReading(time, lateral, vertical, True, "", pose)


class ReferenceSeamTracker:
    """The believed seam, built from scanner readings over the drawing ``drawing``.

    Args:
        drawing: the nominal seam the readings are referred to.
        window: half-width of the local fit [m of drawing], > 0.
        lost_limit: blind distance beyond which the seam is lost [m of drawing], > 0.
    """

    def __init__(self, drawing: Seam, *, window: float = DEFAULT_WINDOW,
                 lost_limit: float = DEFAULT_LOST_LIMIT, gate: float | None = DEFAULT_GATE,
                 gate_span: float = DEFAULT_GATE_SPAN) -> None:  # fmt: skip
        self.drawing = drawing
        self.window = window
        self.lost_limit = lost_limit
        self.gate = gate
        self.gate_span = gate_span
        self._table = ReferenceSampledSeam(drawing)
        self.reset()

    def reset(self) -> None:
        """Forget every reading; restart the believed reference at the drawing's start."""
        self._u = np.empty(1024)
        self._values = np.empty((1024, 2))
        self._n = 0
        self._guess = 0
        self._time: float | None = None
        self._at = 0.0  # the believed reference's drawing arc length [m]
        self._ratio = 1.0  # |dp/du| there
        self.coasting = True
        self.blind = 0.0
        self.last_seen = math.nan
        self.deviation = (math.nan, math.nan)
        self.rejected = 0
        self._run: float | None = None
        self._anchor = -math.inf

    # -- readings ------------------------------------------------------------------------

    @property
    def points(self) -> tuple[FloatArray, FloatArray]:
        """The buffer: drawing arc lengths u_i (n,) [m] and deviations (a_i, b_i) (n, 2) [m]."""
        return self._u[: self._n].copy(), self._values[: self._n].copy()

    def add(self, reading: LaserReading) -> None:
        """Take one reading; its ``pose`` must be the :class:`ScanPose` at its exposure."""
        pose = reading.pose
        if not isinstance(pose, ScanPose):
            raise TypeError("a reading for the tracker carries a ScanPose")
        c, s = math.cos(pose.heading), math.sin(pose.heading)
        x, y, z = pose.centre
        if reading.seen:
            point = (x - s * reading.lateral, y + c * reading.lateral, z + reading.vertical)
        else:
            point = (x, y, z)
        u, self._guess = self._table.crossing(point, None, self._guess)
        if not reading.seen:
            if self._n:
                self.blind = max(self.blind, u - self.last_seen)
            return
        base, normal, up = self._table.interpolate(u, self._guess)
        offset = (point[0] - base[0], point[1] - base[1], point[2] - base[2])
        if self._n and u <= self._u[self._n - 1]:
            return  # a point behind the buffer's front: the scanner went back; keep the first
        vertical = dot(offset, up)
        if self._outlier(u, vertical):
            self.rejected += 1
            return
        if self._n == self._u.size:
            self._u = np.concatenate([self._u, np.empty(self._u.size)])
            self._values = np.vstack([self._values, np.empty_like(self._values)])
        self._u[self._n] = u
        self._values[self._n] = (dot(offset, normal), vertical)
        self._n += 1
        self.last_seen, self.blind = u, 0.0

    def _outlier(self, u: float, vertical: float) -> bool:
        n = self._n
        if self.gate is None or n < 2:
            return False
        us = self._u
        start = u if self._run is None else self._run
        if start - us[n - 1] > self.window or u - start > self.gate_span:
            if self._run is not None:
                self._anchor = u
            self._run = None
            return False
        lo = max(
            n - _GATE_POINTS, int(np.searchsorted(us[:n], max(us[n - 1] - 2.0 * self.window, self._anchor)))
        )
        if n - lo < 2:
            self._run = None
            return False
        _, predicted = _fit(us[lo:n] - u, self._values[lo:n], 1)
        if abs(vertical - float(predicted[0])) <= self.gate:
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

    def estimate(self, u: float) -> tuple[FloatArray, FloatArray, bool]:
        """The believed deviations at drawing arc length u [m]: (a, a', a'', 0), (b, ...), coasting."""
        us, n, w = self._u, self._n, self.window
        zeros = np.zeros(4)
        if n == 0:
            return zeros, zeros.copy(), True
        i0 = int(np.searchsorted(us[:n], u - w, side="left"))
        i1 = int(np.searchsorted(us[:n], u + w, side="right"))
        behind = i0 < n and us[i0] <= u
        ahead = i1 > 0 and us[i1 - 1] >= u
        last = int(np.searchsorted(us[:n], u, side="right")) - 1  # the last point at or before u
        hole = 0 <= last < n - 1 and us[last + 1] - us[last] > w
        if i1 - i0 >= 3 and behind and ahead and not hole:
            return (*_fit(us[i0:i1] - u, self._values[i0:i1], 2), False)
        degree = 1
        if 0 <= last < n - 1:  # a stretch without readings: a quadratic across it
            lo = int(np.searchsorted(us[:n], us[last] - w, side="left"))
            hi = int(np.searchsorted(us[:n], us[last + 1] + w, side="right"))
            degree = 2 if hi - last - 1 >= 3 else 1
        elif last == n - 1:  # beyond the last reading: extrapolate the last estimate
            lo, hi = int(np.searchsorted(us[:n], us[last] - 2.0 * w, side="left")), n
        else:  # before the first reading
            lo, hi = 0, int(np.searchsorted(us[:n], us[0] + 2.0 * w, side="right"))
        return (*_fit(us[lo:hi] - u, self._values[lo:hi], degree), True)

    def predicted_std(self, u: float, noise: float) -> float:
        """Predicted standard deviation [m] of the seen estimate at u for reading noise ``noise`` [m rms]."""
        us, n, w = self._u[: self._n], self._n, self.window
        i0, i1 = int(np.searchsorted(us, u - w)), int(np.searchsorted(us, u + w, side="right"))
        d = us[i0:i1] - u
        if n == 0 or d.size < 3:
            return math.nan
        design = np.column_stack([np.ones(d.size), d, d * d])
        return noise * math.sqrt(float(np.linalg.inv(design.T @ design)[0, 0]))

    def reference(self, time: float) -> SeamReference:
        """The believed seam's reference at ``time`` [s] (calls in increasing time)."""
        speed = self.drawing.speed
        if self._time is not None:
            self._at += speed * (time - self._time) / self._ratio
        self._time = time
        table = self._table
        u = min(max(self._at, 0.0), table.end)
        a, b, self.coasting = self.estimate(u)
        self.deviation = (float(a[0]), float(b[0]))
        frame, drawn = table.frame_at(u, table.index_near(u))
        horizontal = (float(a[0]), float(a[1]), float(a[2]), float(a[3]))
        vertical = (float(b[0]), float(b[1]), float(b[2]), float(b[3]))
        p, p1, p2, p3 = displace(frame, horizontal, vertical)
        tangent, rate, rate2, self._ratio = arc_length_geometry(p1, p2, p3, xp=math)
        step = math.atan2(tangent[1], tangent[0]) - drawn
        heading = drawn + (step + math.pi) % (2.0 * math.pi) - math.pi
        return reference_at(tangent, rate, rate2, position=p, heading=heading, speed=speed,
                            time=time, arc_length=speed * time)  # fmt: skip

    def reference_parts(self, time: float) -> tuple:
        """The reference's fields, its vectors as triples: the live stage's interface to a tracker.

        Added when the live stage took to placing the believed reference in floats; an
        adapter around :meth:`reference`, the old algorithm untouched.
        """
        r = self.reference(time)
        return (r.time, r.arc_length, tuple(r.position.tolist()), tuple(r.velocity.tolist()),
                tuple(r.acceleration.tolist()), r.heading, r.speed, r.turn_rate, r.turn_acceleration,
                r.vertical_rate)  # fmt: skip

    @property
    def arc_length(self) -> float:
        """The drawing's arc length [m] of the latest believed reference."""
        return self._at


def _fit(d: FloatArray, values: FloatArray, degree: int) -> tuple[FloatArray, FloatArray]:
    """Least-squares polynomial of ``degree`` (1 or 2) in d of both columns of ``values``.

    Solved from the normal equations in d scaled to [-1, 1] (plain floats: the fit runs
    every control period on a few tens of points).

    Returns:
        (a, a', a'', 0) and (b, b', b'', 0) at d = 0. With one point, the constant.
    """
    out = np.zeros((4, 2))
    n = d.size
    degree = min(degree, n - 1)
    if degree < 0:
        return out[:, 0], out[:, 1]
    scale = max(abs(float(d[0])), abs(float(d[-1])), 1e-12)
    xs = (d / scale).tolist()
    pairs = values.tolist()
    s1 = s2 = s3 = s4 = 0.0
    ta = [0.0, 0.0, 0.0]
    tb = [0.0, 0.0, 0.0]
    for x, (a, b) in zip(xs, pairs, strict=True):
        x2 = x * x
        s1, s2, s3, s4 = s1 + x, s2 + x2, s3 + x2 * x, s4 + x2 * x2
        ta[0], ta[1], ta[2] = ta[0] + a, ta[1] + a * x, ta[2] + a * x2
        tb[0], tb[1], tb[2] = tb[0] + b, tb[1] + b * x, tb[2] + b * x2
    s0 = float(n)
    if degree == 0:
        coefficients = [(ta[0] / s0, 0.0, 0.0), (tb[0] / s0, 0.0, 0.0)]
    elif degree == 1:
        det = s0 * s2 - s1 * s1
        if det <= 1e-12 * s0 * s2:
            return _fit(d, values, 0)
        coefficients = [((s2 * t[0] - s1 * t[1]) / det, (s0 * t[1] - s1 * t[0]) / det, 0.0) for t in (ta, tb)]
    else:  # the symmetric normal matrix [[s0, s1, s2], [s1, s2, s3], [s2, s3, s4]], by cofactors
        c00, c01, c02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
        c11, c12, c22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
        det = s0 * c00 + s1 * c01 + s2 * c02
        if abs(det) <= 1e-12 * s0 * s2 * s4:
            return _fit(d, values, 1)
        coefficients = [
            ((c00 * t[0] + c01 * t[1] + c02 * t[2]) / det, (c01 * t[0] + c11 * t[1] + c12 * t[2]) / det,
             (c02 * t[0] + c12 * t[1] + c22 * t[2]) / det)
            for t in (ta, tb)
        ]  # fmt: skip
    for j, (c0, c1, c2) in enumerate(coefficients):
        out[0, j], out[1, j], out[2, j] = c0, c1 / scale, 2.0 * c2 / (scale * scale)
    return out[:, 0], out[:, 1]


class ReferenceLaserStage(LaserStage):
    """The laser stage with the scanner and the tracker as they were (the stage's own recording is live).

    The stage's recording and summary (``SeamStage``) did not change with the speed-up;
    only what feeds them did: the scanner, the sampled seams and the believed seam.
    """

    def __init__(self, drawing: Seam, scanner: LaserScanner | None = None, **options) -> None:
        super().__init__(drawing, scanner, **options)
        self.tracker = ReferenceSeamTracker(drawing)

    def reset(self, truth, belief) -> None:
        super().reset(truth, belief)
        self.scanner = ReferenceLaserScanner(self.template)
