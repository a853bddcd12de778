"""The robot model and state object over Pinocchio."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_coordinates

from wmm.exceptions import ConfigurationError, FrameNotFound, ParameterError
from wmm.robot import RobotState, damped_pinv, load_robot


def test_coordinates_round_trip(robot, rng):
    for _ in range(50):
        coordinates = random_coordinates(robot, rng)
        back = robot.coordinates(robot.configuration(**coordinates))
        for key, value in coordinates.items():
            assert back[key] == pytest.approx(value, abs=1e-12), key


def test_unknown_frame_lists_the_frames(robot):
    with pytest.raises(FrameNotFound) as caught:
        robot.frame_id("torch_tipp")
    assert "torch_tip" in str(caught.value)


def test_bad_configurations_are_refused(robot):
    state = RobotState(robot)
    with pytest.raises(ConfigurationError):
        state.update(np.zeros(robot.nq + 1))
    q = robot.configuration()
    q[0] = np.nan
    with pytest.raises(ConfigurationError):
        state.update(q)
    with pytest.raises(ConfigurationError):
        robot.configuration(theta2=float("inf"))


def test_load_robot_checks_overrides():
    with pytest.raises(ParameterError):
        load_robot(l9=0.1)
    assert load_robot(l4=0.2).params.l4 == 0.2


def test_terrain_columns_are_the_terrain_motion(robot, rng):
    state = RobotState(robot)
    for _ in range(20):
        state.update(robot.configuration(**random_coordinates(robot, rng)))
        jacobian = state.jacobian()
        d0_column = jacobian[:, robot.v_index("terrain_z")]
        np.testing.assert_allclose(d0_column, [0, 0, 1, 0, 0, 0], atol=1e-14)
        # pitching about C (raised by d0) moves the tip perpendicular to C->tip
        pitch_column = jacobian[:3, robot.v_index("terrain_pitch")]
        pivot = np.append(state.platform_position, robot.coordinates(state.q)["d0"])
        offset = state.torch_position - pivot
        assert abs(pitch_column @ offset) < 1e-12


def test_wheel_rates_invert(robot, rng):
    state = RobotState(robot)
    for v, w in rng.normal(size=(20, 2)):
        left, right = state.wheel_rates(v, w)
        assert state.platform_from_wheels(left, right) == pytest.approx((v, w), abs=1e-14)


def test_arm_rates_realise_the_task(robot, rng):
    state = RobotState(robot)
    for _ in range(50):
        state.update(robot.configuration(**random_coordinates(robot, rng)))
        if state.singularity_measure() < 0.05:
            continue
        task = rng.normal(size=3) * 0.1
        terrain = rng.normal(size=2) * 0.05
        rates, damping = state.arm_rates_for(task, terrain)
        assert damping == 0.0
        j_arm, j_terrain = state.arm_task()
        np.testing.assert_allclose(j_arm @ rates + j_terrain @ terrain, task, atol=1e-13)
        # the same through the full Pinocchio Jacobian, in world axes
        dq = state.velocity(0.0, 0.0, terrain_rates=terrain, arm_rates=rates)
        twist = state.jacobian() @ dq
        world_task = state.yaw_matrix() @ np.array([task[0], 0.0, task[1]])
        np.testing.assert_allclose(twist[[0, 1, 2]], world_task, atol=1e-13)


def test_zero_pitch_rate_keeps_link4_level(robot):
    state = RobotState(robot, robot.configuration(theta1=0.1, theta2=0.3, theta3=0.9, theta4=np.pi / 2 - 1.3))
    rates, _ = state.arm_rates_for([0.05, -0.02, 0.0], terrain_rates=(0.0, 0.2))
    dq = state.velocity(0.0, 0.0, terrain_rates=(0.0, 0.2), arm_rates=rates)
    angular = state.jacobian()[3:] @ dq
    assert abs(angular[1]) < 1e-13


def test_damped_inverse_is_exact_away_and_bounded_at_the_singularity(rng):
    matrix = rng.normal(size=(3, 3))
    inverse, damping = damped_pinv(matrix, threshold=1e-6)
    assert damping == 0.0
    np.testing.assert_allclose(inverse @ matrix, np.eye(3), atol=1e-10)
    singular = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    max_damping = 0.01
    inverse, damping = damped_pinv(singular, threshold=0.02, max_damping=max_damping)
    assert damping == pytest.approx(max_damping)
    assert np.all(np.isfinite(inverse))
    for sigma in (1e-3, 1e-6, 1e-12, 0.0):
        nearly = np.diag([1.0, 1.0, sigma])
        inverse, _ = damped_pinv(nearly, threshold=0.02, max_damping=max_damping)
        assert np.linalg.norm(inverse, 2) <= max(1.0, 1.0 / (2.0 * max_damping)) * (1 + 1e-9)
    with pytest.raises(ConfigurationError):
        damped_pinv(np.full((3, 3), np.nan))


def test_straight_elbow_stays_usable(robot):
    q = robot.configuration(theta2=0.2, theta3=0.0, theta4=np.pi / 2 - 0.2)
    state = RobotState(robot, q)
    assert state.singularity_measure() < 1e-12
    rates, damping = state.arm_rates_for([0.1, 0.1, 0.0])
    assert damping > 0.0 and np.all(np.isfinite(rates))
    assert np.linalg.norm(rates) < 0.2 / (2 * 0.01)


def test_state_integrates_with_pinocchio(robot):
    state = RobotState(robot)
    dq = state.velocity(0.1, 0.0)
    q_next = pin.integrate(robot.model, state.q, dq * 0.5)
    state.update(q_next)
    assert state.platform_position == pytest.approx([0.05, 0.0], abs=1e-15)
