"""A straight seam, level or at a constant slope: :class:`StraightSeam`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths._checks import as_point, optional_length
from wmm.paths.closest import SeamPoint, Vec3
from wmm.paths.seam import FloatArray, Seam, SeamGeometry


@dataclass(frozen=True, eq=False)
class StraightSeam(Seam):
    """A straight seam from ``start`` along ``heading``, rising at ``slope``.

    Its unit tangent is (cos h cos a, sin h cos a, sin a) for heading h and slope a,
    so the horizontal reference speed is v_r = speed cos a and w_r = 0.

    Attributes:
        start: first point of the seam (3,) [m].
        heading: direction of the horizontal tangent, from +x towards +y [rad].
        speed: welding speed along the seam [m/s].
        slope: angle of the seam above the horizontal, in (-pi/2, pi/2) [rad].
        length: length of the seam [m]; None (stored as ``math.inf``) for a seam
            without end.
    """

    start: npt.NDArray[np.float64]
    heading: float
    speed: float
    slope: float = field(default=0.0, kw_only=True)
    length: float = field(default=math.inf, kw_only=True)
    _start_xyz: Vec3 = field(init=False, repr=False)  # ``start`` in floats, for the per-sample closed forms
    _direction_xyz: Vec3 = field(init=False, repr=False)  # :attr:`direction` in floats

    def __init__(
        self,
        start: npt.ArrayLike,
        heading: float,
        speed: float,
        *,
        slope: float = 0.0,
        length: float | None = None,
    ) -> None:
        """Check and store the seam's parameters; see the class attributes."""
        slope = check_finite("slope", slope)
        if not abs(slope) < 0.5 * math.pi:
            expected = "an angle in (-pi/2, pi/2) [rad]: a vertical seam has no heading"
            raise ParameterError("slope", slope, expected)
        object.__setattr__(self, "start", as_point("start", start))
        object.__setattr__(self, "heading", check_finite("heading", heading))
        object.__setattr__(self, "speed", check_positive("speed", speed))
        object.__setattr__(self, "slope", slope)
        object.__setattr__(self, "length", optional_length("length", length))
        x, y, z = self.start.tolist()
        object.__setattr__(self, "_start_xyz", (x, y, z))
        x, y, z = self.direction.tolist()
        object.__setattr__(self, "_direction_xyz", (x, y, z))

    @property
    def direction(self) -> FloatArray:
        """Unit tangent of the seam (3,) [-]."""
        h, a = self.heading, self.slope
        return np.array([math.cos(h) * math.cos(a), math.sin(h) * math.cos(a), math.sin(a)])

    def _geometry(self, s: FloatArray) -> SeamGeometry:
        direction = self.direction
        zeros = np.zeros((s.size, 3))
        return SeamGeometry(
            position=self.start + s[:, None] * direction,
            tangent=np.broadcast_to(direction, (s.size, 3)).copy(),
            tangent_rate=zeros,
            tangent_rate2=zeros.copy(),
            heading=np.full(s.size, self.heading),
        )

    def project(self, point: npt.ArrayLike) -> float:
        """Arc length [m] of the seam point closest to a 3D point [m] (closed form)."""
        q = as_point("point", point)
        return float(np.clip((q - self.start) @ self.direction, 0.0, self.length))

    def _closest(self, point: Vec3, guess: float) -> SeamPoint:
        """The closest point in closed form: the projection on the line, clipped to the ends."""
        (px, py, pz), (sx, sy, sz), (dx, dy, dz) = point, self._start_xyz, self._direction_xyz
        along = (px - sx) * dx + (py - sy) * dy + (pz - sz) * dz
        return self._point(min(max(along, 0.0), self.length))

    def _point(self, s: float) -> SeamPoint:
        (sx, sy, sz), (dx, dy, dz) = self._start_xyz, self._direction_xyz
        return SeamPoint(s, (sx + s * dx, sy + s * dy, sz + s * dz), (dx, dy, dz), (0.0, 0.0, 0.0))
