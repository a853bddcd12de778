"""An inclinometer on the platform: the pitch theta1 as a real tilt sensor reports it.

The sensor model, in the order the signal goes through it:

1. a first-order low-pass of the true pitch (the sensing element and its
   internal filter), bandwidth ``bandwidth`` [Hz], discretised exactly for an
   input held over each step;
2. sampling every ``sample_period`` [s], the output held between samples;
3. a constant ``bias`` [rad] and white Gaussian noise of ``noise_std`` [rad rms]
   added at each sample (the datasheet's output noise, after the filter);
4. quantisation to ``resolution`` [rad].

The defaults are those of a high-resolution MEMS inclinometer (the class of
Murata's SCL3300, whose datasheet quotes noise densities of the order of
0.001 deg/sqrt(Hz), a few thousandths of a degree rms in 10 Hz): 0.01 deg rms
noise (room for the platform's vibration), 0.01 deg resolution, 10 Hz bandwidth,
100 Hz output rate, no bias (a calibrated mounting). A mid-range sensor of
0.05 deg rms leaves about 1 mm of torch height error on the 5 mm / 0.5 m floor
instead of 0.3 mm (``tests/test_compensation.py``): the torch sits about 0.44 m
ahead of the pitch axis. Measuring range and cross-axis sensitivity are not modelled.

Randomness comes from ``numpy.random.default_rng(seed)``: two sensors with the
same seed fed the same input give the same output bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmm.exceptions import ParameterError, check_finite, check_nonnegative, check_positive

FloatArray = NDArray[np.float64]

DEFAULT_NOISE_STD = math.radians(0.01)  # [rad rms]
DEFAULT_RESOLUTION = math.radians(0.01)  # [rad]
DEFAULT_BANDWIDTH = 10.0  # [Hz]
DEFAULT_SAMPLE_PERIOD = 0.01  # [s]


class TiltSensor:
    """A stateful, seeded pitch sensor.

    Feed it the true pitch step by step with :meth:`measure`, or a whole series
    with :meth:`measure_series`; :meth:`reset` starts it over with its seed.
    """

    def __init__(
        self,
        noise_std: float = DEFAULT_NOISE_STD,
        bias: float = 0.0,
        bandwidth: float | None = DEFAULT_BANDWIDTH,
        sample_period: float = DEFAULT_SAMPLE_PERIOD,
        resolution: float = DEFAULT_RESOLUTION,
        seed: int | None = 0,
    ) -> None:
        """Configure the sensor.

        Args:
            noise_std: output noise [rad rms], >= 0.
            bias: constant offset added to every sample [rad].
            bandwidth: -3 dB frequency of the first-order low-pass [Hz], > 0;
                ``None`` for no filter.
            sample_period: time between samples [s], > 0.
            resolution: quantisation step [rad], >= 0 (0: no quantisation).
            seed: seed of the noise; ``None`` draws a fresh one (not reproducible).

        Raises:
            ParameterError: a value out of range.
        """
        self.noise_std = check_nonnegative("noise_std", noise_std)
        self.bias = check_finite("bias", bias)
        self.bandwidth = None if bandwidth is None else check_positive("bandwidth", bandwidth)
        self.sample_period = check_positive("sample_period", sample_period)
        self.resolution = check_nonnegative("resolution", resolution)
        if seed is not None and not isinstance(seed, (int, np.integer)):
            raise ParameterError("seed", seed, "an integer or None")
        self.seed = seed
        self.reset()

    @classmethod
    def ideal(cls, sample_period: float = DEFAULT_SAMPLE_PERIOD) -> TiltSensor:
        """Return a sensor that samples the true pitch: no filter, noise, bias or steps."""
        return cls(noise_std=0.0, bandwidth=None, sample_period=sample_period, resolution=0.0)

    @property
    def time_constant(self) -> float:
        """Time constant of the low-pass, ``1 / (2 pi bandwidth)`` [s]; 0 if none."""
        return 0.0 if self.bandwidth is None else 1.0 / (2.0 * math.pi * self.bandwidth)

    def reset(self) -> None:
        """Forget the past and restart the noise from the seed."""
        self._rng = np.random.default_rng(self.seed)
        self._time = 0.0  # [s] since the first measure
        self._next_sample = 0  # index of the next sample instant
        self._filtered: float | None = None  # low-pass state [rad]
        self._held = math.nan  # last sample [rad]

    def measure(self, theta1_true: float, dt: float) -> float:
        """Advance the sensor by ``dt`` with the true pitch and return its output.

        The first call starts the sensor at rest on ``theta1_true`` and takes a
        sample at once (``dt`` is then ignored). Later calls filter the input over
        ``dt`` and take a sample for each sample instant reached (one noise draw;
        only the last one is kept if several are skipped), else return the held one.

        Args:
            theta1_true: the true pitch at the end of the step [rad].
            dt: time since the previous call [s], >= 0.

        Returns:
            The sensor's current output [rad].
        """
        pitch = check_finite("theta1_true", theta1_true)
        if self._filtered is None:
            self._filtered = pitch
        else:
            dt = check_nonnegative("dt", dt)
            if self.bandwidth is None:
                self._filtered = pitch
            else:
                gain = -math.expm1(-dt / self.time_constant)
                self._filtered += gain * (pitch - self._filtered)
            self._time += dt
        tolerance = 1e-9 * self.sample_period
        if self._time + tolerance >= self._next_sample * self.sample_period:
            self._held = self._sample(self._filtered)
            self._next_sample = math.floor((self._time + tolerance) / self.sample_period) + 1
        return self._held

    def measure_series(self, t: ArrayLike, theta1: ArrayLike) -> FloatArray:
        """Measure a sampled pitch history, continuing from the sensor's state.

        Equivalent to calling :meth:`measure` at each ``t[i]`` with
        ``dt = t[i] - t[i - 1]`` (the first one starts the sensor).

        Args:
            t: increasing times [s].
            theta1: true pitch at those times [rad].

        Returns:
            The outputs at ``t`` [rad].
        """
        times = np.asarray(t, dtype=np.float64).ravel()
        pitches = np.asarray(theta1, dtype=np.float64).ravel()
        if times.shape != pitches.shape:
            raise ParameterError("theta1", pitches.shape, f"one pitch per time ({times.size})")
        steps = np.diff(times, prepend=times[:1])
        if times.size and (not np.isfinite(times).all() or (steps < 0.0).any()):
            raise ParameterError("t", "not increasing", "finite, non-decreasing times [s]")
        return np.array([self.measure(p, dt) for p, dt in zip(pitches, steps, strict=True)])

    def _sample(self, value: float) -> float:
        """Return one sample of the filtered pitch: bias, noise, quantisation."""
        noisy = value + self.bias + self.noise_std * float(self._rng.standard_normal())
        if self.resolution > 0.0:
            noisy = self.resolution * round(noisy / self.resolution)
        return noisy
