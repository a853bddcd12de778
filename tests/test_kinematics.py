"""The closed-form kinematics (wmm.kinematics) against Pinocchio (wmm.robot), and their properties."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from wmm.exceptions import ParameterError, SingularConfiguration
from wmm.kinematics import (
    TORCH_JACOBIAN_COLUMNS,
    ArmGeometry,
    arm_task_jacobian,
    arm_transform,
    link4_pitch,
    no_slip_matrix,
    platform_from_wheels,
    platform_qdot,
    platform_velocity,
    thesis_jacobian,
    thesis_jacobian_inverse,
    theta1_for_level,
    torch_axis,
    torch_jacobian_world,
    torch_rotation,
    torch_tip_level,
    torch_tip_moving,
    torch_velocity,
    torch_world,
    transform_torch_tip_to_world,
    unicycle_step,
    wheel_rates,
)
from wmm.robot import RobotModel, RobotState, damped_pinv, load_robot

TOL = 1e-10
ARM_KEYS = ("d0", "theta1", "theta2", "theta3", "theta4")
JOINT_OF = dict(zip(ARM_KEYS, ("terrain_z", "terrain_pitch", "joint2", "joint3", "joint4"), strict=True))
# every length changed, the torch on the left, another tilt
CUSTOM: dict[str, Any] = {
    "l1": 0.31,
    "l2": 0.22,
    "l3": 0.27,
    "l4": 0.13,
    "l5": 0.19,
    "torch_side": "left",
    "torch_tilt": 0.5,
}


@pytest.fixture(scope="module", params=["default", "custom"])
def robot(request: pytest.FixtureRequest) -> RobotModel:
    return load_robot() if request.param == "default" else load_robot(**CUSTOM)


def limits(robot: RobotModel, key: str) -> tuple[float, float]:
    index = robot.q_index(JOINT_OF[key])
    return float(robot.model.lowerPositionLimit[index]), float(robot.model.upperPositionLimit[index])


def sample(
    robot: RobotModel, rng: np.random.Generator, n: int, *, level: bool = False
) -> dict[str, np.ndarray]:
    """n configurations within the joint limits (base pose random too).

    With ``level``, theta1 comes from (2.9) and is kept within its limits by rejection.
    """
    out = {"x": rng.uniform(-2.0, 2.0, n), "y": rng.uniform(-2.0, 2.0, n)}
    out["phi"] = rng.uniform(-np.pi, np.pi, n)
    for key in ARM_KEYS:
        out[key] = rng.uniform(*limits(robot, key), n)
    if level:
        lower, upper = limits(robot, "theta1")
        chosen: list[np.ndarray] = []
        while sum(len(c) for c in chosen) < n:  # rejection: keep theta1 within its limits
            t = np.column_stack([rng.uniform(*limits(robot, k), 20 * n) for k in ARM_KEYS[2:]])
            t1 = theta1_for_level(t[:, 0], t[:, 1], t[:, 2])
            chosen.append(np.column_stack((t1, t))[(t1 >= lower) & (t1 <= upper)])
        level_angles = np.concatenate(chosen)[:n]
        for column, key in enumerate(ARM_KEYS[1:]):
            out[key] = level_angles[:, column]
    return out


def at(config: dict[str, np.ndarray], i: int) -> dict[str, float]:
    return {key: float(value[i]) for key, value in config.items()}


def angles(config: dict[str, np.ndarray], keys: tuple[str, ...] = ARM_KEYS) -> list[np.ndarray]:
    return [config[key] for key in keys]


# -- the closed form against Pinocchio ---------------------------------------------


def test_general_chain_matches_pinocchio(robot: RobotModel) -> None:
    rng = np.random.default_rng(1)
    geometry = ArmGeometry.from_parameters(robot.params)
    n = 1000
    c = sample(robot, rng, n)
    pose = transform_torch_tip_to_world(geometry, c["x"], c["y"], c["phi"], *angles(c))
    link4 = arm_transform(geometry, *angles(c))
    tip_moving = torch_tip_moving(geometry, *angles(c))
    task = arm_task_jacobian(geometry, *angles(c, ARM_KEYS[1:]))
    jacobian = torch_jacobian_world(geometry, c["phi"], *angles(c))
    columns = robot.v_indices(TORCH_JACOBIAN_COLUMNS)
    others = np.setdiff1d(np.arange(robot.nv), columns)
    link4_id = robot.frame_id("link4")
    state = RobotState(robot)
    for i in range(n):
        state.update(robot.configuration(**at(c, i)))
        placement = state.placement("torch_tip")
        np.testing.assert_allclose(placement.translation, pose[i, :3, 3], rtol=0, atol=TOL)
        np.testing.assert_allclose(placement.rotation, pose[i, :3, :3], rtol=0, atol=TOL)
        np.testing.assert_allclose(state.torch_in_moving_frame(), tip_moving[i], rtol=0, atol=TOL)
        # (2.6): link 4's axes in the moving frame, and the tip
        link4_rotation = state.yaw_matrix().T @ state.placement("link4").rotation
        np.testing.assert_allclose(link4_rotation, link4[i, :3, :3], rtol=0, atol=TOL)
        np.testing.assert_allclose(link4[i, :3, 3], tip_moving[i], rtol=0, atol=0)
        full = state.jacobian("torch_tip")
        np.testing.assert_allclose(full[:, columns], jacobian[i], rtol=0, atol=TOL)
        np.testing.assert_allclose(full[:, others], 0.0, rtol=0, atol=TOL)  # the wheels do not move the torch
        j_arm, j_terrain = state.arm_task()
        np.testing.assert_allclose(j_terrain, task[i, :, :2], rtol=0, atol=TOL)
        np.testing.assert_allclose(j_arm, task[i, :, 2:], rtol=0, atol=TOL)
    assert state.robot.frame_id("link4") == link4_id


def test_level_arm_equations(robot: RobotModel) -> None:
    """(2.10), (2.12), (2.13) on configurations that satisfy (2.7)."""
    rng = np.random.default_rng(2)
    geometry = ArmGeometry.from_parameters(robot.params)
    n = 1000
    c = sample(robot, rng, n, level=True)
    np.testing.assert_allclose(link4_pitch(*angles(c, ARM_KEYS[1:])), np.pi / 2, atol=1e-14)
    level = torch_tip_level(geometry, c["d0"], c["theta2"], c["theta3"], c["theta4"])
    thesis = thesis_jacobian(geometry, c["theta2"], c["theta3"], c["theta4"])
    inverse = thesis_jacobian_inverse(geometry, c["theta2"], c["theta3"], c["theta4"])
    np.testing.assert_allclose(inverse @ thesis, np.broadcast_to(np.eye(3), (n, 3, 3)), rtol=0, atol=1e-12)
    determinant = -geometry.l2 * geometry.l3 * np.sin(c["theta3"])
    np.testing.assert_allclose(np.linalg.det(thesis), determinant, rtol=0, atol=1e-14)
    task_rates = rng.normal(size=(n, 3)) * (0.05, 0.05, 0.0)  # (xdot, zdot, 0): link 4 stays level
    terrain_rates = rng.normal(size=(n, 2)) * (0.02, 0.2)  # (d0dot, theta1dot)
    state = RobotState(robot)
    compared = 0
    for i in range(n):
        state.update(robot.configuration(**at(c, i)))
        np.testing.assert_allclose(state.torch_in_moving_frame(), level[i], rtol=0, atol=TOL)
        j_arm, j_terrain = state.arm_task()
        # (2.12) = the physical arm columns minus the theta1 column (x, z rows); row 3 is [1, 1, 1]
        expected = j_arm - np.outer(j_terrain[:, 1] * (1.0, 1.0, 0.0), np.ones(3))
        np.testing.assert_allclose(thesis[i], expected, rtol=0, atol=TOL)
        np.testing.assert_allclose(thesis[i, 2], 1.0, rtol=0, atol=0)
        # (2.13) with w_p = -theta1dot gives the same rates as the physical solve that holds link 4 level
        rates, damping = state.arm_rates_for(task_rates[i], terrain_rates[i])
        if damping == 0.0:
            thesis_rhs = (task_rates[i, 0], task_rates[i, 1] - terrain_rates[i, 0], -terrain_rates[i, 1])
            np.testing.assert_allclose(inverse[i] @ thesis_rhs, rates, rtol=0, atol=1e-9)
            compared += 1
    assert compared > n // 2


def test_level_link_keeps_the_torch_tilt(robot: RobotModel) -> None:
    """With (2.7), whatever d0 and theta1: link 4 level, torch axis (0, sigma sin tilt, -cos tilt)."""
    rng = np.random.default_rng(3)
    geometry = ArmGeometry.from_parameters(robot.params)
    c = sample(robot, rng, 200, level=True)
    expected = np.array([0.0, geometry.side * math.sin(geometry.torch_tilt), -math.cos(geometry.torch_tilt)])
    axis = torch_axis(geometry, *angles(c, ARM_KEYS[1:]))
    np.testing.assert_allclose(axis, np.broadcast_to(expected, axis.shape), rtol=0, atol=1e-14)
    state = RobotState(robot)
    for i in range(len(c["x"])):
        state.update(robot.configuration(**at(c, i)))
        rotation = state.yaw_matrix().T @ state.placement("torch_tip").rotation
        np.testing.assert_allclose(rotation[:, 2], expected, rtol=0, atol=TOL)
        np.testing.assert_allclose(rotation[:, 0], (1.0, 0.0, 0.0), rtol=0, atol=TOL)  # link 4 level, forward
    tilted = dict(c, theta1=c["theta1"] + 0.1)
    assert not np.allclose(torch_axis(geometry, *angles(tilted, ARM_KEYS[1:])), expected, atol=1e-3)


# -- Pinocchio against finite differences, and the tip velocity (2.15) -------------------


def test_pinocchio_jacobian_matches_finite_differences(robot: RobotModel) -> None:
    rng = np.random.default_rng(4)
    c = sample(robot, rng, 30)
    state, probe = RobotState(robot), RobotState(robot)
    eps = 1e-6
    for i in range(30):
        q = robot.configuration(**at(c, i), wheel_left=rng.uniform(-3, 3), wheel_right=rng.uniform(-3, 3))
        state.update(q)
        start = state.placement("torch_tip")
        jacobian = state.jacobian("torch_tip")
        numeric = np.empty_like(jacobian)
        for k in range(robot.nv):
            probe.update(pin.integrate(robot.model, q, eps * np.eye(robot.nv)[k]))
            moved = probe.placement("torch_tip")
            numeric[:3, k] = (moved.translation - start.translation) / eps
            # world-aligned angular velocity: R0 log3(R0^T R1) / eps
            numeric[3:, k] = start.rotation @ pin.log3(start.rotation.T @ moved.rotation) / eps
        np.testing.assert_allclose(jacobian, numeric, rtol=0, atol=1e-5)


def test_torch_velocity_matches_pinocchio(robot: RobotModel) -> None:
    """(2.15) with vxm, vzm from the general task Jacobian equals J @ velocity(v, w, ...)."""
    rng = np.random.default_rng(5)
    geometry = ArmGeometry.from_parameters(robot.params)
    n = 200
    c = sample(robot, rng, n)
    v, w = rng.uniform(-0.5, 0.5, n), rng.uniform(-2.0, 2.0, n)
    terrain_rates, arm_rates = rng.normal(size=(n, 2)) * 0.1, rng.normal(size=(n, 3))
    task = arm_task_jacobian(geometry, *angles(c, ARM_KEYS[1:]))
    moving = np.einsum("nij,nj->ni", task, np.hstack((terrain_rates, arm_rates)))
    P = torch_tip_moving(geometry, *angles(c))
    velocity = torch_velocity(c["phi"], P[:, 0], P[:, 1], v, w, moving[:, 0], moving[:, 1])
    state = RobotState(robot)
    for i in range(n):
        state.update(robot.configuration(**at(c, i)))
        dq = state.velocity(v[i], w[i], terrain_rates=terrain_rates[i], arm_rates=arm_rates[i])
        twist = state.jacobian("torch_tip") @ dq
        np.testing.assert_allclose(velocity[i, :3], twist[:3], rtol=0, atol=TOL)
        np.testing.assert_allclose(velocity[i, 3], twist[5], rtol=0, atol=TOL)  # heading rate of the torch


# -- the platform ------------------------------------------------------------------


def test_wheels_drive_and_turn() -> None:
    rng = np.random.default_rng(6)
    r, b = 0.025, 0.105
    rate, phi = rng.uniform(0.5, 20.0, 100), rng.uniform(-np.pi, np.pi, 100)
    v, w = platform_from_wheels(rate, rate, r, b)  # equal rates: straight along the heading
    np.testing.assert_allclose((v, w), (r * rate, 0.0 * rate), atol=1e-15)
    xdot, ydot, _ = platform_velocity(phi, v, w)
    np.testing.assert_allclose((xdot, ydot), (v * np.cos(phi), v * np.sin(phi)), rtol=0, atol=1e-15)
    v, w = platform_from_wheels(-rate, rate, r, b)  # opposite rates: turn in place, counter-clockwise
    np.testing.assert_allclose(v, 0.0, atol=1e-15)
    assert np.all(w > 0.0)
    x, y, heading = unicycle_step(1.0, 2.0, phi, v, w, 0.1)
    np.testing.assert_allclose((x, y), (np.ones(100), 2.0 * np.ones(100)), atol=1e-15)
    assert np.all(heading > phi)
    left, right = wheel_rates(*platform_from_wheels(0.3 * rate, rate, r, b), r, b)
    np.testing.assert_allclose(np.stack((left, right)), np.stack((0.3 * rate, rate)), rtol=1e-14)


def test_no_slip_constraint_closed_form() -> None:
    rng = np.random.default_rng(7)
    r, b, n = 0.025, 0.105, 500
    phi, v, w = rng.uniform(-np.pi, np.pi, n), rng.normal(size=n), rng.normal(size=n)
    A = no_slip_matrix(phi, r, b)
    assert A.shape == (n, 3, 5)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", A, platform_qdot(phi, v, w, r, b)), 0.0, atol=1e-14)
    assert np.all(np.linalg.matrix_rank(A) == 3)  # so (v, w) spans every rolling motion
    sideways = np.stack((-np.sin(phi), np.cos(phi), 0 * phi, 0 * phi, 0 * phi), -1)
    assert np.all(np.abs(np.einsum("nij,nj->ni", A, sideways)[:, 0]) > 0.99)
    slipping = platform_qdot(phi, v, w, r, b) + (0.0, 0.0, 0.0, 1.0, 0.0)  # the left wheel spins
    assert np.all(np.abs(np.einsum("nij,nj->ni", A, slipping)[:, 1]) > 0.99 * r)


def test_no_slip_with_pinocchio_on_flat_ground() -> None:
    rng = np.random.default_rng(8)
    robot = load_robot()
    r, b = float(robot.params["r"]), float(robot.params["b"])
    state = RobotState(robot)
    wheels = robot.v_indices(("wheel_left", "wheel_right"))
    base = robot.v_indices(("base_x", "base_y", "base_yaw"))
    for _ in range(100):
        phi, v, w = rng.uniform(-np.pi, np.pi), rng.normal(), rng.normal()
        state.update(robot.configuration(x=rng.normal(), y=rng.normal(), phi=phi, theta1=0.0))
        dq = state.velocity(v, w)
        assert np.abs(state.no_slip_residual(dq)).max() < 1e-12
        qdot = platform_qdot(phi, v, w, r, b)
        np.testing.assert_allclose(dq[base], qdot[:3], atol=1e-15)
        np.testing.assert_allclose(dq[wheels], qdot[3:], atol=1e-15)
        dq[wheels[0]] += 1.0
        assert np.abs(state.no_slip_residual(dq)).max() > 0.5 * r


def test_unicycle_step_is_an_exact_arc() -> None:
    rng = np.random.default_rng(9)
    n = 300
    x, y, phi = rng.normal(size=n), rng.normal(size=n), rng.uniform(-np.pi, np.pi, n)
    v, w, dt = rng.normal(size=n), rng.normal(size=n) * 3.0, rng.uniform(0.001, 0.5, n)
    x1, y1, phi1 = unicycle_step(x, y, phi, v, w, dt)
    centre_x, centre_y = x - v / w * np.sin(phi), y + v / w * np.cos(phi)
    np.testing.assert_allclose(np.hypot(x1 - centre_x, y1 - centre_y), np.abs(v / w), rtol=1e-10)
    np.testing.assert_allclose(phi1, phi + w * dt, rtol=0, atol=1e-15)
    # two half steps are one step (exact for constant inputs), and Euler converges to it
    halfway = unicycle_step(x, y, phi, v, w, dt / 2)
    np.testing.assert_allclose(unicycle_step(*halfway, v, w, dt / 2), (x1, y1, phi1), rtol=0, atol=1e-13)
    state = (x, y, phi)
    for _ in range(20000):
        xdot, ydot, phidot = platform_velocity(state[2], v, w)
        state = (state[0] + xdot * dt / 20000, state[1] + ydot * dt / 20000, state[2] + phidot * dt / 20000)
    np.testing.assert_allclose(state[:2], (x1, y1), rtol=0, atol=2e-4)
    # smooth through w = 0: a straight line along the heading
    straight = unicycle_step(x, y, phi, v, 0.0, dt)
    np.testing.assert_allclose(straight[:2], (x + v * dt * np.cos(phi), y + v * dt * np.sin(phi)), atol=1e-15)
    tiny = unicycle_step(x, y, phi, v, 1e-12, dt)
    np.testing.assert_allclose(tiny[:2], straight[:2], rtol=0, atol=1e-12)


# -- singularity ---------------------------------------------------------------------


def test_singularity_damped_and_exact() -> None:
    robot = load_robot()
    geometry = ArmGeometry.from_parameters(robot.params)
    state = RobotState(robot)
    threshold, max_damping = 0.02, 0.01
    for theta3 in (1e-9, -1e-9, 1e-12, 0.0):
        state.update(robot.configuration(theta2=0.4, theta3=theta3, theta4=0.3))
        inverse, damping = damped_pinv(state.arm_task()[0], threshold=threshold, max_damping=max_damping)
        assert np.all(np.isfinite(inverse)) and damping == pytest.approx(max_damping, rel=1e-6)
        assert np.linalg.norm(inverse, 2) <= 1.0 / (2.0 * max_damping) + 1e-9
        rates, _ = state.arm_rates_for(np.array([0.1, -0.1, 0.0]), (0.01, 0.1))
        assert np.all(np.isfinite(rates)) and np.linalg.norm(rates) < 1.0 / (2.0 * max_damping)
    # across the damping band the norm peaks at 1 / (2 max_damping sqrt(1 - (max_damping/threshold)^2))
    bound = 1.0 / (2.0 * max_damping * math.sqrt(1.0 - (max_damping / threshold) ** 2))
    for theta3 in np.linspace(1e-6, 0.5, 400):
        state.update(robot.configuration(theta2=0.4, theta3=theta3, theta4=0.3))
        inverse, _ = damped_pinv(state.arm_task()[0], threshold=threshold, max_damping=max_damping)
        assert np.linalg.norm(inverse, 2) <= bound + 1e-9
    # away from it: the exact inverse
    rng = np.random.default_rng(10)
    c = sample(robot, rng, 300)
    exact = 0
    for i in range(300):
        state.update(robot.configuration(**at(c, i)))
        j_arm = state.arm_task()[0]
        inverse, damping = damped_pinv(j_arm)
        if damping == 0.0:
            exact_inverse = np.linalg.inv(j_arm)
            tolerance = 1e-12 * max(1.0, np.abs(exact_inverse).max())
            np.testing.assert_allclose(inverse, exact_inverse, rtol=0, atol=tolerance)
            exact += 1
    assert exact > 200
    # (2.13) refuses sin(theta3) = 0 and says how close it was
    for theta3 in (0.0, np.pi, np.array([0.5, 0.0])):
        with pytest.raises(SingularConfiguration) as caught:
            thesis_jacobian_inverse(geometry, 0.4, theta3, 0.3)
        assert caught.value.measure <= 1e-12
    assert np.all(np.isfinite(thesis_jacobian_inverse(geometry, 0.4, 1e-9, 0.3)))


# -- vectorisation and the geometry record ------------------------------------------


def test_vectorised_equals_scalar_loop() -> None:
    rng = np.random.default_rng(11)
    geometry = ArmGeometry.from_parameters(load_robot(**CUSTOM).params)
    shape = (4, 3)
    keys = ("x", "y", "phi", "d0", "t1", "t2", "t3", "t4", "v", "w", "dt")
    a = {k: rng.uniform(0.2, 1.2, shape) for k in keys}
    point = rng.normal(size=shape + (3,))

    def pick(i: Any, *names: str) -> list[np.ndarray]:
        return [a[name][i] for name in names]

    arm, level, base = ("d0", "t1", "t2", "t3", "t4"), ("t2", "t3", "t4"), ("x", "y", "phi")
    calls = {
        "tip": lambda i: torch_tip_moving(geometry, *pick(i, *arm)),
        "level": lambda i: torch_tip_level(geometry, *pick(i, "d0", *level)),
        "transform": lambda i: arm_transform(geometry, *pick(i, *arm)),
        "task": lambda i: arm_task_jacobian(geometry, *pick(i, *arm[1:])),
        "thesis": lambda i: thesis_jacobian(geometry, *pick(i, *level)),
        "inverse": lambda i: thesis_jacobian_inverse(geometry, *pick(i, *level)),
        "rotation": lambda i: torch_rotation(geometry, *pick(i, *arm[1:], "phi")),
        "world": lambda i: torch_world(*pick(i, *base), point[i]),
        "pose": lambda i: transform_torch_tip_to_world(geometry, *pick(i, *base, *arm)),
        "jacobian": lambda i: torch_jacobian_world(geometry, *pick(i, "phi", *arm)),
        "velocity": lambda i: torch_velocity(*pick(i, "phi", "x", "y", "v", "w", "d0", "t1")),
        "no_slip": lambda i: no_slip_matrix(a["phi"][i], 0.025, 0.105),
        "qdot": lambda i: platform_qdot(*pick(i, "phi", "v", "w"), 0.025, 0.105),
        "step": lambda i: np.stack(unicycle_step(*pick(i, *base, "v", "w", "dt"))),
    }
    everything = (slice(None), slice(None))
    for name, call in calls.items():
        batch = call(everything)
        if name == "step":
            batch = np.moveaxis(batch, 0, -1)
        for i in np.ndindex(shape):
            scalar = call(i)
            if name == "step":
                scalar = np.moveaxis(scalar, 0, -1)
            np.testing.assert_allclose(batch[i], scalar, rtol=0, atol=1e-15, err_msg=name)
    # broadcasting: one geometry, a scalar d0, a row of angles
    tips = torch_tip_moving(geometry, 0.01, a["t1"][0], 0.3, 0.9, a["t4"])
    assert tips.shape == shape + (3,)


def test_arm_geometry_record() -> None:
    robot = load_robot(**CUSTOM)
    geometry = ArmGeometry.from_parameters(robot.params)
    assert (geometry.l1, geometry.l5, geometry.side, geometry.torch_tilt) == (0.31, 0.19, 1.0, 0.5)
    assert ArmGeometry.from_parameters().side == -1.0
    with pytest.raises(ParameterError):
        ArmGeometry(0.25, -0.25, 0.25, 0.1, 0.25)
    with pytest.raises(ParameterError):
        ArmGeometry(0.25, 0.25, 0.25, 0.1, 0.25, side=0.0)
    with pytest.raises(ParameterError):
        ArmGeometry(0.25, 0.25, 0.25, 0.1, 0.25, torch_tilt=math.nan)


# -- the RobotState fast paths the benchmark relies on (wmm/robot/state.py) -------------


def test_state_fast_check_and_placement_copy() -> None:
    from wmm.exceptions import ConfigurationError

    robot = load_robot()
    state = RobotState(robot)
    q = robot.configuration(theta1=0.1)
    for index in range(robot.nq):
        for bad in (np.nan, np.inf, -np.inf):
            broken = q.copy()
            broken[index] = bad
            with pytest.raises(ConfigurationError):
                state.update(broken)
    with pytest.raises(ConfigurationError):
        state.update(q[:-1])
    state.update(list(q))  # a sequence still goes through the full check
    placement = state.placement()
    before = placement.translation.copy()
    placement.translation[:] = 9.0  # a copy: the state is untouched
    np.testing.assert_allclose(state.placement().translation, before, rtol=0, atol=0)
    state.update(robot.configuration(theta2=0.5))  # and a held placement does not follow the state
    np.testing.assert_allclose(placement.translation, 9.0)
    assert not np.allclose(state.placement().translation, before)
