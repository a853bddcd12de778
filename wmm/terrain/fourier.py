"""The thesis's floor: a finite Fourier series of period L (2.3)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.terrain.profile import FloatArray, TerrainProfile, as_float_tuple


@dataclass(frozen=True, init=False)
class FourierProfile(TerrainProfile):
    """A periodic floor ``f(x) = a0/L + (2/L) sum_s (a_s cos c_s x + b_s sin c_s x)`` (2.3).

    With ``c_s = 2 s pi / L`` for ``s = 1 .. n``, ``a_s = int_0^L f cos(c_s x) dx``
    and ``b_s = int_0^L f sin(c_s x) dx``. The coefficients are integrals of a
    height over a distance, so they are in m^2; ``a0 / L`` is the mean height.

    Attributes:
        length: the period L [m].
        a0: the mean height times L [m^2].
        a: cosine coefficients a_1 .. a_n [m^2].
        b: sine coefficients b_1 .. b_n [m^2], as many as ``a``.
    """

    length: float
    a0: float
    a: tuple[float, ...]
    b: tuple[float, ...]
    _coefficients: NDArray[np.complex128] = field(repr=False, compare=False)

    def __init__(self, length: float, a0: float = 0.0, a: ArrayLike = (), b: ArrayLike = ()) -> None:
        """Check and store the series.

        Args:
            length: the period L [m], > 0.
            a0: the mean height times L [m^2].
            a: cosine coefficients a_1 .. a_n [m^2].
            b: sine coefficients b_1 .. b_n [m^2], as many as ``a``.

        Raises:
            ParameterError: a period not > 0, a non-finite coefficient, or ``a``
                and ``b`` of different lengths.
        """
        object.__setattr__(self, "length", check_positive("length", length))
        object.__setattr__(self, "a0", check_finite("a0", a0))
        cosines = as_float_tuple("a", a)
        sines = as_float_tuple("b", b)
        if len(cosines) != len(sines):
            raise ParameterError("b", b, f"as many coefficients as a ({len(cosines)})")
        object.__setattr__(self, "a", cosines)
        object.__setattr__(self, "b", sines)
        # a cos(theta) + b sin(theta) = Re((a - i b) exp(i theta))
        complex_coefficients = (2.0 / self.length) * (np.array(cosines) - 1j * np.array(sines))
        object.__setattr__(self, "_coefficients", complex_coefficients.astype(np.complex128))

    @property
    def n_terms(self) -> int:
        """Number of harmonics n."""
        return len(self.a)

    @property
    def fundamental(self) -> float:
        """Angular spatial frequency ``c_1 = 2 pi / L`` [rad/m]."""
        return 2.0 * math.pi / self.length

    @classmethod
    def from_samples(cls, x: ArrayLike, f: ArrayLike, length: float, n_terms: int) -> FourierProfile:
        """Fit the series to heights sampled uniformly over one period.

        The integrals of (2.3) are taken with the trapezoid rule over the period,
        which for periodic samples is the discrete Fourier transform: the result is
        exact (to round-off) for a floor with harmonics up to ``n_terms`` only.

        Args:
            x: sample positions [m], uniformly spaced by ``length / N`` over one
                period; the closing sample at ``x[0] + length`` may be included
                (it is then dropped, as the period repeats it).
            f: heights at ``x`` [m].
            length: the period L [m].
            n_terms: harmonics to keep, fewer than half the samples per period.

        Raises:
            ParameterError: samples not uniform over one period, not finite, or
                ``n_terms`` beyond the Nyquist limit.
        """
        length = check_positive("length", length)
        positions = np.asarray(as_float_tuple("x", x))
        heights = np.asarray(as_float_tuple("f", f))
        if positions.shape != heights.shape:
            raise ParameterError("f", heights.shape, f"as many samples as x ({positions.size})")
        n_samples = positions.size
        if n_samples >= 2 and math.isclose(positions[-1] - positions[0], length, rel_tol=1e-9, abs_tol=1e-12):
            positions, heights = positions[:-1], heights[:-1]
            n_samples -= 1
        spacing = length / max(n_samples, 1)
        if n_samples < 3 or not np.allclose(np.diff(positions), spacing, rtol=1e-9, atol=1e-12 * length):
            raise ParameterError(
                "x", f"{n_samples} samples", f"at least 3 samples spaced {spacing:g} m over L"
            )
        if not (isinstance(n_terms, int) and 0 <= n_terms < n_samples / 2):
            raise ParameterError(
                "n_terms",
                n_terms,
                f"an integer from 0 to {(n_samples - 1) // 2} for {n_samples} samples per period",
            )
        spectrum = np.fft.rfft(heights)[: n_terms + 1]
        orders = np.arange(n_terms + 1)
        # sum_k f_k exp(-i c_s x_k), with x_k = x_0 + k L / N
        spectrum = spectrum * np.exp(-2j * math.pi * orders * positions[0] / length)
        integrals = spacing * spectrum
        return cls(
            length=length,
            a0=float(integrals[0].real),
            a=tuple(integrals[1:].real.tolist()),
            b=tuple((-integrals[1:].imag).tolist()),
        )

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        constant = self.a0 / self.length if order == 0 else 0.0
        if not self.n_terms:
            return np.full_like(s, constant)
        harmonics = np.arange(1, self.n_terms + 1)
        # d^n/dx^n exp(i k c1 x) = (i k c1)^n exp(i k c1 x)
        coefficients = self._coefficients * (1j * harmonics * self.fundamental) ** order
        return harmonic_sum(self.fundamental * s, coefficients) + constant


def harmonic_sum(theta: FloatArray, coefficients: NDArray[np.complex128]) -> FloatArray:
    """Return ``Re(sum_k C_k exp(i k theta))`` for ``k = 1 .. n`` by Horner's rule.

    On the unit circle Horner's rule is stable (error about n * eps * sum |C_k|)
    and needs one complex exponential per point instead of one per term.

    Args:
        theta: phases [rad], any shape.
        coefficients: C_1 .. C_n, at least one.
    """
    unit = np.exp(1j * theta.ravel())
    total = np.full(unit.shape, coefficients[-1], dtype=np.complex128)
    for coefficient in coefficients[-2::-1]:
        total *= unit
        total += coefficient
    total *= unit
    return total.real.reshape(theta.shape)
