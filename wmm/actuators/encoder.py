"""An incremental optical encoder read as the thesis's DSP reads it (3.2).

The servo counts the rising edges of one channel during each sampling period T and
converts them to a speed (3.2)::

    S = (counts / P) / T * 60            [rpm]

with P the pulses per revolution. The count is of whole edges: with the shaft at
angle theta, ``counts = floor(theta_k P / 2 pi) - floor(theta_{k-1} P / 2 pi)``, so the
estimate is the period's mean speed rounded to whole counts, off by less than one
count per period, ``2 pi / (P T)`` rad/s (12 rpm at P = 500 and T = 10 ms). The
direction comes from the phase of the second channel (signed counts). The thesis
does not give P; the default, 500 pulses per revolution, is a common value for the
optical encoders fitted to 15 W DC motors (HEDS-5500 class). Set P to 4x that for
quadrature (x4) counting.
"""

from __future__ import annotations

import math

from wmm.exceptions import ParameterError, check_positive

#: Assumed pulses per revolution (the thesis gives none) [-].
DEFAULT_PULSES = 500


class Encoder:
    """Counts whole pulses of a shaft and turns them into a speed (3.2).

    Args:
        pulses_per_revolution: P [-], a positive integer.
        period: the counting period T [s] (the servo's sampling period).
    """

    def __init__(self, pulses_per_revolution: int = DEFAULT_PULSES, period: float = 0.01) -> None:
        if isinstance(pulses_per_revolution, bool) or not isinstance(pulses_per_revolution, int):
            raise ParameterError("pulses_per_revolution", pulses_per_revolution, "a whole number >= 1")
        if pulses_per_revolution < 1:
            raise ParameterError("pulses_per_revolution", pulses_per_revolution, "a whole number >= 1")
        self.pulses_per_revolution = pulses_per_revolution
        self.period = check_positive("period", period)
        self._per_radian = pulses_per_revolution / (2.0 * math.pi)
        self.reset()

    @property
    def resolution(self) -> float:
        """One count per period as a speed, ``2 pi / (P T)`` [rad/s]."""
        return 2.0 * math.pi / (self.pulses_per_revolution * self.period)

    def reset(self, angle: float = 0.0) -> None:
        """Start counting from the shaft angle ``angle`` [rad]."""
        self._count = math.floor(angle * self._per_radian)

    def count(self, angle: float) -> int:
        """Edges counted since the last call (signed), the shaft now at ``angle`` [rad]."""
        now = math.floor(angle * self._per_radian)
        counts, self._count = now - self._count, now
        return counts

    def speed(self, angle: float) -> float:
        """The speed estimate (3.2) [rad/s] over the period ending with the shaft at ``angle`` [rad]."""
        return self.count(angle) * self.resolution

    @staticmethod
    def rpm(counts: int, pulses_per_revolution: int, period: float) -> float:
        """The thesis's formula (3.2): ``S = (counts / P) / T * 60`` [rpm]."""
        return counts / pulses_per_revolution / period * 60.0
