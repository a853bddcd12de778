"""A floor made of sinusoids with any amplitudes, periods and phases."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from wmm.exceptions import ParameterError
from wmm.terrain.profile import FloatArray, TerrainProfile, as_float_tuple

#: Points evaluated per block, to bound the (points x terms) temporaries.
_BLOCK = 1 << 15


@dataclass(frozen=True, init=False)
class SineProfile(TerrainProfile):
    """A sum of sinusoids ``f(s) = sum_k A_k sin(2 pi s / P_k + phi_k)``.

    With the default phase 0 each term starts at height 0 and rises: the
    platform starts climbing, so theta1 starts negative.

    Attributes:
        amplitudes: A_k [m], >= 0 (half the peak-to-peak height).
        periods: P_k [m of travel], > 0.
        phases: phi_k [rad].
    """

    amplitudes: tuple[float, ...]
    periods: tuple[float, ...]
    phases: tuple[float, ...]
    _wavenumbers: FloatArray = field(repr=False, compare=False)

    def __init__(self, amplitudes: ArrayLike, periods: ArrayLike, phases: ArrayLike | None = None) -> None:
        """Check and store the terms.

        Args:
            amplitudes: one amplitude [m] per term, or a single number.
            periods: one period [m] per term, as many as ``amplitudes``.
            phases: one phase [rad] per term; default all 0.

        Raises:
            ParameterError: a negative amplitude, a period not > 0, a non-finite
                value, or lists of different lengths.
        """
        amplitude_values = as_float_tuple("amplitudes", amplitudes)
        period_values = as_float_tuple("periods", periods)
        phase_values = (0.0,) * len(amplitude_values) if phases is None else as_float_tuple("phases", phases)
        for index, value in enumerate(amplitude_values):
            if value < 0.0:
                raise ParameterError(f"amplitudes[{index}]", value, "an amplitude >= 0 [m]")
        for index, value in enumerate(period_values):
            if value <= 0.0:
                raise ParameterError(f"periods[{index}]", value, "a period > 0 [m]")
        n_terms = len(amplitude_values)
        for name, values in (("periods", period_values), ("phases", phase_values)):
            if len(values) != n_terms:
                raise ParameterError(name, values, f"{n_terms} values, one per amplitude")
        object.__setattr__(self, "amplitudes", amplitude_values)
        object.__setattr__(self, "periods", period_values)
        object.__setattr__(self, "phases", phase_values)
        wavenumbers = 2.0 * math.pi / np.array(period_values, dtype=np.float64)
        object.__setattr__(self, "_wavenumbers", wavenumbers)

    @property
    def peak_to_peak(self) -> float:
        """Upper bound of max f - min f [m]: twice the sum of amplitudes."""
        return 2.0 * math.fsum(self.amplitudes)

    @property
    def max_slope(self) -> float:
        """Upper bound of |df/ds| [-]: sum of 2 pi A_k / P_k."""
        return float(np.sum(np.array(self.amplitudes) * self._wavenumbers))

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        # d^n/ds^n A sin(k s + phi) = A k^n sin(k s + phi + n pi / 2)
        gains = np.array(self.amplitudes) * self._wavenumbers**order
        offsets = np.array(self.phases) + order * math.pi / 2.0
        flat = s.ravel()
        out = np.empty_like(flat)
        for start in range(0, flat.size, _BLOCK):
            block = flat[start : start + _BLOCK]
            out[start : start + _BLOCK] = np.sin(np.outer(block, self._wavenumbers) + offsets) @ gains
        return out.reshape(s.shape)
