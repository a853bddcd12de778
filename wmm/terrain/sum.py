"""A profile made of others: heights (and so all derivatives) add."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wmm.exceptions import ParameterError
from wmm.terrain.profile import FloatArray, TerrainProfile


@dataclass(frozen=True)
class SumProfile(TerrainProfile):
    """The sum of profiles, e.g. a ramp with a random floor texture on it.

    Attributes:
        terms: the profiles added, at least one. Nested sums are flattened.
    """

    terms: tuple[TerrainProfile, ...]

    def __post_init__(self) -> None:
        """Check and flatten the terms."""
        flat: list[TerrainProfile] = []
        for index, term in enumerate(self.terms):
            if isinstance(term, SumProfile):
                flat.extend(term.terms)
            elif isinstance(term, TerrainProfile):
                flat.append(term)
            else:
                raise ParameterError(f"terms[{index}]", term, "a TerrainProfile")
        if not flat:
            raise ParameterError("terms", self.terms, "at least one TerrainProfile")
        object.__setattr__(self, "terms", tuple(flat))

    @property
    def domain(self) -> tuple[float, float]:
        """Intersection of the terms' domains [m]."""
        lows, highs = zip(*(term.domain for term in self.terms), strict=True)
        return (max(lows), min(highs))

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        total = np.zeros_like(s)
        for term in self.terms:
            total += term._derivative(s, order)
        return total
