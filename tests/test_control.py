"""Tests of wmm.control: errors, the Lyapunov law (2.21) and the actuator mapping (2.25)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.control import (
    ActuatorMapping,
    LyapunovController,
    LyapunovGains,
    Observation,
    lyapunov_function,
    tracking_errors,
    wrap_angle,
)
from wmm.exceptions import ParameterError
from wmm.paths import ArcSeam
from wmm.robot import RobotState, load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def random_state(robot, rng, *, terrain=True):
    q = robot.configuration(
        x=rng.uniform(-1, 1), y=rng.uniform(-1, 1), phi=rng.uniform(-math.pi, math.pi),
        d0=rng.uniform(-0.05, 0.05) if terrain else 0.0, theta1=rng.uniform(-0.2, 0.2) if terrain else 0.0,
        theta2=rng.uniform(-1.0, 1.0), theta3=rng.uniform(0.4, 2.5), theta4=rng.uniform(-1.0, 1.0),
    )  # fmt: skip
    return RobotState(robot, q)


def seam_near(state, rng):
    start = state.torch_position + rng.uniform(-0.01, 0.01, 3)
    return ArcSeam(start, state.heading + rng.uniform(-0.3, 0.3), 0.15, 0.1, turn="right")


def test_wrap_angle_range():
    assert wrap_angle(math.pi) == math.pi
    assert wrap_angle(-math.pi) == math.pi
    for angle in np.linspace(-20, 20, 101):
        wrapped = wrap_angle(angle)
        assert -math.pi < wrapped <= math.pi
        assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-12)


def test_gains_are_checked():
    with pytest.raises(ParameterError):
        LyapunovGains(k1=-1.0)
    with pytest.raises(ParameterError):
        LyapunovGains(k5=float("nan"))


def test_mapping_equals_damped_inverse_of_state(robot):
    rng = np.random.default_rng(1)
    for _ in range(20):
        state = random_state(robot, rng)
        mapping = ActuatorMapping(state)
        task, terrain = rng.standard_normal(3) * 0.1, rng.standard_normal(2) * 0.1
        expected, damping = state.arm_rates_for(task, terrain)
        rates, mine = mapping.arm_rates(*task, *terrain)
        np.testing.assert_allclose(rates, expected, rtol=1e-10, atol=1e-12)
        assert mine == damping


def test_mapping_near_singularity_is_damped_like_state(robot):
    state = RobotState(robot, robot.configuration(theta2=0.3, theta3=1e-3, theta4=0.2))
    expected, damping = state.arm_rates_for([0.1, 0.05, 0.0])
    rates, mine = ActuatorMapping(state).arm_rates(0.1, 0.05, 0.0, 0.0, 0.0)
    assert damping > 0.0
    np.testing.assert_allclose(rates, expected, rtol=1e-10, atol=1e-12)
    assert mine == pytest.approx(damping)


def test_command_realises_torch_velocity(robot):
    """Pinocchio's Jacobian times the generalised velocity is the commanded torch velocity."""
    rng = np.random.default_rng(2)
    controller = LyapunovController()
    for _ in range(20):
        state = random_state(robot, rng)
        seam = seam_near(state, rng)
        terrain_rates = tuple(rng.standard_normal(2) * 0.05)
        controller.reset(state)
        cmd = controller.step(Observation(0.0, state, seam.reference(0.0), terrain_rates))
        dq = state.velocity(cmd.v, cmd.w, terrain_rates=terrain_rates, arm_rates=cmd.arm_rates)
        twist = state.jacobian() @ dq
        P_mx, P_my, _ = state.torch_in_moving_frame()
        planar = state.yaw_matrix()[:2, :2] @ [cmd.v - cmd.w * P_my + cmd.v_xm, cmd.w * P_mx]
        np.testing.assert_allclose(twist[:2], planar, atol=1e-12)
        assert twist[2] == pytest.approx(cmd.v_zm, abs=1e-12)
        pitch_rate = (state.yaw_matrix().T @ twist[3:])[1]
        assert abs(pitch_rate) < 1e-12  # link 4 stays level (2.7)
        np.testing.assert_allclose(cmd.wheel_rates, state.wheel_rates(cmd.v, cmd.w), rtol=1e-15)


def test_lyapunov_derivative_is_negative_semidefinite(robot):
    """dV/dt along the closed loop, by central differences, is (2.22)."""
    rng = np.random.default_rng(3)
    g = LyapunovGains()
    controller = LyapunovController(g)
    eps = 1e-6
    for _ in range(10):
        state = random_state(robot, rng, terrain=False)
        seam = seam_near(state, rng)
        t = 1.0
        controller.reset(state)
        cmd = controller.step(Observation(t, state, seam.reference(t)))
        dq = state.velocity(cmd.v, cmd.w, arm_rates=cmd.arm_rates)
        values = []
        q0 = state.q.copy()
        for sign in (-1.0, 1.0):
            import pinocchio as pin

            probe = RobotState(robot, pin.integrate(robot.model, q0, sign * eps * dq))
            e = tracking_errors(probe, seam.reference(t + sign * eps))
            values.append(lyapunov_function(e.e1, e.e2, e.e3, e.e4, e.P_mx, k2=g.k2, k5=g.k5))
        vdot = (values[1] - values[0]) / (2 * eps)
        expected = -g.k1 * cmd.e1**2 - g.k3 * cmd.e3**2 - g.k4 / g.k2 * math.sin(cmd.e4) ** 2
        assert vdot == pytest.approx(expected, rel=1e-5, abs=1e-9)
        assert cmd.V == pytest.approx(np.mean(values), rel=1e-8)


def test_saturation_scales_and_reports(robot):
    state = RobotState(robot)
    limit = float(robot.params["wheel_velocity_limit"])
    joint_limit = float(robot.params["joint_velocity_limit"])
    mapping = ActuatorMapping(state, wheel_limit=limit, joint_limit=joint_limit)
    rates = mapping(2.0, 3.0, 5.0, 0.0)
    assert rates.wheels_saturated and rates.arm_saturated
    assert max(abs(rates.wheel_left), abs(rates.wheel_right)) == pytest.approx(limit)
    assert rates.v / rates.w == pytest.approx(2.0 / 3.0)
    assert max(map(abs, rates.arm)) == pytest.approx(float(robot.params["joint_velocity_limit"]))
    free = ActuatorMapping(state)(0.01, 0.01, 0.001, 0.0)
    assert not (free.wheels_saturated or free.arm_saturated)


def test_step_is_deterministic(robot):
    rng = np.random.default_rng(4)
    state = random_state(robot, rng)
    seam = seam_near(state, rng)
    observation = Observation(0.5, state, seam.reference(0.5), (0.01, -0.02))
    a, b = LyapunovController().step(observation), LyapunovController().step(observation)
    assert (a.v, a.w, a.V, a.e4) == (b.v, b.w, b.V, b.e4)
    assert np.array_equal(a.arm_rates, b.arm_rates)
