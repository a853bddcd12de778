"""The thesis's Lyapunov velocity law (3.5 to 3.8, the sign of 3.8 fixed), continuous and sampled.

With the static motor ``w = K V`` (3.3), ``wdot = K u`` and ``u = Vdot`` (3.4), the
speed error ``eps = w - w_r`` obeys ``epsdot = K u - wdot_r`` (3.5). Choosing
``K u - wdot_r = -K1 eps`` (3.6) gives ``epsdot = -K1 eps`` (3.7), so::

    u = Vdot = (wdot_r - K1 eps) / K                                  (3.8, fixed)

(the thesis prints ``-wdot_r``; (3.6) gives ``+wdot_r``). In continuous time the error
is ``eps(0) exp(-K1 t)``: with K1 = 30 1/s a step is within 1 % at
``ln(100) / 30 = 0.154 s`` and within 0.5 % at 0.177 s, the thesis's "about 0.18 s".

**Sampled at a period T** (the DSP holds the duty, hence V, over each period), the
speed during period k is ``K V_{k+1}`` with ``V_{k+1} = V_k + u_k T``, and the error
measured at the next sample is ``eps_{k+1} = eps_k + K u_k T - (w_r,{k+1} - w_r,k)``.

- *Exact* discretisation: replace K1 by ``K1_T = (1 - exp(-K1 T)) / T`` and the
  reference rate by its increment over the period, ``u_k = (dw_r,k / T - K1_T eps_k) / K``.
  Then ``eps_{k+1} = exp(-K1 T) eps_k``: the sampled error equals the continuous one at
  every sample, for any T.
- *Euler*: ``u_k = (wdot_r - K1 eps_k) / K`` as printed, so
  ``eps_{k+1} = (1 - K1 T) eps_k``. At T = 10 ms and K1 = 30 the factor is 0.70 instead
  of ``exp(-0.3) = 0.741``: the sampled loop converges *faster* than the law it
  implements (by the factor ``ln(1 - K1 T) / (-K1 T)``, 1.19 here), overshoots the
  continuous design, and stops being the design altogether as ``K1 T`` grows: it
  oscillates for ``K1 T > 1`` (the factor goes negative) and diverges for ``K1 T > 2``,
  while the exact law stays a well-damped, non-oscillating loop (dead-beat as
  ``K1 T -> infinity``). At the thesis's 10 ms the difference is a 4 % per-sample
  discrepancy that compounds: after 0.1 s the Euler loop has 2.8 % of a step
  left where the design (and the exact law) has 5.0 %.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from wmm.exceptions import ParameterError, check_positive

Discretisation = Literal["exact", "euler"]
#: The thesis's gain of Fig. 3-9 [1/s].
THESIS_LOOP_GAIN = 30.0


@dataclass(frozen=True)
class VelocityLoop:
    """The velocity law (3.8) for a motor of gain K, continuous (period None) or sampled.

    Attributes:
        motor_gain: K, speed per volt [rad/s/V] at the shaft the loop controls (K / N
            at a gearbox's output).
        gain: K1, the error's decay rate [1/s] (3.6), > 0.
        period: the sampling period T [s], or None for the continuous law.
        discretisation: ``"exact"`` or ``"euler"`` (ignored when continuous).
    """

    motor_gain: float
    gain: float = THESIS_LOOP_GAIN
    period: float | None = None
    discretisation: Discretisation = "exact"

    def __post_init__(self) -> None:
        object.__setattr__(self, "motor_gain", check_positive("motor_gain", self.motor_gain))
        object.__setattr__(self, "gain", check_positive("K1 (gain)", self.gain))
        if self.period is not None:
            object.__setattr__(self, "period", check_positive("period", self.period))
        if self.discretisation not in ("exact", "euler"):
            raise ParameterError("discretisation", self.discretisation, "'exact' or 'euler'")

    @property
    def effective_gain(self) -> float:
        """The gain the sampled law uses [1/s]: K1, or ``(1 - exp(-K1 T)) / T`` when exact."""
        if self.period is None or self.discretisation == "euler":
            return self.gain
        return -math.expm1(-self.gain * self.period) / self.period

    @property
    def decay_per_sample(self) -> float:
        """``eps_{k+1} / eps_k`` for a held reference: ``exp(-K1 T)`` (exact), ``1 - K1 T`` (Euler)."""
        if self.period is None:
            raise ParameterError("period", None, "a sampled loop (period > 0) for a per-sample decay")
        return 1.0 - self.effective_gain * self.period

    @property
    def lag(self) -> float:
        """How far the speed lags a reference ramp in steady state [s].

        ``1 / K1`` in continuous time; sampled, ``T a / (1 - a)`` with ``a`` the
        decay per sample (``1/K1 - T/2`` to first order for the exact law).
        """
        if self.period is None:
            return 1.0 / self.gain
        a = self.decay_per_sample
        return self.period * a / (1.0 - a)

    def voltage_rate(self, speed: float, reference: float, reference_rate: float = 0.0) -> float:
        """The law (3.8): ``u = Vdot = (wdot_r - K1 eps) / K`` [V/s], with K1 the effective gain.

        Args:
            speed: measured speed w [rad/s].
            reference: reference speed w_r [rad/s].
            reference_rate: wdot_r [rad/s^2]; sampled, the reference's increment over
                the coming period divided by T (0 for a held reference).
        """
        return (reference_rate - self.effective_gain * (speed - reference)) / self.motor_gain

    def continuous_error(self, t: float, initial_error: float) -> float:
        """The continuous closed loop's error ``eps(0) exp(-K1 t)`` (3.7) [rad/s] at time t [s]."""
        return initial_error * math.exp(-self.gain * t)

    def settling_time(self, band: float) -> float:
        """Time [s] for the continuous error to fall to ``band`` of its start (e.g. 0.01)."""
        if not 0.0 < band < 1.0:
            raise ParameterError("band", band, "a fraction in (0, 1)")
        return -math.log(band) / self.gain
