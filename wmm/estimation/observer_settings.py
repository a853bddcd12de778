"""The figures the terrain observer works with: its sensors' datasheet noise and its priors.

The filter knows its sensors only through their datasheets (noise, delay,
range, the residual biases one should expect after calibration), never through
the biases a particular unit has: :meth:`ObserverSettings.for_sensors` reads
those figures from sensor models, and nothing else.

Calibration, before the platform moves. The tilt bias: read the tilt, turn the
platform half a turn on the spot about the axle's midpoint, read again; the
floor's slope changes sign, the bias does not, so the bias is the mean of the
two readings. What remains is the floor under the contacts not being the same
after the turn (the caster lands elsewhere) and the sensor's noise and
repeatability: we take 0.004 deg (the issue's figure; 0.07 mm of height per
metre of travel). The gyro and accelerometer biases: their means at rest, leaving
about their in-run bias stability.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.sensors.height_sensor import TorchHeightSensor
from wmm.sensors.imu import Imu
from wmm.sensors.tilt import TiltSensor

DEG = math.pi / 180.0
#: Residual tilt bias after the reversal calibration, one standard deviation [rad].
RESIDUAL_TILT_BIAS = 0.004 * DEG
_DEFAULT_IMU = Imu(seed=0)
#: An ideal sensor is taken to have this fraction of the default noise, to keep the filter regular.
IDEAL_FRACTION = 0.1
_POSITIVE = {
    "caster_offset",
    "knot_spacing",
    "margin",
    "slope_walk",
    "initial_height_std",
    "initial_slope_std",
    "tilt_range",
    "gyro_range",
    "accel_range",
    "gate",
    "max_height_std",
    "height_period",
}


@dataclass(frozen=True)
class ObserverSettings:
    """Geometry, priors and sensor figures of :class:`~wmm.estimation.observer.TerrainObserver`.

    Attributes:
        caster_offset: axle to caster contact c [m].
        knot_spacing: distance between the spline's knots [m].
        margin: knots kept behind the caster's contact, for delayed readings [m].
        slope_walk: intensity of the floor's slope random walk [rad/sqrt(m)].
        initial_height_std: prior of the floor's level at the start [m].
        initial_slope_std: prior of the floor's slope at the start [rad].
        tilt_noise_std: tilt noise [rad rms]; tilt_resolution: its step [rad].
        tilt_latency: the tilt's delay (its low-pass's time constant) [s].
        tilt_bias_std: residual tilt bias after calibration [rad].
        tilt_range: tilt readings at or beyond it are refused [rad].
        gyro_noise_std: one gyro sample [rad/s rms]; gyro_bias_std [rad/s]; gyro_range [rad/s].
        accel_noise_std: one accelerometer sample [m/s^2 rms]; accel_bias_std; accel_range [m/s^2].
        height_noise_std: the torch height sensor's noise [m rms] (0: none fitted).
        height_latency: its delay [s].
        height_period: the time between its readings [s] (none for longer: a dropout).
        gate: innovations beyond this many standard deviations are refused [-]: only
            gross faults (a floor step already gives 50), a bias goes through.
        max_height_std: beyond this standard deviation of d0 the estimate is unusable [m].
    """

    caster_offset: float = 0.20
    knot_spacing: float = 0.0125
    margin: float = 0.05
    slope_walk: float = 0.1
    initial_height_std: float = 0.01
    initial_slope_std: float = 3.0 * DEG
    tilt_noise_std: float = 0.01 * DEG
    tilt_resolution: float = 0.01 * DEG
    tilt_latency: float = 1.0 / (2.0 * math.pi * 10.0)
    tilt_bias_std: float = RESIDUAL_TILT_BIAS
    tilt_range: float = 30.0 * DEG
    gyro_noise_std: float = _DEFAULT_IMU.gyro_noise_std
    gyro_bias_std: float = _DEFAULT_IMU.gyro_bias_std
    gyro_range: float = _DEFAULT_IMU.gyro_range
    accel_noise_std: float = _DEFAULT_IMU.accel_noise_std
    accel_bias_std: float = _DEFAULT_IMU.accel_bias_std
    accel_range: float = _DEFAULT_IMU.accel_range
    height_noise_std: float = 0.0
    height_latency: float = 0.0
    height_period: float = 0.1
    gate: float = 200.0
    max_height_std: float = 0.01

    def __post_init__(self) -> None:
        for field in fields(self):
            value = getattr(self, field.name)
            if field.name in _POSITIVE:
                check_positive(field.name, value)
            else:
                check_nonnegative(field.name, value)
        if self.knot_spacing > 0.25 * self.caster_offset:  # the axle's and the caster's knots apart
            raise ParameterError(
                "knot_spacing",
                self.knot_spacing,
                f"at most a quarter of the caster offset ({self.caster_offset:g} m)",
            )

    @property
    def tilt_variance(self) -> float:
        """Variance of one tilt reading: noise and quantisation [rad^2]."""
        floor = IDEAL_FRACTION * 0.01 * DEG
        return max(self.tilt_noise_std**2 + self.tilt_resolution**2 / 12.0, floor**2)

    @property
    def gyro_variance(self) -> float:
        """Variance of one gyro sample [rad^2/s^2] (at least the ideal floor)."""
        return max(self.gyro_noise_std, IDEAL_FRACTION * _DEFAULT_IMU.gyro_noise_std) ** 2

    @property
    def accel_variance(self) -> float:
        """Variance of one accelerometer sample [m^2/s^4] (at least the ideal floor)."""
        return max(self.accel_noise_std, IDEAL_FRACTION * _DEFAULT_IMU.accel_noise_std) ** 2

    @property
    def height_variance(self) -> float:
        """Variance of one torch height reading [m^2] (at least 1 um squared)."""
        return max(self.height_noise_std, 1e-6) ** 2

    @classmethod
    def for_sensors(
        cls,
        tilt: TiltSensor,
        imu: Imu,
        height: TorchHeightSensor | None = None,
        **changes: float,
    ) -> ObserverSettings:
        """The settings that match these sensors' datasheet figures (never their actual biases).

        Args:
            tilt: the tilt sensor (noise, resolution, low-pass).
            imu: the IMU (noise densities, bias stabilities, ranges, rate).
            height: the torch height sensor, if one is fitted.
            **changes: other fields (geometry, priors).
        """
        if not isinstance(tilt, TiltSensor):
            raise ParameterError("tilt", tilt, "a TiltSensor")
        if not isinstance(imu, Imu):
            raise ParameterError("imu", imu, "an Imu")
        if height is not None and not isinstance(height, TorchHeightSensor):
            raise ParameterError("height", height, "a TorchHeightSensor or None")
        figures = {
            "tilt_noise_std": tilt.noise_std,
            "tilt_resolution": tilt.resolution,
            "tilt_latency": _filter_delay(tilt),
            "gyro_noise_std": imu.gyro_noise_std,
            "gyro_bias_std": imu.gyro_bias_std,
            "gyro_range": imu.gyro_range,
            "accel_noise_std": imu.accel_noise_std,
            "accel_bias_std": imu.accel_bias_std,
            "accel_range": imu.accel_range,
        }
        if height is not None:
            figures["height_noise_std"] = math.hypot(height.noise_std, height.resolution / math.sqrt(12.0))
            figures["height_latency"] = height.latency
            figures["height_period"] = height.sample_period
        return replace(cls(), **{**figures, **changes})


def _filter_delay(tilt: TiltSensor) -> float:
    """The tilt's delay on a ramp [s]: its low-pass as the model steps it once per sample period.

    The model's filter, ``y += g (x - y)`` with ``g = 1 - exp(-T / tau)``, lags a ramp
    by ``T (1 - g) / g`` (11.4 ms for the default 10 Hz, 10 ms sensor, not tau = 15.9 ms:
    the input is held at its value at the end of each step).
    """
    if tilt.bandwidth is None:
        return 0.0
    decay = math.exp(-tilt.sample_period / tilt.time_constant)
    return tilt.sample_period * decay / (1.0 - decay)
