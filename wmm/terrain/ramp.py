"""A ramp: a constant slope between two distances, blended smoothly in and out."""

from __future__ import annotations

import math
from dataclasses import dataclass

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.terrain._smoothstep import smoothstep
from wmm.terrain.profile import FloatArray, TerrainProfile


@dataclass(frozen=True)
class RampProfile(TerrainProfile):
    """A floor at 0 before ``start`` that climbs at ``angle`` until ``end``, then stays level.

    The slope ``df/ds`` blends from 0 to ``tan(angle)`` with a septic smoothstep
    centred at ``start`` and back to 0 with one centred at ``end``, each ``blend``
    long, so slope, curvature and third derivative are continuous. The total rise
    is exactly ``tan(angle) * (end - start)``, reached at ``end + blend / 2``.

    Attributes:
        angle: slope angle [rad], in (-pi/2, pi/2); positive climbs (theta1 < 0).
        start: centre of the entry blend [m of travel].
        end: centre of the exit blend [m of travel], > start.
        blend: length of each blend [m], > 0.
    """

    angle: float
    start: float = 0.0
    end: float = 1.0
    blend: float = 0.05

    def __post_init__(self) -> None:
        """Check the ramp."""
        angle = check_finite("angle", self.angle)
        if not abs(angle) < math.pi / 2.0:
            raise ParameterError("angle", angle, "an angle in (-pi/2, pi/2) [rad]")
        object.__setattr__(self, "angle", angle)
        object.__setattr__(self, "start", check_finite("start", self.start))
        object.__setattr__(self, "end", check_finite("end", self.end))
        object.__setattr__(self, "blend", check_positive("blend", self.blend))
        if not self.end > self.start:
            raise ParameterError("end", self.end, f"a distance > start ({self.start:g} m)")

    @property
    def rise(self) -> float:
        """Height gained over the ramp [m]."""
        return math.tan(self.angle) * (self.end - self.start)

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        # f' = tan(angle) (S(x_start) - S(x_end)): integrate once for f, differentiate for more.
        x_start = (s - self.start) / self.blend + 0.5
        x_end = (s - self.end) / self.blend + 0.5
        scale = math.tan(self.angle) * self.blend ** (1 - order)
        return scale * (smoothstep(x_start, order - 1) - smoothstep(x_end, order - 1))
