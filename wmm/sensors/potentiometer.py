"""A potentiometer read through the DSP's ADC: the joint angles of the arm (thesis 3.1, 4.2).

Each revolute joint of the prototype carries a rotary potentiometer; the
TMS320LF2407 reads it with its 10-bit ADC (3.4). The model, in the signal's order:

1. white Gaussian noise of ``noise_std`` (wiper noise, electrical noise of the
   circuit: "disturbances from the electronic circuit", 4.2), seeded;
2. clipping to the potentiometer's span ``[low, high]`` (the wiper's travel);
3. the ADC: rounding to one of ``2**bits`` codes over the span,
   ``LSB = (high - low) / (2**bits - 1)``; ``bits=None`` leaves it continuous.

The default span, 340 deg centred on 0 (a common single-turn pot), and 10 bits
give an LSB of 0.33 deg. The same class reads the linear potentiometers of the
roller sensor (:mod:`wmm.sensors.rollers`), with a span in metres.
"""

from __future__ import annotations

import math

import numpy as np

from wmm.exceptions import ParameterError, check_finite, check_nonnegative

#: The TMS320LF2407's ADC resolution (3.4) [bits].
DSP_ADC_BITS = 10
#: Assumed span of a joint's rotary potentiometer: 340 deg centred on 0 [rad].
JOINT_SPAN = (-math.radians(170.0), math.radians(170.0))


def check_bits(bits: int | None) -> int | None:
    """Return an ADC resolution (None or a whole number of bits in 1..32), or raise ParameterError."""
    if bits is None:
        return None
    if isinstance(bits, bool) or not isinstance(bits, int) or not 1 <= bits <= 32:
        raise ParameterError("bits", bits, "None or a whole number of ADC bits in 1..32")
    return bits


class Potentiometer:
    """A seeded potentiometer on an ADC channel.

    Args:
        span: ``(low, high)`` the wiper can read [rad or m], low < high.
        bits: the ADC's resolution [bits], or None for no quantisation.
        noise_std: noise [rad or m rms], >= 0, added before the ADC.
        seed: seed of the noise (``numpy.random.default_rng``); None is not reproducible.
    """

    def __init__(
        self,
        span: tuple[float, float] = JOINT_SPAN,
        bits: int | None = DSP_ADC_BITS,
        noise_std: float = 0.0,
        seed: int | None = 0,
    ) -> None:
        low, high = (check_finite(f"span[{k}]", x) for k, x in enumerate(span))
        if not low < high:
            raise ParameterError("span", span, "(low, high) with low < high")
        self.low, self.high = low, high
        self.bits = check_bits(bits)
        self.noise_std = check_nonnegative("noise_std", noise_std)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
            raise ParameterError("seed", seed, "an integer or None")
        self.seed = seed
        self.reset()

    @property
    def lsb(self) -> float:
        """One ADC code [rad or m]; 0 without quantisation."""
        return 0.0 if self.bits is None else (self.high - self.low) / (2**self.bits - 1)

    def reset(self) -> None:
        """Restart the noise from the seed."""
        self._rng = np.random.default_rng(self.seed)

    def measure(self, value: float) -> float:
        """The reading of the true ``value`` [rad or m]: noise, clipping, ADC."""
        if self.noise_std > 0.0:
            value += self.noise_std * float(self._rng.standard_normal())
        value = min(max(value, self.low), self.high)
        if self.bits is not None:
            lsb = self.lsb
            value = self.low + lsb * round((value - self.low) / lsb)
        return value

    def saturates(self, value: float) -> bool:
        """True if the true ``value`` lies outside the span (the reading is clipped)."""
        return not self.low <= value <= self.high
