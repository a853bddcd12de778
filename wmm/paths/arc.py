"""A level circular seam, in closed form: :class:`ArcSeam`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths._checks import as_point, turn_sign
from wmm.paths.seam import FloatArray, Seam, SeamGeometry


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
