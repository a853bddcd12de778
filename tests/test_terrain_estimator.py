"""Tests of the terrain estimators fed by the tilt sensor and the travelled distance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.exceptions import ParameterError
from wmm.sensors import TiltSensor
from wmm.terrain import (
    ChordEstimator,
    FlatProfile,
    IntegratingEstimator,
    RampProfile,
    SineProfile,
    StepProfile,
    TerrainEstimator,
    TerrainProfile,
    terrain_joints,
)

SPEED, DT = 0.1, 0.01  # [m/s], [s]


def run(
    floor: TerrainProfile, sensor: TiltSensor, estimator: TerrainEstimator, travel: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Drive over ``floor``: return s [m], the true and the estimated d0 [m]."""
    t = np.arange(0.0, travel / SPEED + DT / 2, DT)
    joints = terrain_joints(floor, SPEED * t, SPEED)
    tilt = sensor.measure_series(t, joints.theta1)
    estimates = [estimator.update(tilt[0], 0.0, 0.0).d0]
    estimates += [estimator.update(pitch, SPEED * DT, DT).d0 for pitch in tilt[1:]]
    return SPEED * t, np.asarray(joints.d0), np.asarray(estimates)


def biased(bias: float) -> TiltSensor:
    """Return a sensor with only a bias [rad]."""
    return TiltSensor(noise_std=0.0, bias=bias, bandwidth=None, resolution=0.0)


def test_integrator_drift_follows_the_integrated_bias() -> None:
    bias = math.radians(0.2)
    s, _, estimate = run(FlatProfile(), biased(bias), IntegratingEstimator(), 3.0)
    np.testing.assert_allclose(estimate, -math.sin(bias) * s, rtol=0, atol=1e-12)


def test_chord_drift_under_a_bias_grows_by_tan_per_chord() -> None:
    bias, c = math.radians(0.2), 0.2
    s, _, estimate = run(FlatProfile(), biased(bias), ChordEstimator(c), 3.0)
    # f(s) = f(s - c) - c tan(b) on a flat start: a staircase of -c tan(b) per chord,
    # whose risers are ramps as wide as the first step into the flat history
    drift = -math.tan(bias) * (s + c)
    assert np.abs(estimate - drift).max() <= c * math.tan(bias) * (1 + 1e-9)
    assert estimate[-1] == pytest.approx(drift[-1], rel=1e-6)


def test_chord_recovers_a_sinusoid_far_better_than_the_integrator() -> None:
    floor = SineProfile(0.005, 0.5)
    s, true, integrated = run(floor, TiltSensor.ideal(), IntegratingEstimator(), 3.0)
    *_, chord = run(floor, TiltSensor.ideal(), ChordEstimator(behind=floor), 3.0)
    settled = s >= 1.0
    integrator_rms = np.sqrt(np.mean((integrated - true)[settled] ** 2))
    chord_rms = np.sqrt(np.mean((chord - true)[settled] ** 2))
    # measured: integrator 5.2 mm rms (3.6 mm offset from the start, the rest the c/2
    # lag and sinc(pi c / P) = 0.76 attenuation), chord 0.6 um (interpolation)
    assert integrator_rms > 4e-3
    assert chord_rms < 1e-5
    # against the mid-chord height the integrator is only attenuated: 1.2 mm peak
    lagged = integrated - floor.height(s - 0.1)
    swing = lagged[settled] - lagged[settled].mean()
    assert np.abs(swing).max() == pytest.approx(
        0.005 * (1 - math.sin(0.4 * math.pi) / (0.4 * math.pi)), rel=0.02
    )


def test_chord_is_exact_on_a_floor_flat_behind_the_start() -> None:
    floor = RampProfile(math.radians(2.0), start=0.5, end=1.5, blend=0.2) + StepProfile(
        0.004, at=2.0, width=0.03
    )
    _, true, chord = run(floor, TiltSensor.ideal(), ChordEstimator(), 3.0)
    _, _, integrated = run(floor, TiltSensor.ideal(), IntegratingEstimator(), 3.0)
    # measured: chord 1e-14 m max error (round-off), integrator 3.8 mm just after the step
    assert np.abs(chord - true).max() < 1e-9
    assert np.abs(integrated - true).max() > 1e-3


def test_default_sensor_residuals_stay_bounded() -> None:
    floor = SineProfile(0.005, 0.5)
    s, true, chord = run(floor, TiltSensor(seed=1), ChordEstimator(behind=floor), 5.0)
    # measured 0.71 mm rms over 1..5 m (0.63 to 0.75 over seeds 1..5): a random walk
    # of c * noise per chord
    error = (chord - true)[s >= 1.0]
    assert np.sqrt(np.mean(error**2)) < 1.5e-3


def test_rates_follow_the_floor() -> None:
    floor = SineProfile(0.005, 0.5)
    estimator = ChordEstimator(behind=floor, rate_bandwidth=5.0)
    t = np.arange(0.0, 30.0, DT)
    joints = terrain_joints(floor, SPEED * t, SPEED)
    pitch = np.asarray(joints.theta1)
    rates = [estimator.update(pitch[0], 0.0, 0.0)]
    rates += [estimator.update(p, SPEED * DT, DT) for p in pitch[1:]]
    settled = t >= 10.0
    d0_dot = np.array([r.d0_dot for r in rates])[settled]
    theta1_dot = np.array([r.theta1_dot for r in rates])[settled]
    # a 5 Hz first-order filter on a 0.2 Hz signal: 2.3 deg of lag, about 4 % of the amplitude
    amplitude = np.abs(joints.d0_dot).max()
    assert np.abs(d0_dot - np.asarray(joints.d0_dot)[settled]).max() < 0.06 * amplitude
    amplitude = np.abs(joints.theta1_dot).max()
    assert np.abs(theta1_dot - np.asarray(joints.theta1_dot)[settled]).max() < 0.06 * amplitude


def test_bad_steps_and_options() -> None:
    estimator = ChordEstimator(0.2)
    with pytest.raises(ParameterError, match="ds"):
        estimator.update(0.0, -0.01, 0.01)
    with pytest.raises(ParameterError, match="ds"):
        estimator.update(0.0, 0.3, 0.01)
    with pytest.raises(ParameterError, match="caster_offset"):
        ChordEstimator(0.0)
    with pytest.raises(ParameterError, match="rate_bandwidth"):
        IntegratingEstimator(rate_bandwidth=-1.0)
    with pytest.raises(ParameterError, match="dt"):
        IntegratingEstimator().update(0.0, 0.01, -1.0)
    integrator = IntegratingEstimator(initial_height=0.002)
    integrator.update(0.01, 0.1, 1.0)
    integrator.reset()
    assert integrator.estimate.d0 == 0.002 and integrator.estimate.s == 0.0
