"""Estimating the floor under the axle from the measured pitch and the travelled distance.

Two step-wise estimators, both fed the tilt sensor's pitch and the odometry's
travel at each control step:

- :class:`IntegratingEstimator`, the thesis's (2.4) in our signs: the pitch is
  taken as the slope at the axle, ``d(s) = d(s - ds) - sin(theta1) ds``. Under the
  two-contact geometry the pitch is the chord over the caster offset c, so the
  estimate is the floor smoothed over c and delayed by c/2 (a 0.5 m period floor
  is attenuated by sinc(pi c / P) = 0.76 and lagged 72 deg with c = 0.2 m).
- :class:`ChordEstimator`, which inverts the two-contact geometry:
  ``f(s) = f(s - c) + c tan(-theta1)``, with the heights over the last c of travel
  kept in a buffer. It is exact for an ideal sensor, but the tilt only sees
  ``f(s) - f(s - c)``: a c-periodic floor component is invisible, so an error in
  the assumed floor behind the start (flat by default) repeats with period c
  forever, and sensor noise accumulates as a random walk (each chord adds
  ``c * noise``), where the integrator adds only ``ds * noise``.

A constant bias b in the pitch makes both drift by ``-sin(b)`` (integrator) or
``-tan(b)`` (chord) metres per metre travelled. Both estimate the rates for the
feed-forward by a first-order low-pass of the finite differences of their d0
estimate and of the measured pitch, of bandwidth ``rate_bandwidth``.

The chord estimator's noise grows as a random walk because each height is built
on one a chord back. Given a ``window`` [m] it reads ``f(s - c)`` as the mean of
the heights it kept within half a window of ``s - c`` (known on both sides, so the
mean is centred: no lag, a gain ``sinc(k window / 2) <= 1`` on a floor of
wavenumber k, 0.26 % for 0.02 m on a 0.5 m period, but compounded chord after
chord): each chord then builds on an average of many samples and the noise stays
bounded instead of growing as a random walk.
"""

from __future__ import annotations

import abc
import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from wmm.exceptions import ParameterError, check_finite, check_nonnegative, check_positive
from wmm.terrain.profile import TerrainProfile

#: Default bandwidth of the rate filters [Hz].
DEFAULT_RATE_BANDWIDTH = 2.0


@dataclass(frozen=True)
class TerrainEstimate:
    """What an estimator knows of the virtual joints after an update.

    Attributes:
        s: distance travelled [m].
        d0: estimated height of the platform centre C [m].
        theta1: pitch used [rad] (the measured one).
        d0_dot: estimated rate of d0 [m/s] (filtered difference).
        theta1_dot: estimated rate of theta1 [rad/s] (filtered difference).
    """

    s: float
    d0: float
    theta1: float
    d0_dot: float
    theta1_dot: float


class TerrainEstimator(abc.ABC):
    """Base of the step-wise estimators: travel bookkeeping and rate filters."""

    def __init__(
        self,
        *,
        initial_height: float = 0.0,
        rate_bandwidth: float | None = DEFAULT_RATE_BANDWIDTH,
    ) -> None:
        """Configure the estimator; it starts at s = 0.

        Args:
            initial_height: d0 at the start [m].
            rate_bandwidth: -3 dB frequency of the rate filters [Hz]; ``None``
                for raw differences (noisy).
        """
        self.initial_height = check_finite("initial_height", initial_height)
        self.rate_bandwidth = (
            None if rate_bandwidth is None else check_positive("rate_bandwidth", rate_bandwidth)
        )
        self.reset()

    def reset(self) -> None:
        """Go back to the start: s = 0, d0 = initial height, rates 0."""
        self._estimate = TerrainEstimate(0.0, self.initial_height, math.nan, 0.0, 0.0)

    @property
    def estimate(self) -> TerrainEstimate:
        """The latest estimate."""
        return self._estimate

    def update(self, tilt_measured: float, ds: float, dt: float) -> TerrainEstimate:
        """Take in one step: the measured pitch after travelling ``ds`` in ``dt``.

        Args:
            tilt_measured: pitch from the tilt sensor at the new position [rad].
            ds: distance travelled since the last update [m] (0 on the first call
                gives the estimate at the start).
            dt: time since the last update [s], >= 0 (0 leaves the rates as they are).

        Returns:
            The new estimate (also kept in :attr:`estimate`).
        """
        tilt = check_finite("tilt_measured", tilt_measured)
        ds = check_finite("ds", ds)
        dt = check_nonnegative("dt", dt)
        previous = self._estimate
        s = previous.s + ds
        d0 = self._height(tilt, s, ds)
        d0_dot, theta1_dot = previous.d0_dot, previous.theta1_dot
        if dt > 0.0:
            gain = (
                1.0 if self.rate_bandwidth is None else -math.expm1(-2.0 * math.pi * self.rate_bandwidth * dt)
            )
            d0_dot += gain * ((d0 - previous.d0) / dt - d0_dot)
            if not math.isnan(previous.theta1):
                theta1_dot += gain * ((tilt - previous.theta1) / dt - theta1_dot)
        self._estimate = TerrainEstimate(s, d0, tilt, d0_dot, theta1_dot)
        return self._estimate

    @abc.abstractmethod
    def _height(self, tilt: float, s: float, ds: float) -> float:
        """Return the estimated d0 [m] at the new position ``s`` [m] after a step ``ds``."""


class IntegratingEstimator(TerrainEstimator):
    """The thesis's (2.4): integrate the pitch as the slope, ``d(s) = d(s - ds) - sin(theta1) ds``.

    The step uses the trapezoid rule on ``sin(theta1)`` between the previous and
    the new pitch (the first step the new pitch alone). Works for any sign of ds.
    """

    def _height(self, tilt: float, s: float, ds: float) -> float:
        previous = self._estimate
        if math.isnan(previous.theta1):
            return previous.d0 - math.sin(tilt) * ds
        return previous.d0 - 0.5 * (math.sin(previous.theta1) + math.sin(tilt)) * ds


class ChordEstimator(TerrainEstimator):
    """Invert the two-contact geometry: ``f(s) = f(s - c) + c tan(-theta1)``.

    The heights over the last c of travel are buffered; ``f(s - c)`` is linearly
    interpolated in them. Forward travel only, in steps of at most c.
    """

    def __init__(
        self,
        caster_offset: float = 0.20,
        *,
        behind: TerrainProfile | None = None,
        initial_height: float = 0.0,
        initial_slope: float = 0.0,
        rate_bandwidth: float | None = DEFAULT_RATE_BANDWIDTH,
        n_behind: int = 64,
        window: float | None = None,
    ) -> None:
        """Configure the estimator.

        Args:
            caster_offset: c, axle to caster contact [m], > 0.
            behind: the floor under the platform at the start, on [-c, 0] (and
                half a window further back), if known; default the straight line
                through ``initial_height`` at ``initial_slope``.
            initial_height: d0 at the start [m] when ``behind`` is not given.
            initial_slope: the floor's slope df/ds under the platform at the start
                [-] when ``behind`` is not given (``tan(-theta1)``: the chord the
                first tilt reading says; 0: flat).
            rate_bandwidth: -3 dB frequency of the rate filters [Hz], or ``None``.
            n_behind: samples of ``behind`` over [-c, 0].
            window: width [m], in (0, c), of the centred mean that reads
                ``f(s - c)`` from the kept heights; None to interpolate them.
        """
        self.caster_offset = check_positive("caster_offset", caster_offset)
        if behind is not None and not isinstance(behind, TerrainProfile):
            raise ParameterError("behind", behind, "a TerrainProfile or None")
        if not (isinstance(n_behind, int) and n_behind >= 2):
            raise ParameterError("n_behind", n_behind, "an integer >= 2")
        self.behind = behind
        self.n_behind = n_behind
        if window is not None and not 0.0 < window < self.caster_offset:
            raise ParameterError("window", window, f"a width in (0, {self.caster_offset:g}) m or None")
        self.window = window
        self.initial_slope = check_finite("initial_slope", initial_slope)
        if behind is not None:
            initial_height = behind.height(0.0)
        super().__init__(initial_height=initial_height, rate_bandwidth=rate_bandwidth)

    def reset(self) -> None:
        """Go back to the start, with the floor behind as assumed."""
        super().reset()
        half = 0.0 if self.window is None else 0.5 * self.window  # the mean reaches half a window further
        positions = np.linspace(-self.caster_offset - half, 0.0, self.n_behind)
        if self.behind is None:
            heights = self.initial_height + self.initial_slope * positions
        else:
            heights = self.behind.height(positions)
        self._history: deque[tuple[float, float]] = deque(
            zip(positions.tolist(), heights.tolist(), strict=True)
        )

    def _height(self, tilt: float, s: float, ds: float) -> float:
        if not 0.0 <= ds <= self.caster_offset:
            raise ParameterError(
                "ds", ds, f"a forward step in [0, {self.caster_offset:g}] m (the caster offset)"
            )
        history = self._history
        target = s - self.caster_offset
        half = 0.0 if self.window is None else 0.5 * self.window
        while len(history) > 2 and history[1][0] <= target - half:
            history.popleft()
        inside = [f for x, f in history if abs(x - target) <= half] if half else []
        if inside:
            behind = math.fsum(inside) / len(inside)
        else:
            (s_a, f_a), (s_b, f_b) = history[0], history[1]
            weight = 0.0 if s_b == s_a else (target - s_a) / (s_b - s_a)
            behind = f_a + weight * (f_b - f_a)
        height = behind + self.caster_offset * math.tan(-tilt)
        if ds == 0.0:
            history[-1] = (s, height)
        else:
            history.append((s, height))
        return height
