"""A low-lag tracker of a signal over the travelled distance and of its slope.

The terrain feed-forward needs the rates of d0 and theta1, ``d0dot = (dd0/ds) v``,
from noisy samples. A first-order low-pass of the finite differences lags: on a
floor of wavenumber k it is wrong by about ``k / k_c`` of the rate (10 % for a
0.5 m period under a 2 Hz filter at 0.1 m/s). :class:`SlopeTracker` is a
critically damped alpha-beta (g-h) filter over the travel s with both poles at
``exp(-k_c ds)``. It returns the position estimate and the slope of that estimate
(its own slope state plus the correction spread over the step), whose error on a
sinusoid is second order, about ``(k / k_c)^2`` (1 % at k_c = 10 k), while the
white measurement noise passes with a gain of about ``2 k_c ds``.

Working over s rather than t makes the slope independent of the speed: the rate
is the slope times the speed being commanded, and a standing platform keeps its
estimate (a step ds = 0 changes nothing).
"""

from __future__ import annotations

import math

from wmm.exceptions import check_finite, check_positive


class SlopeTracker:
    """Track ``x(s)`` and ``dx/ds`` from samples taken along the travel.

    Args:
        wavenumber: k_c, the double pole of the filter [rad/m] (``2 pi`` over the
            shortest wavelength followed well), > 0.
    """

    def __init__(self, wavenumber: float) -> None:
        self.wavenumber = check_positive("wavenumber", wavenumber)
        self.reset()

    def reset(self) -> None:
        """Forget everything: the next sample starts the track with a zero slope."""
        self.value = math.nan  # estimate of x [unit of x]
        self.slope = 0.0  # the filter's slope state [unit of x / m]
        self.rate_of_estimate = 0.0  # slope of the estimate over the last step [unit / m]

    def update(self, measured: float, ds: float) -> float:
        """Take a sample after a step ``ds`` and return the slope estimate.

        Args:
            measured: the sample of x.
            ds: travel since the previous sample [m]; the first sample starts the
                track, and a step of 0 leaves the estimate as it is. Negative steps
                are taken backwards (the poles use ``|ds|``).

        Returns:
            ``dx/ds`` estimated at the new position [unit of x / m].
        """
        z = check_finite("measured", measured)
        ds = check_finite("ds", ds)
        if math.isnan(self.value):
            self.value = z
            return self.rate_of_estimate
        if ds == 0.0:
            return self.rate_of_estimate
        one_minus_pole = -math.expm1(-self.wavenumber * abs(ds))
        g = one_minus_pole * (2.0 - one_minus_pole)  # 1 - pole^2
        h = one_minus_pole * one_minus_pole  # (1 - pole)^2
        predicted = self.value + self.slope * ds
        residual = z - predicted
        self.value = predicted + g * residual
        self.slope += h * residual / ds
        self.rate_of_estimate = self.slope + g * residual / ds
        return self.rate_of_estimate
