"""A step in the floor (a plate edge, a cable cover), smoothed over a width."""

from __future__ import annotations

from dataclasses import dataclass

from wmm.exceptions import check_finite, check_positive
from wmm.terrain._smoothstep import MAX_SLOPE, smoothstep
from wmm.terrain.profile import FloatArray, TerrainProfile


@dataclass(frozen=True)
class StepProfile(TerrainProfile):
    """A change of floor level by ``rise``, centred at ``at`` and spread over ``width``.

    A true step has no slope (its derivative is a Dirac) and a wheel does not
    follow it anyway: a wheel of radius r rolls over a step edge along an arc about
    sqrt(2 r h) long. So the step is a septic smoothstep (C3: slope, curvature and
    third derivative continuous) rising over ``[at - width/2, at + width/2]``; its
    steepest slope is ``35/16 * rise / width``. For a 25 mm wheel on a 5 mm step,
    sqrt(2 r h) is about 16 mm, a fair width.

    Attributes:
        rise: the step's height, the level change [m]; negative for a step down.
        at: centre of the step [m of travel].
        width: distance over which the level changes [m], > 0.
    """

    rise: float
    at: float = 0.0
    width: float = 0.02

    def __post_init__(self) -> None:
        """Check the step."""
        object.__setattr__(self, "rise", check_finite("rise", self.rise))
        object.__setattr__(self, "at", check_finite("at", self.at))
        object.__setattr__(self, "width", check_positive("width", self.width))

    @property
    def max_slope(self) -> float:
        """Steepest |df/ds| [-], at the centre."""
        return MAX_SLOPE * abs(self.rise) / self.width

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        x = (s - self.at) / self.width + 0.5
        return self.rise / self.width**order * smoothstep(x, order)
