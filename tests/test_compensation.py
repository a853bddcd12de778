"""Terrain compensation in the closed loop: true, estimated and no feed-forward of the floor.

The floor is the ``terrain`` preset's (a sinusoid of 5 mm amplitude and 0.5 m
period) under the straight seam at 0.1 m/s and 10 ms control. To isolate the
floor's effect the runs start on the seam, heading along it, with zero offsets
(:func:`on_seam`), so that every millimetre of error is the terrain's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.control import LyapunovController
from wmm.control.controller import Observation
from wmm.exceptions import ParameterError
from wmm.paths import StraightSeam
from wmm.robot import RobotState, load_robot
from wmm.sensors import TiltSensor
from wmm.sim.plant import Plant
from wmm.sim.scenario import TERRAIN_PRESET_SPEC, preset
from wmm.sim.simulator import simulate
from wmm.terrain import ChordEstimator, FlatProfile, SineProfile, parse_terrain_spec
from wmm.terrain.tracker import SlopeTracker

MM = 1e-3  # [m]
SETTLED = 2.0  # [s] after which the estimators' start is over


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def on_seam(robot, **changes):
    """The terrain preset started on the seam: heading along it, torch on its start."""
    scenario = preset("terrain", robot=robot, **changes)
    heading = math.radians(30.0)
    plant = Plant(robot, scenario.terrain, caster_offset=scenario.caster_offset)
    d0, theta1 = plant.terrain_joints(0.0)
    theta2, theta3, theta4 = scenario.start_joints
    q = robot.configuration(
        x=0.0, y=0.0, phi=heading, d0=d0, theta1=theta1, theta2=theta2, theta3=theta3, theta4=theta4
    )
    torch = RobotState(robot, q).torch_position
    return scenario.with_changes(seam=StraightSeam(torch, heading, 0.1), start_pose=(0.0, 0.0, heading))


def peaks(result, after: float = 0.0) -> tuple[float, float, float]:
    """Peak |e3|, RMS e3 and peak 3-D error [m] from time ``after`` [s] on."""
    keep = result["t"] >= after
    e3 = result["e3"][keep]
    peak_3d = float(result["position_error"][keep].max())
    return float(np.abs(e3).max()), float(np.sqrt(np.mean(e3**2))), peak_3d


@pytest.fixture(scope="module")
def runs(robot):
    """One run per compensation (20 s; 3 s without, before the arm runs out of joint range)."""
    noisy = TiltSensor(noise_std=math.radians(0.05))  # a mid-range inclinometer
    settings = {
        "true": {"compensation": "true", "duration": 10.0},
        "off": {"compensation": "off", "duration": 3.0},
        "known": {"compensation": "estimated", "estimator": "chord", "floor_behind": "known"},
        "flat": {"compensation": "estimated", "estimator": "chord", "floor_behind": "flat"},
        "integrating": {"compensation": "estimated", "estimator": "integrating"},
        "noisy": {
            "compensation": "estimated",
            "estimator": "chord",
            "floor_behind": "known",
            "tilt_sensor": noisy,
        },
    }
    return {
        name: simulate(on_seam(robot, **{"duration": 20.0, **changes}), robot=robot)
        for name, changes in settings.items()
    }


def test_true_compensation_leaves_only_the_hold(runs):
    peak_e3, _, peak_3d = peaks(runs["true"])
    assert peak_e3 <= 0.1 * MM  # the 10 ms hold costs about 0.04 mm
    assert peak_3d <= 0.1 * MM
    result = runs["true"]
    np.testing.assert_allclose(result["d0_est"], result["d0"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(result["theta1_est"], result["theta1"], rtol=0, atol=1e-15)


def test_without_compensation_the_floor_costs_millimetres(runs):
    peak_e3, _, peak_3d = peaks(runs["off"])
    assert peak_e3 > 3.0 * MM
    assert peak_3d > 5.0 * MM
    assert peak_e3 > 30 * peaks(runs["true"])[0]
    assert np.all(runs["off"]["d0_est"] == 0.0)


def test_the_hold_is_all_that_true_compensation_leaves(robot):
    result = simulate(on_seam(robot, duration=1.0), robot=robot, mode="continuous")
    assert peaks(result)[0] < 0.005 * MM  # the law inside RK4: the rates are exact


def test_true_rates_use_the_commanded_speed(robot):
    """Dropping the gradient (rates at the previous command's speed) misses the start."""

    class PreviousSpeed(LyapunovController):
        def step(self, observation: Observation):
            o = observation
            return super().step(Observation(o.time, o.state, o.reference, o.terrain_rates))

    scenario = on_seam(robot, duration=2.0)
    exact = peaks(simulate(scenario, robot=robot))[0]
    lagging = peaks(simulate(scenario, PreviousSpeed(), robot=robot))[0]
    assert lagging > 2.0 * exact


def test_gradient_times_own_speed_equals_the_rates(robot):
    scenario = on_seam(robot)
    state = RobotState(robot, robot.configuration(phi=math.radians(30.0), theta2=0.5, theta3=0.5, theta4=0.5))
    reference = scenario.seam.reference(0.3)
    controller = LyapunovController()
    controller.reset(state)
    gradient = (0.04, -0.3)
    with_gradient = controller.step(Observation(0.3, state, reference, (9.0, 9.0), gradient))
    rates = (gradient[0] * with_gradient.v, gradient[1] * with_gradient.v)
    with_rates = controller.step(Observation(0.3, state, reference, rates))
    np.testing.assert_allclose(with_gradient.arm_rates, with_rates.arm_rates, rtol=0, atol=1e-12)


def test_estimated_with_the_default_sensor_and_the_floor_behind_known(runs):
    peak_e3, rms_e3, peak_3d = peaks(runs["known"], SETTLED)
    # the controller's e3 comes from the estimated d0 and theta1, not only its rates
    assert peak_e3 <= 0.8 * MM  # about 0.54 mm
    assert peak_3d <= 0.8 * MM
    result = runs["known"]
    assert np.abs(result["d0_est"] - result["d0"]).max() < 0.5 * MM  # about 0.3 mm
    assert peak_e3 < peaks(runs["off"])[0] / 10


def test_a_noisier_sensor_sets_a_higher_floor(runs):
    """0.05 deg rms of tilt noise, 0.44 m ahead of the axle, moves the torch by about 0.4 mm a sample."""
    peak_e3, rms_e3, _ = peaks(runs["noisy"], SETTLED)
    assert rms_e3 <= 0.5 * MM  # about 0.27 mm
    assert peak_e3 <= 1.5 * MM  # about 1.06 mm
    assert peak_e3 > peaks(runs["known"], SETTLED)[0]
    rms_e3 = peaks(runs["known"], SETTLED)[1]
    # the floor behind assumed flat, or the thesis's integrator: worse
    assert peaks(runs["flat"], SETTLED)[1] > 1.3 * rms_e3
    assert peaks(runs["integrating"], SETTLED)[1] > 2.5 * rms_e3
    assert np.abs(runs["integrating"]["d0_est"] - runs["integrating"]["d0"]).max() > 4.0 * MM


@pytest.mark.parametrize("estimator", ["chord", "integrating"])
def test_estimator_drift_under_a_bias_in_closed_loop(robot, estimator):
    bias = math.radians(0.2)
    sensor = TiltSensor(noise_std=0.0, bias=bias, bandwidth=None, resolution=0.0)
    scenario = on_seam(
        robot, terrain=FlatProfile(), compensation="estimated", estimator=estimator, tilt_sensor=sensor,
        duration=10.0,
    )  # fmt: skip
    result = simulate(scenario, robot=robot)
    travel = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(result["x_c"]), np.diff(result["y_c"])))))
    # the start's fact read at the biased pitch: the torch, about 0.44 m ahead of C,
    # seems to sit on a floor raised by p_x sin(b)
    start = result["d0_est"][0]
    assert 0.3 < start / math.sin(bias) < 0.6
    if estimator == "chord":  # -tan(b) per metre: the straight floor the first pitch said, continued
        # (within the few hundredths of a millimetre it holds while the start backs up)
        np.testing.assert_allclose(result["d0_est"] - start, -math.tan(bias) * travel, rtol=0, atol=2e-5)
    else:  # -sin(b) per metre
        np.testing.assert_allclose(result["d0_est"] - start, -math.sin(bias) * travel, rtol=0, atol=1e-6)
    # the controller's floor is the believed one: its e3 is held near zero, so the
    # true torch height follows the drifting belief, -tan(b) (or -sin(b)) per metre
    late = result["t"] > 3.0
    slope = np.polyfit(travel[late], result["e3"][late], 1)[0]
    assert slope == pytest.approx(-math.tan(bias), rel=0.15)
    assert result.metadata["estimator"] == estimator
    assert result.metadata["tilt_sensor"]["bias"] == bias


def test_terrain_preset_starts_level_on_its_floor(robot):
    scenario = preset("terrain", robot=robot, duration=0.05)
    assert repr(scenario.terrain) == repr(parse_terrain_spec(TERRAIN_PRESET_SPEC))
    result = simulate(scenario, robot=robot)
    level = result["theta1"] + result["theta2"] + result["theta3"] + result["theta4"] - math.pi / 2
    assert abs(level[0]) < 1e-12
    assert np.abs(level).max() < 1e-5  # the hold: the pitch rate is compensated at each period's start
    assert result["e3"][0] == pytest.approx(0.0, abs=1e-12)
    assert result["theta1"][0] != 0.0


def test_the_thesis_start_backs_up_and_the_chord_estimator_holds(robot):
    scenario = preset("terrain", robot=robot, duration=2.0, compensation="estimated", floor_behind="known")
    result = simulate(scenario, robot=robot)
    assert result["v"].min() < 0.0  # the start of table 4-1 reverses
    assert np.abs(result["d0_est"] - result["d0"]).max() < 1.0 * MM


@pytest.mark.parametrize(
    "changes",
    [
        {"compensation": "maybe"},
        {"estimator": "kalman"},
        {"floor_behind": "guessed"},
        {"tilt_sensor": "SCL3300"},
        {"tracking_wavenumber": 0.0},
        {"chord_window": 0.2},
        {"floor_behind": "known", "terrain": type("Floor", (), {"height": 0, "slope": 0, "curvature": 0})()},
    ],
)
def test_bad_compensation_settings_are_refused(robot, changes):
    with pytest.raises(ParameterError):
        preset("straight", robot=robot, **changes)


def test_slope_tracker_error_is_second_order():
    floor = SineProfile(0.005, 0.5)
    k = 2 * math.pi / 0.5  # [rad/m]
    s = np.arange(0.0, 3.0, 0.001)
    for k_c in (60.0, 120.0):
        tracker = SlopeTracker(k_c)
        heights = floor.height(s)
        slope = np.array([tracker.update(float(x), 0.001 if i else 0.0) for i, x in enumerate(heights)])
        late = s > 1.0
        error = np.abs(slope[late] - floor.slope(s[late])).max() / (0.005 * k)
        assert error < 1.2 * (k / k_c) ** 2


def test_chord_window_bounds_the_random_walk():
    rng = np.random.default_rng(3)
    noise = math.radians(0.05) * rng.standard_normal(20_000)
    raw, windowed = ChordEstimator(0.2), ChordEstimator(0.2, window=0.02)
    heights = np.array([[e.update(float(n), 0.001 if i else 0.0, 0.01).d0 for e in (raw, windowed)]
                        for i, n in enumerate(noise)])  # fmt: skip
    late = slice(10_000, None)  # 10 to 20 m: 50 chords and more
    assert np.std(heights[late, 1]) < 0.5 * np.std(heights[late, 0])
    assert np.std(heights[late, 1]) < 0.3 * MM  # bounded: about c * noise = 0.17 mm
    assert np.std(heights[late, 0]) > np.std(heights[2_000:5_000, 0])  # the raw one keeps growing
