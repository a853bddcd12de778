"""A level circular seam, in closed form: :class:`ArcSeam`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths._checks import as_point, turn_sign
from wmm.paths.closest import SeamPoint, Vec3
from wmm.paths.seam import FloatArray, Seam, SeamGeometry

_CLOSED_FORM_TURN = 1.0  # [rad] from the guess: Newton steps from within it reach the same root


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
        sign, radius = self.sign, self.radius
        ox, oy = point[0] - self._centre_xyz[0], point[1] - self._centre_xyz[1]
        if math.hypot(ox, oy) > 1e-9 * radius:
            here = self.heading + sign * guess / radius  # the tangent's heading at the guess
            there = math.atan2(sign * ox, -sign * oy)  # the centre-to-point radius is sign (sin h, -cos h)
            turn = (there - here + math.pi) % (2.0 * math.pi) - math.pi
            if abs(turn) < _CLOSED_FORM_TURN:
                return self._point(min(max(guess + sign * radius * turn, 0.0), self.length))
        return super()._closest(point, guess)

    def _point(self, s: float) -> SeamPoint:
        sign, radius = self.sign, self.radius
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
