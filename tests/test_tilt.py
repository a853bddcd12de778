"""Tests of the tilt sensor: reproducibility, noise level, filter, sampling, quantisation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.exceptions import ParameterError
from wmm.sensors import TiltSensor


def pitch_history(n: int = 2000, dt: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """Return times [s] and a wavy pitch [rad]."""
    t = np.arange(n) * dt
    return t, 0.03 * np.sin(2 * math.pi * 0.2 * t)


def test_equal_seeds_give_equal_outputs_bit_for_bit() -> None:
    t, theta = pitch_history()
    first = TiltSensor(seed=42).measure_series(t, theta)
    second = TiltSensor(seed=42).measure_series(t, theta)
    other = TiltSensor(seed=43).measure_series(t, theta)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, other)
    sensor = TiltSensor(seed=42)
    stepped = [sensor.measure(p, dt) for p, dt in zip(theta, np.diff(t, prepend=0.0), strict=True)]
    assert np.array_equal(stepped, first)
    sensor.reset()
    assert np.array_equal(sensor.measure_series(t, theta), first)


def test_noise_std_matches_within_statistical_tolerance() -> None:
    sigma, n = math.radians(0.05), 20000
    sensor = TiltSensor(noise_std=sigma, resolution=0.0, bandwidth=None, seed=3)
    samples = sensor.measure_series(np.arange(n) * 0.01, np.full(n, 0.02))
    # the sample std has a relative standard error of 1/sqrt(2n) = 0.5 %; allow 3 %
    assert np.std(samples) == pytest.approx(sigma, rel=0.03)
    assert np.mean(samples) == pytest.approx(0.02, abs=5 * sigma / math.sqrt(n))


def test_default_sensor_quantises_and_biases() -> None:
    sensor = TiltSensor(bias=math.radians(0.5), seed=1)
    t, theta = pitch_history(500)
    out = sensor.measure_series(t, theta)
    steps = out / sensor.resolution
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-9)
    assert np.mean(out - theta) == pytest.approx(math.radians(0.5), abs=math.radians(0.02))


def test_low_pass_step_response_reaches_63_percent_at_one_time_constant() -> None:
    sensor = TiltSensor(noise_std=0.0, resolution=0.0, bandwidth=10.0, sample_period=1e-4)
    sensor.measure(0.0, 0.0)
    steps = round(sensor.time_constant / 1e-5)
    out = [sensor.measure(0.1, 1e-5) for _ in range(steps)]
    assert out[-1] == pytest.approx(0.1 * (1 - math.exp(-1)), rel=1e-2)  # sampled every 1e-4 s


def test_output_is_held_between_samples() -> None:
    sensor = TiltSensor.ideal(sample_period=0.01)
    t = np.arange(0, 0.1, 0.001)
    out = sensor.measure_series(t, t)  # pitch ramps at 1 rad/s
    np.testing.assert_allclose(out[:10], 0.0)
    np.testing.assert_allclose(out[10:20], 0.01, atol=1e-12)
    assert len(np.unique(np.round(out, 12))) == 10


@pytest.mark.parametrize(
    ("option", "value"),
    [("noise_std", -1.0), ("bandwidth", 0.0), ("sample_period", 0.0), ("resolution", -1e-3),
     ("bias", math.nan), ("seed", 1.5)],
)  # fmt: skip
def test_bad_options_name_themselves(option: str, value: float) -> None:
    with pytest.raises(ParameterError, match=option):
        TiltSensor(**{option: value})  # type: ignore[arg-type]


def test_bad_inputs() -> None:
    sensor = TiltSensor()
    sensor.measure(0.0, 0.0)
    with pytest.raises(ParameterError, match="dt"):
        sensor.measure(0.0, -0.01)
    with pytest.raises(ParameterError, match="theta1_true"):
        sensor.measure(math.inf, 0.01)
    with pytest.raises(ParameterError, match="t"):
        TiltSensor().measure_series([0.0, 0.02, 0.01], [0.0, 0.0, 0.0])
