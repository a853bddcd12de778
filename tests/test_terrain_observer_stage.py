"""The terrain observer in the closed loop: what reaches the controller, the record, the CLI.

The controller may know the floor only through its sensors: with ``estimated`` the
observer's belief, with ``off`` a flat floor. A spy controller keeps every
observation it is handed, and the tests compare them with the true floor of the
record.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.cli import main
from wmm.control import LyapunovController
from wmm.exceptions import ParameterError
from wmm.robot import load_robot
from wmm.sensors import TiltSensor
from wmm.sim import terrain_feed
from wmm.sim.scenario import preset
from wmm.sim.simulator import simulate

MM = 1e-3


@pytest.fixture(scope="module")
def robot():
    return load_robot()


class Spy(LyapunovController):
    """The thesis's controller, keeping the floor of every state it is handed."""

    def __init__(self, robot, scenario) -> None:
        super().__init__(scenario.gains)
        self._d0, self._theta1 = robot.q_index("terrain_z"), robot.q_index("terrain_pitch")
        self.floors: list[tuple[float, float]] = []
        self.rates: list[tuple[float, float]] = []
        self.gradients: list[object] = []

    def step(self, observation):
        q = observation.state.q
        self.floors.append((float(q[self._d0]), float(q[self._theta1])))
        self.rates.append(tuple(observation.terrain_rates))
        self.gradients.append(observation.terrain_gradient)
        return super().step(observation)


def run(robot, duration: float = 3.0, **changes):
    scenario = preset("terrain", robot=robot, duration=duration, **changes)
    spy = Spy(robot, scenario)
    return simulate(scenario, spy, robot=robot), spy


@pytest.mark.parametrize("estimator", ["observer", "chord", "integrating"])
def test_no_true_floor_reaches_the_controller_when_estimated(robot, estimator):
    result, spy = run(robot, compensation="estimated", estimator=estimator)
    floors = np.array(spy.floors)
    assert len(floors) == len(result)
    true = np.c_[result["d0"], result["theta1"]]
    believed = np.c_[result["d0_est"], result["theta1_est"]]
    assert np.array_equal(floors, believed)  # the controller's floor is the belief
    # and never the truth, not even once, not even at the start
    assert not (floors == true).any()
    if estimator == "observer":
        assert np.abs(floors - true)[:, 0].max() < 1.0 * MM  # though close to it


class EstimatorSpy:
    """Keeps the chord's or the integrator's estimator and every tilt it is fed."""

    def __init__(self, monkeypatch) -> None:
        self.made: list[object] = []
        self.tilts: list[float] = []
        make = terrain_feed.make_estimator

        def spying(scenario):
            estimator = make(scenario)
            update = estimator.update

            def recording(tilt, ds, dt):
                self.tilts.append(tilt)
                return update(tilt, ds, dt)

            estimator.update = recording
            self.made.append(estimator)
            return estimator

        monkeypatch.setattr(terrain_feed, "make_estimator", spying)


@pytest.mark.parametrize("estimator", ["chord", "integrating"])
def test_the_earlier_estimators_start_from_the_torch_height_alone(robot, estimator, monkeypatch):
    estimators = EstimatorSpy(monkeypatch)
    result, _ = run(robot, duration=1.0, compensation="estimated", estimator=estimator)
    (made,) = estimators.made
    assert getattr(made, "behind", None) is None  # no floor behind the platform
    # its start is the torch's height read through the first (noisy, biased) tilt
    d0_start, theta1_start = result["d0"][0], result["theta1"][0]
    assert made.initial_height != d0_start
    assert abs(made.initial_height - d0_start) < 0.05 * MM
    # and what it is fed is the tilt sensor's, never the true pitch
    assert 0.5 * len(result) < len(estimators.tilts) <= len(result)  # (the chord holds when backing up)
    assert not np.isin(estimators.tilts, result["theta1"]).any()
    assert estimators.tilts[0] != theta1_start


@pytest.mark.parametrize("estimator", ["chord", "integrating"])
def test_with_an_ideal_tilt_the_start_is_the_true_height(robot, estimator, monkeypatch):
    estimators = EstimatorSpy(monkeypatch)
    ideal = TiltSensor(noise_std=0.0, bias=0.0, bandwidth=None, resolution=0.0)
    result, _ = run(robot, duration=0.2, compensation="estimated", estimator=estimator, tilt_sensor=ideal)
    (made,) = estimators.made
    # the torch's height and the true pitch give back the true d0: the fact, inverted
    assert made.initial_height == pytest.approx(result["d0"][0], abs=1e-12)
    # (the chord reads the height a chord back through a mean over its samples)
    assert result["d0_est"][0] == pytest.approx(
        result["d0"][0], abs=1e-12 if estimator == "integrating" else 0.03 * MM
    )


def test_compensation_off_hands_the_controller_a_flat_floor_and_no_rates(robot):
    result, spy = run(robot, compensation="off", duration=1.0)
    assert np.abs(result["d0"]).max() > 1e-3
    assert set(spy.floors) == {(0.0, 0.0)}
    assert set(spy.rates) == {(0.0, 0.0)} and set(spy.gradients) == {None}


def test_true_compensation_is_the_upper_bound_with_the_true_floor(robot):
    result, spy = run(robot, compensation="true", duration=1.0)
    assert np.array_equal(np.array(spy.floors), np.c_[result["d0"], result["theta1"]])


def test_the_observer_holds_the_torch_within_its_target_and_records_its_belief(robot):
    scenario = preset("terrain", robot=robot, duration=10.0, compensation="estimated")
    result = simulate(scenario, robot=robot)
    settled = result["t"] >= 2.0
    assert np.abs(result["e3"][settled]).max() <= 0.3 * MM
    for name in ("believed_e3", "d0_std", "theta1_std", "tilt_bias_est"):
        assert np.isfinite(result[name]).all(), name
    # the controller's e3 is the true one plus the belief's error of the torch height
    assert np.abs(result["believed_e3"] - result["e3"])[settled].max() < 0.3 * MM
    assert set(np.unique(result["tilt_used"])) == {1.0}
    assert np.isnan(result["height_used"]).all()  # none fitted: nan, never blank
    meta = result.metadata
    assert "ADIS16470" in meta["imu"]["part_class"] and meta["height_sensor"] is None
    assert meta["tilt_sensor"]["bias_deg"] == pytest.approx(0.004, abs=1e-12) or meta["tilt_sensor"][
        "bias_deg"
    ] == pytest.approx(-0.004, abs=1e-12)
    assert result.summary["observer_dropouts"]["tilt"] == 0


def test_a_through_arc_sensor_is_fused_ten_times_a_second(robot):
    scenario = preset(
        "terrain", robot=robot, duration=2.0, compensation="estimated", height_sensor="through-arc"
    )
    result = simulate(scenario, robot=robot)
    used = result["height_used"]
    assert np.count_nonzero(used == 1.0) == pytest.approx(20, abs=1)
    assert result.metadata["height_sensor"]["latency_s"] == 0.1


def test_the_cli_takes_the_estimator_and_the_height_sensor(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["simulate", "terrain", "--duration", "0.5", "--compensation", "estimated", "--estimator",
            "observer", "--height-sensor", "laser", "--no-html", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    assert (out / "terrain_estimate.png").stat().st_size > 1000
    with pytest.raises(ParameterError, match="--height-sensor"):
        from wmm.cli.simulate import scenario_changes

        namespace = type("Args", (), {"controller": "lyapunov", "duration": None, "control_period": None,
                                       "assignments": [], "height_sensor": "sonar"})()  # fmt: skip
        scenario_changes(namespace)  # type: ignore[arg-type]


def test_bad_observer_scenarios_are_refused_by_name(robot):
    with pytest.raises(ParameterError, match="height_sensor"):
        preset("terrain", robot=robot, height_sensor="sonar")
    with pytest.raises(ParameterError, match="imu"):
        preset("terrain", robot=robot, imu="ADIS")
    assert math.isfinite(preset("terrain", robot=robot).caster_offset)


@pytest.mark.parametrize("value", [0.0, -0.1, math.nan, math.inf])
def test_a_bad_slope_walk_is_refused_by_name(robot, value):
    with pytest.raises(ParameterError, match="slope_walk"):
        preset("terrain", robot=robot, slope_walk=value)


def test_the_slope_walk_reaches_the_observer_and_its_record(robot):
    scenario = preset("terrain", robot=robot, duration=1.0, compensation="estimated")
    rough = scenario.with_changes(slope_walk=1.0)
    default, loose = (simulate(s, robot=robot) for s in (scenario, rough))
    assert default.metadata["observer"]["slope_walk"] == 0.1
    assert loose.metadata["observer"]["slope_walk"] == 1.0
    # a rougher prior: the floor ahead is less certain, so is the height under the axle as it moves on
    # (by 9 % after 1 s; the same prior would give the same number to the last bit)
    assert loose["d0_std"][-1] > 1.05 * default["d0_std"][-1]


@pytest.mark.parametrize(
    ("options", "message"),
    [(["--set", "slope_walk=0.3"], "--compensation estimated"),
     (["--compensation", "estimated", "--set", "slope_walk=-1"], "slope_walk"),
     (["--compensation", "estimated", "--estimator", "chord", "--set", "slope_walk=0.3"], "observer")],
)  # fmt: skip
def test_the_cli_refuses_a_slope_walk_it_would_not_use_in_one_line(tmp_path, capsys, options, message):
    assert main(["simulate", "terrain", "--duration", "0.1", "--out", str(tmp_path / "x"), *options]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and "slope_walk" in err
    assert not (tmp_path / "x").exists()


def test_a_saturated_accelerometer_is_refused_and_the_loop_goes_on(robot):
    from wmm.sensors import Imu

    scenario = preset(
        "terrain", robot=robot, duration=2.0, compensation="estimated", imu=Imu(accel_range=5.0)
    )
    result = simulate(scenario, robot=robot)  # the z axis reads g, beyond a 5 m/s^2 range
    assert set(np.unique(result["accel_used"])) == {-1.0}
    assert result.summary["observer_refusals"]["accel"] == len(result)
    for name in ("v", "w", "theta2_rate", "theta3_rate", "theta4_rate", "d0_est"):
        assert np.isfinite(result[name]).all(), name
    assert np.abs(result["e3"][result["t"] >= 1.0]).max() < 1.0 * MM  # the tilt and the gyro still hold it


@pytest.mark.parametrize("pitch_model", ["two_contact", "slope"])
def test_the_stage_feels_the_floor_the_plant_holds(robot, pitch_model):
    from wmm.sim.plant import Plant
    from wmm.sim.stages.terrain_observer import _floor_felt
    from wmm.terrain import parse_terrain_spec

    plant = Plant(robot, parse_terrain_spec("sine:amplitude=0.005,period=0.5+step:height=0.002,at=1.0"),
                  pitch_model=pitch_model)  # fmt: skip
    for s in (0.0, 0.37, 1.01, 1.2):
        theta1, d0_s, theta1_s, curvature = _floor_felt(plant, s)
        assert theta1 == pytest.approx(plant.terrain_joints(s)[1], abs=1e-15)
        assert (d0_s, theta1_s) == pytest.approx(plant.terrain_gradient(s), abs=1e-15)
        assert curvature == pytest.approx(float(plant.terrain.curvature(s)), abs=1e-15)
    assert _floor_felt(Plant(robot, None), 0.5) == (0.0, 0.0, 0.0, 0.0)
