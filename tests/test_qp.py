"""The QP resolved-rate controller: problem, solvers, failure, closed loop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.control.controller import Observation
from wmm.control.qp import (
    QPBuilder,
    QPController,
    QPProblem,
    QPSettings,
    make_solver,
)
from wmm.exceptions import ConfigurationError, NoSolution, ParameterError, SolverNotFound, WmmError
from wmm.robot import RobotState
from wmm.sim import preset, simulate

# Relative to the step's norm; daqp (active set, exact to round-off) is the reference.
SOLVER_TOLERANCE = {"osqp": 1e-6, "proxqp": 1e-6, "qpsolvers:daqp": 1e-9, "qpsolvers:osqp": 1e-6}


def start_state(robot, scenario) -> RobotState:
    x, y, phi = scenario.start_pose
    theta2, theta3, theta4 = scenario.start_joints
    return RobotState(
        robot, robot.configuration(x=x, y=y, phi=phi, theta2=theta2, theta3=theta3, theta4=theta4)
    )


@pytest.fixture(scope="module")
def straight():
    return preset("straight")


def test_problem_is_built_without_a_solver(robot, straight):
    state = start_state(robot, straight)
    problem = QPBuilder(state, QPSettings(), 0.01).build(straight.seam.reference(0.0))
    assert problem.P.shape == (5, 5) and problem.G.shape == (4, 5)
    np.testing.assert_allclose(problem.P, problem.P.T, atol=1e-15)
    assert np.linalg.eigvalsh(problem.P).min() > 0.0
    problem.check()


def test_one_task_without_active_constraints_is_least_squares(robot, straight, rng):
    """Position task only: the QP step is the regularised least-squares minimiser."""
    settings = QPSettings(
        heading_weight=0.0,
        level_weight=0.0,
        lever_weight=0.0,
        regularisation=1e-4,
        wheel_limits=False,
        joint_limits=False,
    )
    state = start_state(robot, straight)
    builder = QPBuilder(state, settings, 0.01)
    solver = make_solver("daqp")
    for t in rng.uniform(0.0, 5.0, size=10):
        reference = straight.seam.reference(float(t))
        problem = builder.build(reference)
        u = solver.solve(problem).unwrap(problem)
        slack = np.concatenate((problem.h - problem.G @ u, u - problem.lb, problem.ub - u))
        assert slack.min() > 1e-6  # no constraint active
        # The same least squares, built independently from RobotState.velocity.
        jacobian = state.jacobian()[:3]
        columns = [
            state.velocity(1.0, 0.0),
            state.velocity(0.0, 1.0),
            state.velocity(0.0, 0.0, arm_rates=(1.0, 0.0, 0.0)),
            state.velocity(0.0, 0.0, arm_rates=(0.0, 1.0, 0.0)),
            state.velocity(0.0, 0.0, arm_rates=(0.0, 0.0, 1.0)),
        ]
        a = jacobian @ np.column_stack(columns)
        tip = state.torch_position
        desired = reference.velocity + settings.position_gain * (reference.position - tip)
        lateral = state.torch_in_moving_frame()[1]
        feed_forward = np.array(
            [reference.speed + reference.turn_rate * lateral, reference.turn_rate, 0, 0, 0]
        )
        eps = settings.regularisation
        expected = np.linalg.solve(a.T @ a + eps * np.eye(5), a.T @ desired + eps * feed_forward)
        np.testing.assert_allclose(u, expected, rtol=1e-8, atol=1e-10)


def random_problems(robot, rng, count=20):
    """Problems from random starts near the straight preset, some with active bounds."""
    scenario = preset("straight")
    problems = []
    for k in range(count):
        offset = rng.normal(size=2) * 0.02
        state = start_state(robot, scenario)
        q = robot.configuration(
            x=scenario.start_pose[0] + offset[0],
            y=scenario.start_pose[1] + offset[1],
            phi=scenario.start_pose[2] + rng.normal() * 0.3,
            theta2=rng.uniform(0.2, 0.8),
            theta3=rng.uniform(0.3, 1.2),
            theta4=rng.uniform(0.1, 0.9),
        )
        state.update(q)
        settings = QPSettings(position_gain=5.0 if k % 2 else 80.0)  # large gains hit the wheel limits
        problems.append(QPBuilder(state, settings, 0.01).build(scenario.seam.reference(0.0)))
    return problems


@pytest.mark.parametrize("name", sorted(SOLVER_TOLERANCE))
def test_every_solver_agrees_with_the_reference(robot, rng, name):
    try:
        solver = make_solver(name)
    except SolverNotFound as missing:
        pytest.skip(str(missing))
    reference = make_solver("daqp")
    active = 0
    for problem in random_problems(robot, rng):
        expected = reference.solve(problem).unwrap(problem)
        got = solver.solve(problem).unwrap(problem)
        scale = max(1.0, float(np.linalg.norm(expected)))
        assert np.linalg.norm(got - expected) <= SOLVER_TOLERANCE[name] * scale, name
        slack = np.concatenate(
            (problem.h - problem.G @ expected, expected - problem.lb, problem.ub - expected)
        )
        active += slack.min() < 1e-9
    assert active > 0  # some problems did bind a limit


def test_the_reference_satisfies_kkt(robot, rng):
    """daqp's answers are optimal: stationarity with non-negative multipliers on the active set."""
    solver = make_solver("daqp")
    for problem in random_problems(robot, rng):
        x = solver.solve(problem).unwrap(problem)
        rows = [np.eye(5)[i] for i in range(5) if x[i] >= problem.ub[i] - 1e-9]
        rows += [-np.eye(5)[i] for i in range(5) if x[i] <= problem.lb[i] + 1e-9]
        rows += [problem.G[i] for i in range(4) if problem.G[i] @ x >= problem.h[i] - 1e-9]
        gradient = problem.P @ x + problem.q
        if not rows:
            assert np.linalg.norm(gradient) < 1e-9
            continue
        normals = np.array(rows)
        multipliers, *_ = np.linalg.lstsq(normals.T, -gradient, rcond=None)
        assert np.linalg.norm(normals.T @ multipliers + gradient) < 1e-8 * max(1.0, np.linalg.norm(gradient))
        assert multipliers.min() > -1e-8
        assert problem.violation(x) < 1e-9


def infeasible_problem() -> QPProblem:
    # x0 <= -1 and x0 >= 1
    return QPProblem(
        P=np.eye(2),
        q=np.zeros(2),
        G=np.array([[1.0, 0.0], [-1.0, 0.0]]),
        h=np.array([-1.0, -1.0]),
        lb=np.full(2, -10.0),
        ub=np.full(2, 10.0),
        names=("a", "b"),
    )


@pytest.mark.parametrize("name", ["daqp", "osqp", "proxqp"])
def test_an_infeasible_problem_is_a_typed_failure(name):
    try:
        solver = make_solver(name)
    except SolverNotFound as missing:
        pytest.skip(str(missing))
    problem = infeasible_problem()
    solution = solver.solve(problem)
    assert not solution.found and solution.x is None
    assert "infeasible" in solution.status.lower()
    with pytest.raises(NoSolution) as caught:
        solution.unwrap(problem)
    assert caught.value.problem is problem and caught.value.status == solution.status


def test_nan_is_refused_before_the_solver(robot, straight):
    problem = infeasible_problem()._replace(q=np.array([np.nan, 0.0]))
    with pytest.raises(ConfigurationError, match="q"):
        make_solver("daqp").solve(problem)
    crossed = infeasible_problem()._replace(lb=np.array([1.0, 0.0]), ub=np.array([0.0, 1.0]))
    with pytest.raises(ConfigurationError, match="a"):
        make_solver("daqp").solve(crossed)
    state = start_state(robot, straight)
    builder = QPBuilder(state, QPSettings(), 0.01)
    reference = straight.seam.reference(0.0)
    bad = type(reference)(**{**reference.__dict__, "speed": math.nan})
    with pytest.raises(ConfigurationError):
        builder.build(bad)
    with pytest.raises(ConfigurationError):
        builder.build(reference, terrain_rates=(math.inf, 0.0))


def test_bad_settings_and_unknown_solvers():
    with pytest.raises(ParameterError):
        QPSettings(position_gain=-1.0)
    with pytest.raises(ParameterError):
        QPSettings(limit_margin=0.7)
    with pytest.raises(ParameterError):
        make_solver("gurobi")
    with pytest.raises(WmmError):
        make_solver("qpsolvers:nosuchsolver")


@pytest.fixture(scope="module")
def closed_loop():
    """Both presets under the QP and under the unsaturated Lyapunov law, 60 s."""
    runs = {}
    for name in ("straight", "arc"):
        scenario = preset(name)
        runs[name, "qp"] = simulate(scenario, QPController(control_period=scenario.control_period))
        runs[name, "lyapunov"] = simulate(scenario)
    return runs


@pytest.mark.parametrize("name", ["straight", "arc"])
def test_qp_converges(closed_loop, name):
    result = closed_loop[name, "qp"]
    assert result.summary["final_position_error"] < 1e-4
    assert abs(result["e4"][-1]) < 1e-4
    assert result.summary["settling_time"] is not None


def test_qp_keeps_every_limit_where_the_lyapunov_law_does_not(closed_loop, robot):
    wheel_limit = float(robot.params["wheel_velocity_limit"])
    joint_limit = float(robot.params["joint_velocity_limit"])
    lyapunov = closed_loop["arc", "lyapunov"]
    assert lyapunov.summary["peak_wheel_rate"] > wheel_limit  # the arc asks for ~23.4 rad/s
    for name in ("straight", "arc"):
        result = closed_loop[name, "qp"]
        wheels = np.abs(np.column_stack((result["wheel_left"], result["wheel_right"])))
        assert wheels.max() <= wheel_limit * (1 + 1e-9)
        rates = np.abs(np.column_stack([result[f"theta{k}_rate"] for k in (2, 3, 4)]))
        assert rates.max() <= joint_limit * (1 + 1e-9)
        for k, joint in zip((2, 3, 4), ("joint2", "joint3", "joint4"), strict=True):
            index = robot.q_index(joint)
            lower, upper = robot.model.lowerPositionLimit[index], robot.model.upperPositionLimit[index]
            assert lower <= result[f"theta{k}"].min() and result[f"theta{k}"].max() <= upper


def test_arc_brings_the_torch_abeam_the_axle(closed_loop):
    assert abs(closed_loop["arc", "qp"]["P_mx"][-1]) < 1e-4
    assert closed_loop["straight", "qp"]["P_mx"][-1] > 0.4  # keeps its reach on a straight seam


def test_qp_run_is_deterministic(straight):
    short = straight.with_changes(duration=2.0)
    first = simulate(short, QPController())
    second = simulate(short, QPController())
    for name in first.columns:
        np.testing.assert_array_equal(first[name], second[name])


def test_observation_path_matches_the_builder(robot, straight):
    state = start_state(robot, straight)
    controller = QPController()
    controller.reset(state)
    command = controller.step(Observation(0.0, state, straight.seam.reference(0.0)))
    assert command.wheel_rates == pytest.approx(state.wheel_rates(command.v, command.w))
    assert math.isnan(command.V)


def test_acceleration_limits_bound_each_change(straight):
    limit = 0.2  # [m/s^2 for v, rad/s^2 for w and the arm]
    scenario = straight.with_changes(duration=3.0)
    result = simulate(scenario, QPController(QPSettings(acceleration_limit=limit)))
    step = limit * scenario.control_period
    for name in ("v", "w", "theta2_rate", "theta3_rate", "theta4_rate"):
        assert np.abs(np.diff(result[name])).max() <= step * (1 + 1e-9), name
    free = simulate(scenario, QPController())
    assert np.abs(np.diff(free["w"])).max() > step  # without the limit the command jumps


def test_true_terrain_compensation_through_the_speed_column(robot):
    """The floor's motion of the torch is J_terrain gradient v: exact at the v the QP picks."""
    from wmm.control.controller import Observation as Seen
    from wmm.paths import StraightSeam

    scenario = preset("terrain", robot=robot, duration=5.0)
    heading = math.radians(30.0)
    start = simulate(scenario.with_changes(duration=0.01), robot=robot)  # the preset's start on its floor
    q = robot.configuration(
        phi=heading, d0=start["d0"][0], theta1=start["theta1"][0], theta2=start["theta2"][0],
        theta3=start["theta3"][0], theta4=start["theta4"][0],
    )  # fmt: skip
    torch = RobotState(robot, q).torch_position
    on_seam = scenario.with_changes(seam=StraightSeam(torch, heading, 0.1), start_pose=(0.0, 0.0, heading))

    class PreviousSpeed(QPController):
        def step(self, observation):
            o = observation
            return super().step(Seen(o.time, o.state, o.reference, o.terrain_rates))

    exact = np.abs(simulate(on_seam, QPController(), robot=robot)["e3"]).max()
    lagging = np.abs(simulate(on_seam, PreviousSpeed(), robot=robot)["e3"]).max()
    assert exact <= 1e-4  # the 10 ms hold alone
    assert lagging > 2.0 * exact


def test_the_simulator_gives_the_qp_its_control_period(straight):
    """Acceleration and position bounds are per period: the QP must hold its command for the scenario's."""
    controller = QPController(QPSettings(acceleration_limit=0.2))  # built for 10 ms
    scenario = straight.with_changes(duration=1.0, control_period=0.005)
    result = simulate(scenario, controller)
    assert controller.control_period == 0.005
    assert np.abs(np.diff(result["w"])).max() <= 0.2 * 0.005 * (1 + 1e-9)
