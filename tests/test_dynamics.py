"""Disturbance torques: RNEA consistency, the split by cause, the power laws, bad input, the CLI."""

from __future__ import annotations

import csv
import math

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_coordinates

import wmm.dynamics
from wmm.cli import main
from wmm.dynamics import (
    DisturbanceStudy,
    disturbance_study,
    disturbance_torques,
    power_law_exponent,
    terrain_disturbance,
    terrain_motion,
)
from wmm.exceptions import ConfigurationError, FrameNotFound, ParameterError
from wmm.robot import ARM_JOINTS, RobotModel
from wmm.terrain import FlatProfile, SineProfile

SMALL_AMPLITUDE = 0.0005  # [m]
PERIODS = (0.25, 0.5, 1.0, 2.0, 4.0)  # [m]
SPEEDS = (0.05, 0.1, 0.2)  # [m/s]


@pytest.fixture(scope="module")
def point_slope(robot: RobotModel) -> DisturbanceStudy:
    return disturbance_study(PERIODS, SPEEDS, amplitude=SMALL_AMPLITUDE, robot=robot, model="point_slope")


@pytest.fixture(scope="module")
def two_contact(robot: RobotModel) -> DisturbanceStudy:
    return disturbance_study(PERIODS, SPEEDS, amplitude=SMALL_AMPLITUDE, robot=robot, model="two_contact")


def random_state(robot: RobotModel, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    q = robot.configuration(**random_coordinates(robot, rng))
    return q, rng.normal(0.0, 1.0, robot.nv), rng.normal(0.0, 1.0, robot.nv)


# -- Pinocchio's dynamics on the wmm model ----------------------------------------------------


def test_rnea_inverts_aba_and_aba_inverts_rnea(robot: RobotModel, rng: np.random.Generator) -> None:
    model, data = robot.model, robot.model.createData()
    for _ in range(20):
        q, v, a = random_state(robot, rng)
        tau = rng.normal(0.0, 5.0, robot.nv)
        acceleration = pin.aba(model, data, q, v, tau).copy()
        np.testing.assert_allclose(pin.rnea(model, data, q, v, acceleration), tau, rtol=0, atol=1e-9)
        torque = pin.rnea(model, data, q, v, a).copy()
        np.testing.assert_allclose(pin.aba(model, data, q, v, torque), a, rtol=0, atol=1e-9)


def test_static_part_is_generalized_gravity(robot: RobotModel, rng: np.random.Generator) -> None:
    states = [random_state(robot, rng) for _ in range(10)]
    q, v, a = (np.array(column) for column in zip(*states, strict=True))
    torques = disturbance_torques(robot, q, v, a)
    data = robot.model.createData()
    for i in range(len(states)):
        gravity = pin.computeGeneralizedGravity(robot.model, data, q[i])
        np.testing.assert_allclose(torques.static[i], gravity, rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            torques.total[i], pin.rnea(robot.model, data, q[i], v[i], a[i]), atol=1e-12
        )


def test_floor_carries_the_whole_weight_at_any_tilt(robot: RobotModel, rng: np.random.Generator) -> None:
    weight = sum(inertia.mass for inertia in robot.model.inertias) * 9.81  # [N]
    for _ in range(5):
        q, v, a = random_state(robot, rng)
        torques = disturbance_torques(robot, q, v, a)
        assert torques.on(("terrain_z",), "static")[0, 0] == pytest.approx(weight, rel=1e-12)
        assert torques.on(("base_x", "base_y"), "static") == pytest.approx(np.zeros((1, 2)), abs=1e-12)


# -- the motion along the floor -------------------------------------------------------------------


@pytest.mark.parametrize("model", ["two_contact", "point_slope"])
def test_motion_velocity_and_acceleration_are_time_derivatives(robot: RobotModel, model: str) -> None:
    floor, speed, h = SineProfile((0.004, 0.002), (0.5, 0.3), (0.0, 1.0)), 0.15, 1e-4  # h [s]
    s = np.linspace(0.0, 1.0, 9)
    rates, accelerations = np.array([0.3, -0.2, 0.5]), np.array([1.0, 0.5, -2.0])
    posture = np.array([0.4, 0.9, 0.2])

    def at(time_shift: float):
        return terrain_motion(
            robot,
            floor,
            s + speed * time_shift,
            speed,
            posture=posture + rates * time_shift + 0.5 * accelerations * time_shift**2,
            arm_rates=rates + accelerations * time_shift,
            arm_accelerations=accelerations,
            model=model,  # type: ignore[arg-type]
        )

    before, now, after = at(-h), at(0.0), at(h)
    for i in range(s.size):
        velocity = pin.difference(robot.model, before.q[i], after.q[i]) / (2.0 * h)
        np.testing.assert_allclose(velocity, now.v[i], rtol=0, atol=1e-7)
        np.testing.assert_allclose((after.v[i] - before.v[i]) / (2.0 * h), now.a[i], rtol=0, atol=1e-6)


def test_wheels_roll_without_slip_on_flat_ground(robot: RobotModel) -> None:
    from wmm.robot import RobotState

    motion = terrain_motion(robot, FlatProfile(), np.linspace(0.0, 1.0, 5), 0.2)
    for q, v in zip(motion.q, motion.v, strict=True):
        assert np.abs(RobotState(robot, q).no_slip_residual(v)).max() < 1e-12


# -- the split by cause ------------------------------------------------------------------------------


@pytest.mark.parametrize("level", [0.0, 0.01])
def test_flat_ground_at_constant_speed_has_no_dynamic_torque(robot: RobotModel, level: float) -> None:
    s = np.linspace(0.0, 1.0, 16)
    torques = terrain_disturbance(robot, FlatProfile(level), s, 0.2)
    for part in ("dynamic", "travel", "height", "pitch", "arm", "coupling"):
        assert np.abs(torques.on(torques.names, part)).max() < 1e-12, part
    gravity = pin.computeGeneralizedGravity(robot.model, robot.model.createData(), robot.configuration())
    np.testing.assert_allclose(torques.static, np.tile(gravity, (s.size, 1)), atol=1e-12)


def test_held_arm_split_is_exact_and_travel_adds_nothing(robot: RobotModel) -> None:
    s = np.linspace(0.0, 0.5, 32, endpoint=False)
    torques = terrain_disturbance(robot, SineProfile(0.005, 0.5), s, 0.2)
    scale = np.abs(torques.dynamic).max()
    assert scale > 0.1  # [N]: a real disturbance
    assert np.abs(torques.travel).max() < 1e-12 * scale
    assert np.abs(torques.arm).max() == 0.0
    assert np.abs(torques.coupling).max() < 1e-12 * scale


def test_height_part_is_mass_matrix_column_times_d0_acceleration(robot: RobotModel) -> None:
    s = np.linspace(0.0, 0.5, 16, endpoint=False)
    motion = terrain_motion(robot, SineProfile(0.005, 0.5), s, 0.15)
    torques = disturbance_torques(robot, motion.q, motion.v, motion.a)
    column, data = robot.v_index("terrain_z"), robot.model.createData()
    for i in range(s.size):
        mass_matrix = pin.crba(robot.model, data, motion.q[i])
        mass_matrix = np.triu(mass_matrix) + np.triu(mass_matrix, 1).T
        expected = mass_matrix[:, column] * motion.a[i, column]
        np.testing.assert_allclose(torques.height[i], expected, rtol=0, atol=1e-12)


def test_moving_arm_coupling_is_bilinear_in_pitch_and_arm_rates(robot: RobotModel) -> None:
    s = np.linspace(0.0, 0.5, 16, endpoint=False)
    floor, rates = SineProfile(0.005, 0.5), np.array([0.3, -0.2, 0.5])
    base = terrain_disturbance(robot, floor, s, 0.1, arm_rates=rates).coupling
    assert np.abs(base).max() > 1e-3
    doubled_rates = terrain_disturbance(robot, floor, s, 0.1, arm_rates=2.0 * rates).coupling
    doubled_speed = terrain_disturbance(robot, floor, s, 0.2, arm_rates=rates).coupling
    np.testing.assert_allclose(doubled_rates, 2.0 * base, rtol=0, atol=1e-12)
    np.testing.assert_allclose(doubled_speed, 2.0 * base, rtol=0, atol=1e-12)
    flat = terrain_disturbance(robot, FlatProfile(), s, 0.1, arm_rates=rates, arm_accelerations=(1, 0, -1))
    np.testing.assert_allclose(flat.dynamic, flat.arm, rtol=0, atol=1e-12)


def test_dynamic_torque_is_homogeneous_of_degree_two_in_speed(robot: RobotModel) -> None:
    s = np.linspace(0.0, 0.5, 16, endpoint=False)
    floor = SineProfile(0.005, 0.5)
    slow = terrain_disturbance(robot, floor, s, 0.1)
    fast = terrain_disturbance(robot, floor, s, 0.3)
    np.testing.assert_allclose(fast.dynamic, 9.0 * slow.dynamic, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.static, slow.static, rtol=0, atol=1e-12)


# -- the study's power laws -------------------------------------------------------------------------


@pytest.mark.parametrize("study_name", ["point_slope", "two_contact"])
def test_dynamic_peak_scales_as_speed_squared(study_name: str, request: pytest.FixtureRequest) -> None:
    study: DisturbanceStudy = request.getfixturevalue(study_name)
    ratio = (study.speeds / study.speeds[0]) ** 2
    expected = study.dynamic[:, :1, :] * ratio[np.newaxis, :, np.newaxis]
    np.testing.assert_allclose(study.dynamic, expected, rtol=0.02)
    for i in range(study.periods.size):
        for joint in range(3):
            assert power_law_exponent(study.speeds, study.dynamic[i, :, joint]) == pytest.approx(
                2.0, abs=0.01
            )


def test_height_part_scales_as_period_to_minus_two(point_slope: DisturbanceStudy) -> None:
    for j in range(point_slope.speeds.size):
        for joint in range(3):
            peaks = point_slope.height[:, j, joint]
            np.testing.assert_allclose(peaks * point_slope.periods**2, peaks[0] * PERIODS[0] ** 2, rtol=0.02)
            assert power_law_exponent(point_slope.periods, peaks) == pytest.approx(-2.0, abs=0.01)


def test_pitch_part_scales_as_period_to_minus_three(point_slope: DisturbanceStudy) -> None:
    for j in range(point_slope.speeds.size):
        for joint in range(3):
            peaks = point_slope.pitch[:, j, joint]
            np.testing.assert_allclose(peaks * point_slope.periods**3, peaks[0] * PERIODS[0] ** 3, rtol=0.02)
            assert power_law_exponent(point_slope.periods, peaks) == pytest.approx(-3.0, abs=0.01)


def test_static_change_scales_as_the_tilt(point_slope: DisturbanceStudy) -> None:
    assert (point_slope.static == point_slope.static[:, :1]).all()  # no speed dependence
    for joint in range(3):
        exponent = power_law_exponent(point_slope.periods, point_slope.static_change[:, 0, joint])
        assert exponent == pytest.approx(-1.0, abs=0.02)


def test_two_contact_pitch_part_carries_the_chord_sinc_factor(
    point_slope: DisturbanceStudy, two_contact: DisturbanceStudy
) -> None:
    x = math.pi * two_contact.caster_offset / two_contact.periods
    sinc = np.abs(np.sin(x) / x)
    ratio = two_contact.pitch / point_slope.pitch
    np.testing.assert_allclose(ratio, np.broadcast_to(sinc[:, None, None], ratio.shape), rtol=0.02)
    assert sinc[0] < 0.3  # P = 0.25 m is close to c = 0.2 m: the chord hides most of the pitch
    np.testing.assert_allclose(two_contact.height, point_slope.height, rtol=0.02)


# -- the record, bad input ---------------------------------------------------------------------------


def test_csv_round_trips_and_leaves_no_temporary(point_slope: DisturbanceStudy, tmp_path) -> None:
    path = point_slope.to_csv(tmp_path / "out" / "study.csv")
    assert sorted(p.name for p in path.parent.iterdir()) == ["study.csv"]
    with path.open() as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == len(PERIODS) * len(SPEEDS)
    row = rows[len(SPEEDS) + 2]  # period 0.5, speed 0.2
    assert float(row["period_m"]) == 0.5 and float(row["speed_m_s"]) == 0.2
    assert float(row["dynamic_joint3_Nm"]) == point_slope.dynamic[1, 2, 1]
    assert float(row["static_change_joint4_Nm"]) == point_slope.static_change[1, 2, 2]
    assert row["pitch_model"] == "point_slope"


@pytest.mark.parametrize(
    ("keyword", "value", "name"),
    [
        ("periods", [0.5, -1.0], "periods[1]"),
        ("periods", [0.0], "periods[0]"),
        ("periods", [math.nan, 1.0], "periods[0]"),
        ("periods", [], "periods"),
        ("speeds", [0.1, 0.0], "speeds[1]"),
        ("speeds", [-0.1], "speeds[0]"),
        ("speeds", [math.inf], "speeds[0]"),
        ("speeds", [], "speeds"),
        ("amplitude", 0.0, "amplitude"),
        ("amplitude", -0.001, "amplitude"),
        ("amplitude", math.nan, "amplitude"),
        ("samples_per_period", 4, "samples_per_period"),
        ("model", "three_contact", "model"),
    ],
)
def test_study_refuses_bad_input_naming_it(robot: RobotModel, keyword: str, value: object, name: str) -> None:
    arguments: dict[str, object] = {"periods": [0.5], "speeds": [0.1], "robot": robot, keyword: value}
    with pytest.raises(ParameterError) as caught:
        disturbance_study(**arguments)  # type: ignore[arg-type]
    assert caught.value.name == name
    assert name in str(caught.value)


def test_torques_refuse_bad_shapes_and_names(robot: RobotModel) -> None:
    q, zero = robot.configuration(), np.zeros(robot.nv)
    with pytest.raises(ConfigurationError):
        disturbance_torques(robot, q[:-1], zero, zero)
    with pytest.raises(ConfigurationError):
        disturbance_torques(robot, q, np.full(robot.nv, np.nan), zero)
    with pytest.raises(ConfigurationError):
        disturbance_torques(robot, np.tile(q, (2, 1)), zero, zero)
    torques = disturbance_torques(robot, q, zero, zero)
    with pytest.raises(FrameNotFound):
        torques.on(("joint9",))
    with pytest.raises(ParameterError):
        torques.on(ARM_JOINTS, "kinetic")  # type: ignore[arg-type]
    with pytest.raises(ParameterError):
        terrain_motion(robot, FlatProfile(), [0.0, 1.0], 0.1, posture=(0.1, 0.2))


def test_dynamics_all_is_sorted_and_importable() -> None:
    assert wmm.dynamics.__all__ == sorted(wmm.dynamics.__all__)
    for name in wmm.dynamics.__all__:
        assert getattr(wmm.dynamics, name) is not None


# -- the command line ---------------------------------------------------------------------------------


def test_cli_prints_the_table_and_writes_csv_and_png(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    status = main(
        ["disturbance", "--periods", "0.5,1", "--speeds", "0.1", "--samples", "16", "--out", str(tmp_path)]
    )
    out = capsys.readouterr().out
    assert status == 0
    assert "period [m]" in out and "joint4" in out and "[N m]" in out
    assert len([line for line in out.splitlines() if line.strip().startswith(("0.5 ", "1 "))]) == 2
    assert (tmp_path / "disturbance.csv").stat().st_size > 0
    assert (tmp_path / "disturbance.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "arguments",
    [
        ["--periods", "0.5,abc"],
        ["--periods=-1,2"],
        ["--periods", "0,1"],
        ["--periods", ""],
        ["--periods", "nan"],
        ["--speeds", "0.1,,0.2"],
        ["--amplitude", "0"],
        ["--model", "three_contact"],
        ["--samples", "3"],
    ],
)
def test_cli_bad_values_give_exit_two_and_one_line(
    arguments: list[str], tmp_path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(["disturbance", *arguments, "--out", str(tmp_path)])
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wmm disturbance: error: --")
    assert not list(tmp_path.iterdir())
