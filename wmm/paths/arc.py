"""A level circular seam, in closed form: :class:`ArcSeam`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths._checks import as_point, turn_sign
from wmm.paths.closest import SeamPoint, SeamPoints, Vec3, as_guess, as_points_array
from wmm.paths.seam import FloatArray, Seam, SeamGeometry

_CLOSED_FORM_TURN = 1.0  # [rad] from the guess: Newton steps from within it reach the same root


def _wrapped(angle: FloatArray) -> FloatArray:
    """Angles [rad] wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True, eq=False)
class ArcSeam(Seam):
    """A level circular arc from ``start`` with initial tangent along ``heading``.

    Turning right is clockwise seen from above: the heading decreases, phi_r(s) =
    heading - s / radius, and w_r = -speed / radius. Turning left is the mirror image.
    The arc stays at the height of ``start``.

    Attributes:
        start: first point of the seam (3,) [m].
        heading: direction of the initial tangent, from +x towards +y [rad].
        radius: radius of the circle [m].
        speed: welding speed along the seam [m/s].
        turn: ``"right"`` (clockwise from above) or ``"left"`` (counter-clockwise).
        angle: total angle turned [rad]; None for a seam that circles for ever.
    """

    start: npt.NDArray[np.float64]
    heading: float
    radius: float
    speed: float
    turn: str = "right"
    angle: float | None = None
    _centre_xyz: Vec3 = field(init=False, repr=False)  # :attr:`centre` in floats, for the closed forms
    _sign: float = field(init=False, repr=False)  # :attr:`sign`, for the closed forms

    def __init__(
        self,
        start: npt.ArrayLike,
        heading: float,
        radius: float,
        speed: float,
        *,
        turn: str = "right",
        angle: float | None = None,
    ) -> None:
        """Check and store the seam's parameters; see the class attributes."""
        if angle is not None:
            angle = check_finite("angle", angle)
            if angle <= 0.0:
                raise ParameterError("angle", angle, "an angle > 0 [rad], or None for no end")
        turn_sign("turn", turn)
        object.__setattr__(self, "start", as_point("start", start))
        object.__setattr__(self, "heading", check_finite("heading", heading))
        object.__setattr__(self, "radius", check_positive("radius", radius))
        object.__setattr__(self, "speed", check_positive("speed", speed))
        object.__setattr__(self, "turn", turn)
        object.__setattr__(self, "angle", angle)
        object.__setattr__(self, "_sign", turn_sign("turn", turn))
        x, y, z = self.centre.tolist()
        object.__setattr__(self, "_centre_xyz", (x, y, z))

    @property
    def length(self) -> float:
        """Arc length radius * angle [m]; ``math.inf`` when ``angle`` is None."""
        return math.inf if self.angle is None else self.radius * self.angle

    @property
    def sign(self) -> float:
        """+1 for a left (counter-clockwise) arc, -1 for a right (clockwise) one."""
        return turn_sign("turn", self.turn)

    @property
    def centre(self) -> FloatArray:
        """Centre of the circle (3,) [m], at the height of ``start``."""
        h = self.heading
        return self.start + self.sign * self.radius * np.array([-math.sin(h), math.cos(h), 0.0])

    def _geometry(self, s: FloatArray) -> SeamGeometry:
        sign, radius = self.sign, self.radius
        h = self.heading + sign * s / radius
        cos_h, sin_h, zeros = np.cos(h), np.sin(h), np.zeros(s.size)
        tangent = np.stack([cos_h, sin_h, zeros], axis=1)
        normal = np.stack([-sin_h, cos_h, zeros], axis=1)  # left of the tangent
        return SeamGeometry(
            position=self.centre - sign * radius * normal,
            tangent=tangent,
            tangent_rate=(sign / radius) * normal,
            tangent_rate2=(-1.0 / radius**2) * tangent,
            heading=h,
        )

    def project(self, point: npt.ArrayLike) -> float:
        """Arc length [m] of the seam point closest to a 3D point [m] (closed form).

        For an arc without end the answer is on its first turn, in [0, 2 pi radius).
        """
        q = as_point("point", point)
        offset, start = q - self.centre, self.start - self.centre
        if math.hypot(offset[0], offset[1]) < 1e-15 * self.radius:
            return 0.0  # above the centre: every point is as close
        turned = self.sign * (math.atan2(offset[1], offset[0]) - math.atan2(start[1], start[0]))
        s = self.radius * (turned % (2.0 * math.pi))
        if s <= self.length:
            return s
        ends = np.array([0.0, self.length])
        distances = np.linalg.norm(self._geometry(ends).position - q, axis=1)
        return float(ends[np.argmin(distances)])

    def _closest(self, point: Vec3, guess: float) -> SeamPoint:
        """The closest point in closed form: the guess turned by the angle to the point, clipped to the ends.

        The nearest point of the circle seen from above is where the radius points at
        the point; of its laps, the one within half a turn of the guess. Farther than
        ``_CLOSED_FORM_TURN`` from the guess (or right above the centre) Newton steps may
        end elsewhere (another lap, or the global search), so the generic search answers.
        """
        sign, radius = self._sign, self.radius
        ox, oy = point[0] - self._centre_xyz[0], point[1] - self._centre_xyz[1]
        if math.hypot(ox, oy) > 1e-9 * radius:
            here = self.heading + sign * guess / radius  # the tangent's heading at the guess
            there = math.atan2(sign * ox, -sign * oy)  # the centre-to-point radius is sign (sin h, -cos h)
            turn = (there - here + math.pi) % (2.0 * math.pi) - math.pi
            if abs(turn) < _CLOSED_FORM_TURN:
                return self._point(min(max(guess + sign * radius * turn, 0.0), self.length))
        return super()._closest(point, guess)

    def closest_all(self, points: npt.ArrayLike, guess: float = 0.0) -> SeamPoints | None:
        """:meth:`~wmm.paths.Seam.closest` of points (n, 3) [m] at once: the angles, unwrapped from the guess.

        Each point's answer is the closed form's from the last answer (the first from
        ``guess``): the nearest lap's. None (follow them one by one) where a point turns
        ``_CLOSED_FORM_TURN`` less 0.1 rad or more from the last answer, or is right above
        the centre: there the one-by-one search may answer differently.
        """
        p = as_points_array("points", points)
        guess = as_guess(guess, self.length)
        sign, radius, (cx, cy, _) = self._sign, self.radius, self._centre_xyz
        ox, oy = p[:, 0] - cx, p[:, 1] - cy
        if not np.all(np.hypot(ox, oy) > 1e-9 * radius):
            return None
        if p.shape[0] == 0:
            return SeamPoints(*(np.empty((0, 3)) if k else np.empty(0) for k in range(4)))
        there = np.arctan2(sign * ox, -sign * oy)  # the tangent's heading at each point's nearest point
        free = np.empty_like(there)  # the arc lengths unwrapped along the points, not clipped
        free[0] = guess + sign * radius * _wrapped(there[:1] - (self.heading + sign * guess / radius))[0]
        free[1:] = free[0] + sign * radius * np.cumsum(_wrapped(np.diff(there)))
        guesses = np.concatenate(([guess], np.minimum(np.maximum(free[:-1], 0.0), self.length)))
        turn = _wrapped(there - (self.heading + sign * guesses / radius))  # as closest turns from each guess
        if not np.all(np.abs(turn) < _CLOSED_FORM_TURN - 0.1):
            return None
        s = np.minimum(np.maximum(guesses + sign * radius * turn, 0.0), self.length)
        h = self.heading + sign * s / radius
        cos_h, sin_h = np.cos(h), np.sin(h)
        zeros = np.zeros_like(s)
        position = np.stack(
            (cx + sign * radius * sin_h, cy - sign * radius * cos_h, zeros + self._centre_xyz[2]), axis=1
        )
        tangent = np.stack((cos_h, sin_h, zeros), axis=1)
        rate = np.stack((-(sign / radius) * sin_h, (sign / radius) * cos_h, zeros), axis=1)
        return SeamPoints(s, position, tangent, rate)

    def _point(self, s: float) -> SeamPoint:
        sign, radius = self._sign, self.radius
        h = self.heading + sign * s / radius
        cos_h, sin_h = math.cos(h), math.sin(h)
        cx, cy, cz = self._centre_xyz
        curvature = sign / radius
        return SeamPoint(
            s,
            (cx + sign * radius * sin_h, cy - sign * radius * cos_h, cz),
            (cos_h, sin_h, 0.0),
            (-curvature * sin_h, curvature * cos_h, 0.0),
        )
