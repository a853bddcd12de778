"""The terrain observer: the floor recovered with nothing known about it, open loop.

Each test drives :class:`~wmm.terrain.TerrainObserver` with a known floor and the
seeded sensor models (:func:`~wmm.terrain.run_open_loop`) and checks a property
of the estimate: the floors the tilt cannot see, the scaling with the sensors'
noise, the consistency of the covariance, dropouts, faults and bad settings.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.estimation import ObserverSettings, TerrainObserver, run_open_loop
from wmm.exceptions import ParameterError
from wmm.sensors import Imu, ImuReading, ThroughArcSensor, TiltSensor
from wmm.sim.scenario import TERRAIN_PRESET_SPEC
from wmm.terrain import ChordEstimator, parse_terrain_spec

MM = 1e-3  # [m]
DEG = math.pi / 180.0
SETTLED = 2.0  # [s]
CHI2_2_BAND = (0.0506, 7.378)  # two-sided 95 % band of chi-square with 2 degrees of freedom


def rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def test_a_floor_of_the_caster_period_reads_flat_and_is_still_recovered():
    floor = parse_terrain_spec("sine:amplitude=0.001,period=0.2")  # the caster offset
    run = run_open_loop(floor, duration=10.0)
    settled = run.t >= SETTLED
    # the chord over c is zero on this floor: the tilt reads noise about zero
    assert np.ptp(run.theta1) < 1e-9
    assert rms(run.tilt[settled]) < 0.02 * DEG
    assert np.ptp(run.d0[settled]) > 1.9 * MM
    # the chord inverted from the tilt sees nothing; the observer sees the floor
    chord = ChordEstimator(0.2, initial_height=float(run.d0[0]), rate_bandwidth=None)
    chord_d0 = np.array(
        [
            chord.update(tilt, ds, 0.01).d0
            for tilt, ds in zip(run.tilt, np.diff(run.s, prepend=0.0), strict=True)
        ]
    )
    chord_error = rms((chord_d0 - run.d0)[settled])
    observer_error = rms((run.d0_est - run.d0)[settled])
    assert chord_error > 0.6 * MM
    assert observer_error < 0.1 * MM
    assert observer_error < chord_error / 8.0


def noisy_sensors(scale: float, seed: int) -> tuple[TiltSensor, Imu]:
    """The default sensors with every noise figure times ``scale``, without quantisation."""
    imu = Imu(seed=seed)
    return (
        TiltSensor(noise_std=scale * 0.01 * DEG, resolution=0.0, seed=seed),
        Imu(gyro_density=scale * imu.gyro_density, accel_density=scale * imu.accel_density, seed=seed),
    )


@pytest.mark.parametrize("pitch_deg", [-1.4, 2.0, -6.0, 6.0])
def test_the_start_fact_puts_the_level_where_the_torch_is_on_a_pitched_start(pitch_deg):
    # the torch's height is d0 - p_x sin(theta1) + p_z cos(theta1): fused at the level
    # pitch of the prior, its curvature p_z theta1^2 / 2 (0.17 mm at 1.4 deg) would stay
    # in the floor's level; fused after the first tilt reading, what is left is that
    # reading's own linearisation at the prior (atan's, about theta1^3 / 3), which the
    # next readings, linearised at the estimate, take out, and the level with it
    theta1, (p_x, p_z), d0 = pitch_deg * DEG, (0.44, 0.59), 0.0
    observer = TerrainObserver()
    observer.start(d0 - p_x * math.sin(theta1) + p_z * math.cos(theta1), (p_x, p_z))
    gravity = ImuReading(0.0, -9.80665 * math.sin(theta1), 9.80665 * math.cos(theta1))
    estimate = observer.step(0.0, 0.0, tilt=theta1, imu=gravity)
    assert abs(estimate.theta1 - theta1) < 0.5 * abs(theta1) ** 3
    if abs(pitch_deg) <= 2.0:  # the study's floors start within 2 deg
        assert abs(estimate.d0 - d0) < 0.01 * MM
    for _ in range(50):  # standing still, the same readings: the level comes to the torch's
        estimate = observer.step(0.01, 0.0, tilt=theta1, imu=gravity)
    assert abs(estimate.theta1 - theta1) < 0.1 * 0.01 * DEG
    assert abs(estimate.d0 - d0) < 0.02 * MM


def test_estimation_error_scales_with_the_sensor_noise_as_the_filter_predicts():
    floor = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    measured, predicted = {}, {}
    for scale in (1.0, 4.0):
        errors, sigmas = [], []
        for seed in range(6):
            tilt, imu = noisy_sensors(scale, seed)
            settings = ObserverSettings.for_sensors(tilt, imu, tilt_bias_std=1e-7)  # an unbiased tilt
            run = run_open_loop(floor, duration=6.0, tilt=tilt, imu=imu, settings=settings)
            settled = run.t >= SETTLED
            errors.append((run.theta1_est - run.theta1)[settled])
            sigmas.append(run.theta1_std[settled])
        measured[scale] = rms(np.concatenate(errors))
        predicted[scale] = rms(np.concatenate(sigmas))
        assert 0.6 < measured[scale] / predicted[scale] < 1.5, (scale, measured[scale], predicted[scale])
    measured_ratio = measured[4.0] / measured[1.0]
    predicted_ratio = predicted[4.0] / predicted[1.0]
    assert predicted_ratio > 2.0  # the noise, not the prior, sets the pitch's error
    assert measured_ratio == pytest.approx(predicted_ratio, rel=0.25)


@pytest.mark.parametrize(
    ("spec", "start"),
    [(TERRAIN_PRESET_SPEC, 0.0), ("iso8608:class=B,seed=3,length=4", 0.5)],
    ids=["terrain preset", "ISO 8608 class B"],
)
def test_the_covariance_is_consistent_over_50_seeds(spec, start):
    floor = parse_terrain_spec(spec)
    nees = []
    for seed in range(50):
        sign = 1.0 if seed % 2 else -1.0
        tilt = TiltSensor(bias=sign * 0.004 * DEG, seed=seed)
        run = run_open_loop(floor, duration=6.0, start=start, tilt=tilt, imu=Imu(seed=1000 + seed))
        nees.append(run.nees[run.t >= SETTLED])
    pooled = np.concatenate(nees)
    inside = np.mean((pooled > CHI2_2_BAND[0]) & (pooled < CHI2_2_BAND[1]))
    assert inside >= 0.90, inside
    assert 1.0 < float(np.mean(pooled)) < 4.0  # chi-square(2) has mean 2: within 1.4x


@pytest.mark.parametrize("sensor", ["tilt", "gyro", "accel"])
def test_a_half_second_dropout_is_flagged_bounded_and_recovered(sensor):
    floor = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    run = run_open_loop(floor, duration=8.0, dropout=(sensor, 4.0, 4.5))
    inside = (run.t >= 4.0) & (run.t < 4.5)
    assert np.array_equal(run.missing[sensor], inside)
    for other in ("tilt", "gyro", "accel"):
        if other != sensor:
            assert not run.missing[other][1:].any()
    error = np.abs(run.torch_error)
    before = error[(run.t >= SETTLED) & (run.t < 4.0)].max()
    assert error[inside].max() < max(3.0 * before, 0.3 * MM)
    after = (run.t >= 5.5) & (run.t < 8.0)
    assert error[after].max() < max(1.5 * before, 0.3 * MM)
    assert np.isfinite(run.d0_est).all() and np.isfinite(run.theta1_est).all()


def test_without_tilt_the_uncertainty_grows_and_comes_back():
    floor = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    unbiased = ObserverSettings.for_sensors(TiltSensor(), Imu(), tilt_bias_std=1e-7)  # the noise alone
    run = run_open_loop(floor, duration=8.0, dropout=("tilt", 4.0, 4.5), settings=unbiased)
    sigma = run.theta1_std
    before = sigma[np.searchsorted(run.t, 3.99)]
    assert sigma[np.searchsorted(run.t, 4.49)] > 1.5 * before
    assert sigma[np.searchsorted(run.t, 6.0)] < 1.2 * before


def test_a_blackout_of_every_sensor_ends_in_an_unusable_estimate():
    observer = TerrainObserver(ObserverSettings(max_height_std=1 * MM))
    observer.start(0.3, (0.44, 0.3))
    at_rest = ImuReading(0.0, 0.0, 9.80665)
    for _ in range(200):
        observer.step(0.01, 0.001, tilt=0.0, imu=at_rest)
    assert observer.unusable_reason() is None
    for _ in range(3000):  # 3 m with nothing
        estimate = observer.step(0.01, 0.001)
        assert estimate.missing == ("tilt", "gyro", "accel")
        assert math.isfinite(estimate.d0) and math.isfinite(estimate.d0_dot)
    reason = observer.unusable_reason()
    assert reason is not None and "uncertain" in reason


def test_nan_and_saturated_readings_are_skipped_and_flagged():
    observer = TerrainObserver(ObserverSettings(accel_range=12.0))
    observer.start(0.3, (0.44, 0.3))
    estimate = observer.step(0.01, 0.001, tilt=math.nan, imu=ImuReading(math.nan, 0.0, math.nan))
    assert estimate.missing == ("tilt", "gyro", "accel")
    estimate = observer.step(0.01, 0.001, tilt=0.0, imu=ImuReading(0.0, 0.0, 12.0))  # at the range's end
    assert estimate.rejected == ("accel",)
    assert observer.rejections["accel"] == 1 and observer.dropouts["tilt"] == 1
    assert all(math.isfinite(value) for value in (estimate.d0, estimate.theta1, estimate.d0_dot))


def test_a_biased_tilt_drifts_as_bias_times_distance_and_says_so():
    floor = parse_terrain_spec("flat")
    bias = 0.02 * DEG  # five times the default residual, to see it in 40 s
    ideal_imu = Imu(gyro_density=0.0, accel_density=0.0, gyro_bias=0.0, accel_bias=(0.0, 0.0))
    run = run_open_loop(
        floor,
        duration=40.0,
        tilt=TiltSensor(bias=bias, resolution=0.0),
        imu=ideal_imu,
        settings=ObserverSettings(tilt_bias_std=bias, tilt_resolution=0.0),
    )
    p_x = 0.44  # the torch ahead of C: the start's fact puts the error of the pitch into d0
    drift = run.d0_est - run.d0
    assert drift[0] == pytest.approx(p_x * bias, rel=0.1)
    assert drift[-1] - drift[0] == pytest.approx(-bias * run.s[-1], rel=0.1)  # the floor seems to fall
    assert run.d0_std[-1] == pytest.approx(bias * run.s[-1], rel=0.25)  # and the covariance knows it


def test_a_torch_height_sensor_bounds_the_drift():
    floor = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    tilt = TiltSensor(bias=0.02 * DEG)
    settings = {"tilt_bias_std": 0.02 * DEG}
    arc = ThroughArcSensor()
    without = run_open_loop(floor, duration=40.0, tilt=tilt, settings=ObserverSettings(**settings))
    with_arc = run_open_loop(
        floor,
        duration=40.0,
        tilt=tilt,
        height=arc,
        settings=ObserverSettings.for_sensors(tilt, Imu(), arc, **settings),
    )
    last = without.t >= 30.0
    assert np.abs(without.torch_error[last]).max() > 0.8 * MM
    assert np.abs(with_arc.torch_error[last]).max() < 0.25 * MM
    assert with_arc.d0_std[-1] < 0.2 * without.d0_std[-1]


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("tilt_noise_std", -0.001),
        ("accel_noise_std", math.nan),
        ("knot_spacing", 0.0),
        ("gate", -1.0),
        ("knot_spacing", 0.09),
        ("height_period", 0.0),
    ],
)
def test_bad_settings_are_refused_by_name(field, value):
    with pytest.raises(ParameterError, match=field):
        ObserverSettings(**{field: value})


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: Imu(sample_period=0.0), "sample_period"),
        (lambda: Imu(accel_density=-1.0), "accel_density"),
        (lambda: Imu(gyro_bias=math.nan), "gyro_bias"),
        (lambda: ThroughArcSensor(sample_period=0.0), "sample_period"),
        (lambda: ThroughArcSensor(noise_std=math.nan), "noise_std"),
        (lambda: ObserverSettings.for_sensors(TiltSensor(), "imu"), "imu"),  # type: ignore[arg-type]
        (lambda: TerrainObserver().step(-0.01, 0.0), "dt"),
        (lambda: TerrainObserver().step(0.01, math.nan), "ds"),
    ],
)
def test_bad_sensor_settings_and_inputs_are_refused_by_name(make, name):
    with pytest.raises(ParameterError, match=name):
        make()


def test_the_settings_take_the_datasheet_figures_not_the_bias():
    tilt, imu, arc = TiltSensor(bias=0.1 * DEG), Imu(gyro_density=1e-4), ThroughArcSensor(noise_std=0.5 * MM)
    settings = ObserverSettings.for_sensors(tilt, imu, arc)
    assert settings.gyro_noise_std == pytest.approx(1e-4 * math.sqrt(50.0))
    assert settings.height_noise_std == pytest.approx(0.5 * MM)
    assert settings.height_latency == arc.latency
    assert settings.tilt_bias_std == pytest.approx(0.004 * DEG)  # the calibration's residual, not this unit's
    # the model's discrete low-pass lags a ramp by T (1 - g) / g
    gain = 1.0 - math.exp(-tilt.sample_period / tilt.time_constant)
    assert settings.tilt_latency == pytest.approx(tilt.sample_period * (1.0 - gain) / gain)
