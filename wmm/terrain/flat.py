"""The flat floor: zero height everywhere, the reference of every other profile."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wmm.exceptions import check_finite
from wmm.terrain.profile import FloatArray, TerrainProfile


@dataclass(frozen=True)
class FlatProfile(TerrainProfile):
    """A level floor at constant height.

    Attributes:
        level: the floor height [m]; 0 puts d0 at 0, as on the reference floor.
    """

    level: float = 0.0

    def __post_init__(self) -> None:
        """Check the level."""
        object.__setattr__(self, "level", check_finite("level", self.level))

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        return np.full_like(s, self.level if order == 0 else 0.0)
