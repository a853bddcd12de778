"""Base class of every seam: :class:`Seam`, a curve welded at constant speed."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError
from wmm.paths._checks import as_point
from wmm.paths.closest import SeamPoint, Vec3, as_guess, as_xyz
from wmm.paths.frames import components, heading_rates
from wmm.paths.reference import FloatOrArray, SeamReference

FloatArray = npt.NDArray[np.float64]

_ROUND_OFF = 1e-12  # relative slack past the end, for times such as 100 * 0.1 s
_NEWTON_STEPS = 50  # of the generic closest-point search at most (a smooth seam converges in 3 to 5)
_TINY_STEP = 1e-9  # [m] below this the search's last step moves its answer to first order


class SeamGeometry(NamedTuple):
    """Derivatives of a seam by arc length at flat arc lengths s (n,) [m].

    Attributes:
        position: p(s), shape (n, 3) [m].
        tangent: dp/ds, the unit tangent, shape (n, 3) [-].
        tangent_rate: d2p/ds2, the curvature vector, shape (n, 3) [1/m].
        tangent_rate2: d3p/ds3, shape (n, 3) [1/m^2].
        heading: atan2 of the horizontal tangent, unwrapped along the seam, (n,) [rad].
    """

    position: FloatArray
    tangent: FloatArray
    tangent_rate: FloatArray
    tangent_rate2: FloatArray
    heading: FloatArray


class Seam(ABC):
    """A weld seam: a curve in the world frame (z up) welded at a constant speed.

    The torch runs along the seam at ``speed``, so the 3D arc length reached at time
    t >= 0 is s = speed * t. Subclasses give the geometry by arc length
    (:meth:`_geometry`); this class turns it into the time reference of the
    controller (:meth:`reference`), with the heading's derivatives in closed form.

    Attributes:
        speed: welding speed along the seam [m/s].
    """

    speed: float

    @property
    @abstractmethod
    def length(self) -> float:
        """Total 3D arc length [m]; ``math.inf`` for a seam without end."""

    @abstractmethod
    def _geometry(self, s: FloatArray) -> SeamGeometry:
        """Evaluate the seam at flat arc lengths s (n,) [m], already in [0, length]."""

    @property
    def duration(self) -> float:
        """Time to weld the whole seam, length / speed [s]; ``math.inf`` if unbounded."""
        return self.length / self.speed

    def reference(self, t: float | npt.ArrayLike) -> SeamReference:
        """Reference reached at time(s) t [s], vectorised over t.

        Args:
            t: time since the start of the seam [s], a float or an array of any shape,
                each in [0, duration] (up to a relative round-off of 1e-12).

        Returns:
            The reference, with float fields for a scalar t (see :class:`SeamReference`).

        Raises:
            ParameterError: if a time is not finite, negative, or past the seam's end.
        """
        times = _as_floats("t", t)
        shape = times.shape
        flat = times.reshape(-1)
        bad = ~np.isfinite(flat) | (flat < 0.0) | (flat > self.duration * (1.0 + _ROUND_OFF))
        if np.any(bad):
            value = float(flat[np.flatnonzero(bad)[0]])
            raise ParameterError("t", value, f"a time in [0, {self.duration:.9g}] s (the seam's duration)")
        s = np.minimum(self.speed * flat, self.length)
        g = self._geometry(s)
        v = self.speed
        heading_rate, heading_rate2 = _heading_rates(g)
        return SeamReference(
            time=_shaped(flat, shape),
            arc_length=_shaped(s, shape),
            position=g.position.reshape(shape + (3,)),
            velocity=(v * g.tangent).reshape(shape + (3,)),
            acceleration=(v * v * g.tangent_rate).reshape(shape + (3,)),
            heading=_shaped(g.heading, shape),
            speed=_shaped(v * np.hypot(g.tangent[:, 0], g.tangent[:, 1]), shape),
            turn_rate=_shaped(v * heading_rate, shape),
            turn_acceleration=_shaped(v * v * heading_rate2, shape),
            vertical_rate=_shaped(v * g.tangent[:, 2], shape),
        )

    def point_at(self, s: float | npt.ArrayLike) -> FloatArray:
        """Seam point(s) at arc length(s) s [m] in [0, length]: shape s.shape + (3,) [m]."""
        flat, shape = self._arc_lengths(s)
        return self._geometry(flat).position.reshape(shape + (3,))

    def tangent_at(self, s: float | npt.ArrayLike) -> FloatArray:
        """Unit tangent(s) dp/ds at arc length(s) s [m]: shape s.shape + (3,) [-]."""
        flat, shape = self._arc_lengths(s)
        return self._geometry(flat).tangent.reshape(shape + (3,))

    def curvature(self, s: float | npt.ArrayLike) -> FloatOrArray:
        """Signed curvature of the horizontal projection at arc length(s) s [1/m].

        Positive when the seam turns left (counter-clockwise seen from above). It is
        dphi_r / ds_h, with s_h the arc length of the projection on the floor.
        """
        flat, shape = self._arc_lengths(s)
        g = self._geometry(flat)
        heading_rate, _ = _heading_rates(g)
        return _shaped(heading_rate / np.hypot(g.tangent[:, 0], g.tangent[:, 1]), shape)

    def project(self, point: npt.ArrayLike) -> float:
        """Arc length [m] of the seam point closest to a 3D point [m].

        The search starts at the closest of :meth:`_project_guesses` and refines it with
        safeguarded Newton steps on d|p(s) - point|^2/ds = 0, so the result is the global
        closest point whenever the guesses are denser than the seam's features.
        """
        q = as_point("point", point)
        guesses = self._project_guesses()
        distances = np.linalg.norm(self._geometry(guesses).position - q, axis=1)
        k = int(np.argmin(distances))
        lo, hi = float(guesses[max(k - 1, 0)]), float(guesses[min(k + 1, guesses.size - 1)])

        def slope(s: float) -> tuple[float, float]:
            g = self._geometry(np.array([s]))
            offset = g.position[0] - q
            return float(offset @ g.tangent[0]), 1.0 + float(offset @ g.tangent_rate[0])

        f_lo, f_hi = slope(lo)[0], slope(hi)[0]
        if f_lo >= 0.0 or f_hi <= 0.0:  # the minimum is at an end of the bracket
            ends = np.array([lo, hi])
            positions = self._geometry(ends).position
            return float(ends[np.argmin(np.linalg.norm(positions - q, axis=1))])
        s = float(guesses[k])
        for _ in range(60):
            f, df = slope(s)
            if abs(f) < 1e-14 or hi - lo < 1e-13:
                break
            if f < 0.0:
                lo = s
            else:
                hi = s
            step = s - f / df if df > 0.0 else math.nan
            s = step if lo < step < hi else 0.5 * (lo + hi)
        return s

    def closest(self, point: npt.ArrayLike, guess: float = 0.0) -> SeamPoint:
        """The seam point closest to ``point`` [m], followed from the arc length ``guess`` [m].

        A local search, meant to be called sample after sample with the last answer
        as the guess: it finds the nearest point on the stretch of seam the guess is
        on, so the laps of an endless arc keep counting arc length, and a point behind
        the start or past the end gets that end (:mod:`wmm.paths.closest`). Straight
        seams and arcs answer in closed form, any other seam by Newton steps from the
        guess (with :meth:`project`, the global search, where a step cannot be taken).

        Args:
            point: the point (3,) [m], world frame: an array or three numbers.
            guess: an arc length near the answer [m], clipped to [0, length].

        Returns:
            The arc length of the closest point and the seam there, in floats.

        Raises:
            ParameterError: a point that is not three finite numbers, or a guess that
                is not a finite number.
        """
        return self._closest(as_xyz("point", point), as_guess(guess, self.length))

    def _closest(self, point: Vec3, guess: float) -> SeamPoint:
        """:meth:`closest` of checked floats, ``guess`` in [0, length]: the generic Newton search.

        Newton steps on (c(s) - p) . t(s) = 0 (:mod:`wmm.paths.closest`), each on
        :meth:`_point`; override with a closed form.
        """
        px, py, pz = point
        length = self.length
        s = guess
        for _ in range(_NEWTON_STEPS):
            here = self._point(s)
            (cx, cy, cz), (tx, ty, tz), (rx, ry, rz) = here.position, here.tangent, here.tangent_rate
            ox, oy, oz = cx - px, cy - py, cz - pz
            slope = 1.0 + ox * rx + oy * ry + oz * rz
            if slope <= 0.0:  # no step to take from here: the global search
                return self._point(self.project(point))
            new = min(max(s - (ox * tx + oy * ty + oz * tz) / slope, 0.0), length)
            if new == s:
                return here
            step = new - s
            if abs(step) < _TINY_STEP:  # move by the step to first order (an error of curvature x 1e-18 m)
                ux, uy, uz = tx + step * rx, ty + step * ry, tz + step * rz
                norm = math.sqrt(ux * ux + uy * uy + uz * uz)
                moved = (cx + step * tx, cy + step * ty, cz + step * tz)
                return SeamPoint(new, moved, (ux / norm, uy / norm, uz / norm), here.tangent_rate)
            s = new
        return self._point(s)

    def _point(self, s: float) -> SeamPoint:
        """The seam at arc length s [m] in [0, length] in floats (from :meth:`_geometry`, or closed form)."""
        g = self._geometry(np.array([s]))
        (px, py, pz), (tx, ty, tz) = g.position[0].tolist(), g.tangent[0].tolist()
        rx, ry, rz = g.tangent_rate[0].tolist()
        return SeamPoint(s, (px, py, pz), (tx, ty, tz), (rx, ry, rz))

    def _project_guesses(self) -> FloatArray:
        """Arc lengths [m] sampled by :meth:`project`; override for unbounded seams."""
        return np.linspace(0.0, self.length, 513)

    def _arc_lengths(self, s: float | npt.ArrayLike) -> tuple[FloatArray, tuple[int, ...]]:
        """Flatten and check arc lengths s [m] against [0, length]."""
        values = _as_floats("s", s)
        flat = values.reshape(-1)
        bad = ~np.isfinite(flat) | (flat < 0.0) | (flat > self.length * (1.0 + _ROUND_OFF))
        if np.any(bad):
            value = float(flat[np.flatnonzero(bad)[0]])
            raise ParameterError("s", value, f"an arc length in [0, {self.length:.9g}] m")
        return np.minimum(flat, self.length), values.shape


def _heading_rates(g: SeamGeometry) -> tuple[FloatArray, FloatArray]:
    """dphi/ds [rad/m] and d2phi/ds2 [rad/m^2] of phi = atan2(T_y, T_x)."""
    rate, rate2 = heading_rates(*(components(v) for v in (g.tangent, g.tangent_rate, g.tangent_rate2)))
    return np.asarray(rate, dtype=float), np.asarray(rate2, dtype=float)


def heading_near(reference: FloatArray, tangent: FloatArray) -> FloatArray:
    """Headings [rad] of tangents (n, 3), unwrapped to within pi of ``reference`` (n,) [rad]."""
    step = np.arctan2(tangent[:, 1], tangent[:, 0]) - reference
    return reference + (step + math.pi) % (2.0 * math.pi) - math.pi


def _as_floats(name: str, value: object) -> FloatArray:
    """``value`` as an array of floats, or a :class:`ParameterError` naming it."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a real number or an array of real numbers") from None


def _shaped(values: FloatArray, shape: tuple[int, ...]) -> FloatOrArray:
    """``values`` (n,) reshaped to ``shape``, or a float for a scalar shape."""
    if shape == ():
        return float(values[0])
    return values.reshape(shape)
