"""The closed loop: :func:`simulate` runs a :class:`~wmm.sim.scenario.Scenario` with a controller.

Two modes:

- ``"sampled"`` (the real one): the controller runs every control period and its
  command is held (zero-order hold) while the plant takes exact unicycle steps of
  the integration step (:class:`~wmm.sim.plant.Plant`).
- ``"continuous"``: the law is evaluated inside the integrator, at every stage of
  a classical RK4 step on the closed loop, so the run approximates the continuous
  closed loop of (2.22) to O(h^4): the Lyapunov test.

Samples are recorded every control period (and every integration step if asked).
A run that diverges (non-finite values, an arm joint past its limits, a
singularity, the seam's end) stops with a :class:`~wmm.exceptions.SimulationError`
carrying the time and the partial :class:`~wmm.sim.result.SimulationResult`.
"""

from __future__ import annotations

import logging
import math
from typing import Literal

import numpy as np
import pinocchio as pin

from wmm.control.controller import Command, Controller, Observation
from wmm.control.lyapunov import LyapunovController
from wmm.exceptions import ParameterError, SimulationError, UnreachablePose, WmmError
from wmm.robot.model import RobotModel, load_robot
from wmm.robot.state import RobotState
from wmm.sim.plant import Plant
from wmm.sim.recorder import Recorder, ReferenceTable
from wmm.sim.result import SimulationResult
from wmm.sim.scenario import Scenario
from wmm.sim.summary import summarize
from wmm.sim.terrain_feed import TerrainFeed

logger = logging.getLogger(__name__)

Mode = Literal["sampled", "continuous"]
#: Smallest singular value of the arm's task Jacobian [m] below which a run stops.
SINGULAR_TOLERANCE = 1e-6


class Stop(Exception):  # noqa: N818 - a signal inside the loop, not an error users see
    """Raised inside a simulation loop to stop it: the reason and the simulated time [s]."""

    def __init__(self, message: str, time: float) -> None:
        self.message, self.time = message, time


def simulate(
    scenario: Scenario,
    controller: Controller | None = None,
    *,
    robot: RobotModel | None = None,
    mode: Mode = "sampled",
    record_every_step: bool = False,
) -> SimulationResult:
    """Run ``scenario`` in closed loop and return its record.

    Args:
        scenario: what to run (checked when built).
        controller: the controller; a :class:`LyapunovController` with the scenario's
            gains and saturation flag if None.
        robot: the robot; loaded from ``scenario.parameters`` if None.
        mode: ``"sampled"`` (zero-order hold) or ``"continuous"`` (the law inside RK4).
        record_every_step: record every integration step instead of every control period.

    Raises:
        ParameterError: a bad mode, or a start outside the joint limits.
        UnreachablePose: a seam that starts out of the arm's reach.
        SimulationError: the run diverged or reached the seam's end; ``partial`` holds
            the record up to then.
    """
    if mode not in ("sampled", "continuous"):
        raise ParameterError("mode", mode, "'sampled' or 'continuous'")
    robot = robot if robot is not None else load_robot(None, arm=scenario.arm, **scenario.parameters)
    controller = controller if controller is not None else LyapunovController(
        scenario.gains, saturate=scenario.saturate
    )  # fmt: skip
    plant = Plant(
        robot, scenario.terrain, caster_offset=scenario.caster_offset, pitch_model=scenario.pitch_model
    )
    x, y, phi = scenario.start_pose
    d0, theta1 = plant.terrain_joints(0.0)
    if len(scenario.start_joints) != len(robot.arm_joints):
        expected = f"{len(robot.arm_joints)} values, for {', '.join(robot.arm_joints)}"
        raise ParameterError("start_joints", scenario.start_joints, expected)
    if robot.is_thesis_arm:
        theta2, theta3, theta4 = scenario.start_joints
        q0 = robot.configuration(
            x=x, y=y, phi=phi, d0=d0, theta1=theta1, theta2=theta2, theta3=theta3, theta4=theta4
        )
    else:
        q0 = robot.configuration(x=x, y=y, phi=phi, d0=d0, theta1=theta1, arm=scenario.start_joints)
    state = RobotState(robot, q0)
    limits = check_start(scenario, state)
    controller.set_control_period(scenario.control_period)
    controller.reset(state)
    loop = _Loop(scenario, controller, plant, state, limits, mode, record_every_step)
    try:
        loop.run()
    except Stop as stop:
        result = loop.result(stopped=stop.message)
        logger.info("simulation %s stopped at t = %.3f s: %s", scenario.name, stop.time, stop.message)
        raise SimulationError(stop.message, time=stop.time, partial=result) from None
    return loop.result(stopped=None)


def check_state(q: np.ndarray, t: float, limits: list[tuple[int, str, float, float]]) -> None:
    """Stop a run whose configuration is not finite or whose arm left ``limits`` (of :func:`check_start`).

    Raises:
        Stop: with the reason and the time t [s].
    """
    values = q.tolist()
    if not math.isfinite(math.fsum(values)):
        raise Stop("the configuration is not finite", t)
    for index, name, lower, upper in limits:
        if not lower <= values[index] <= upper:
            raise Stop(f"{name} = {values[index]:.4f} rad left its limits [{lower:.4f}, {upper:.4f}]", t)


def check_start(scenario: Scenario, state: RobotState) -> list[tuple[int, str, float, float]]:
    """Check the start against the joint limits and the arm's reach; return the limits.

    Returns:
        (q index, joint name, lower, upper) per arm joint: the limits widened by the
        scenario's ``max_joint_excursion``, past which a run stops.

    Raises:
        ParameterError: a start joint outside its limits.
        UnreachablePose: a seam that starts beyond the arm's reach.
    """
    robot = state.robot
    model = robot.model
    limits = []
    margin = scenario.max_joint_excursion
    for name, value in zip(robot.arm_joints, scenario.start_joints, strict=True):
        index = robot.q_index(name)
        lower, upper = float(model.lowerPositionLimit[index]), float(model.upperPositionLimit[index])
        if not lower <= value <= upper:
            expected = f"an angle in [{lower:.4g}, {upper:.4g}] rad"
            raise ParameterError(f"start_joints ({name})", value, expected)
        limits.append((index, name, lower - margin, upper + margin))
    gap = float(np.linalg.norm(scenario.seam.reference(0.0).position - state.torch_position))
    if robot.reach is not None:
        if gap > robot.reach:
            raise UnreachablePose(
                f"the seam starts {gap:.3f} m from the torch; the links of {robot.arm_name} reach "
                f"at most {robot.reach:.3f} m"
            )
        return limits
    reach = float(robot.params["l2"]) + float(robot.params["l3"])
    if gap > reach:
        raise UnreachablePose(
            f"the seam starts {gap:.3f} m from the torch; the arm's links (l2 + l3) reach {reach:.3f} m"
        )
    return limits


class _Loop:
    """One run's mutable bookkeeping (private to :func:`simulate`)."""

    def __init__(self, scenario, controller, plant, state, limits, mode, every_step) -> None:  # noqa: ANN001
        self.scenario, self.controller, self.plant, self.state = scenario, controller, plant, state
        self.limits, self.mode, self.every_step = limits, mode, every_step
        self.h = scenario.integration_step
        self.substeps = scenario.substeps
        self.n_control = scenario.control_steps
        fine = 2 if mode == "continuous" else (1 if every_step else 0)
        self.stride = self.substeps * fine if fine else 1  # grid points per control period
        self.grid_dt = scenario.control_period / self.stride
        self.refs = ReferenceTable(scenario.seam, self.grid_dt, self.n_control * self.stride)
        self.recorder = Recorder(state)
        self.terrain_feed = TerrainFeed(scenario, plant)
        self.q = state.q.copy()
        self.s = 0.0
        self.steps_done = 0
        self._last_v = 0.0
        self.time = 0.0

    # -- pieces ---------------------------------------------------------------------

    def _command(self, j: int, q: np.ndarray, s: float, check: bool) -> Command:
        """Update the state to q and call the controller at grid point j."""
        t = j * self.grid_dt
        if j >= self.refs.size:
            seam = self.scenario.seam
            raise Stop(f"the seam ends at t = {seam.duration:.6g} s (length {seam.length:.6g} m)", t)
        state = self.state
        state.update(q, check=False)
        if check:
            self._check_state(q, t)
        try:  # the estimator is updated at the control instants only (held in RK4 stages)
            sample = check and j % self.stride == 0
            rates, gradient = self.terrain_feed.observe(t, s, self._last_v, sample=sample)
        except WmmError as error:
            raise Stop(f"the terrain estimator failed: {error}", t) from None
        try:
            cmd = self.controller.step(Observation(t, state, self.refs[j], rates, gradient))
        except WmmError as error:
            raise Stop(f"the controller failed: {error}", t) from None
        if not math.isfinite(cmd.v + cmd.w + float(cmd.arm_rates.sum()) + float(cmd.wheel_rates.sum())):
            raise Stop(f"non-finite command v={cmd.v}, w={cmd.w}, arm={cmd.arm_rates.tolist()}", t)
        if cmd.damping > 0.0 and state.singularity_measure() < SINGULAR_TOLERANCE:
            raise Stop(f"the arm is singular (measure {state.singularity_measure():.3g} m)", t)
        self._last_v = cmd.v
        return cmd

    def _check_state(self, q: np.ndarray, t: float) -> None:
        check_state(q, t, self.limits)

    def _record(self, j: int, cmd: Command, q: np.ndarray, s: float) -> None:
        velocity = self.plant.velocity(q, s, cmd.v, cmd.w, cmd.arm_rates, cmd.wheel_rates)  # floor included
        self.recorder.record(
            j * self.grid_dt, self.state, self.refs[j], cmd, velocity, self.terrain_feed.believed_joints
        )
        self.time = j * self.grid_dt

    # -- the loops ------------------------------------------------------------------

    def run(self) -> None:
        self._last_v = 0.0
        self.terrain_feed.reset()
        step = self._sampled_period if self.mode == "sampled" else self._continuous_period
        for k in range(self.n_control):
            step(k)
        j = self.n_control * self.stride
        cmd = self._command(j, self.q, self.s, check=True)
        self._record(j, cmd, self.q, self.s)

    def _sampled_period(self, k: int) -> None:
        j = k * self.stride
        cmd = self._command(j, self.q, self.s, check=True)
        self._record(j, cmd, self.q, self.s)
        arm, wheels = cmd.arm_rates.tolist(), cmd.wheel_rates.tolist()
        hold, h, v, w = self.plant.hold, self.h, cmd.v, cmd.w
        q, s = self.q, self.s
        for i in range(self.substeps):
            if self.every_step and i > 0:
                self.state.update(q, check=False)
                self._record(j + i, cmd, q, s)
            q, s = hold(q, s, v, w, arm, wheels, h)
        self.q, self.s = q, s
        self.steps_done += self.substeps

    def _continuous_period(self, k: int) -> None:
        h, model, plant = self.h, self.plant.model, self.plant
        for i in range(self.substeps):
            j = (k * self.substeps + i) * 2
            q, s = self.q, self.s
            stages: list[tuple[float, np.ndarray, float]] = []
            for a, dj, weight in ((0.0, 0, 1.0), (0.5, 1, 2.0), (0.5, 1, 2.0), (1.0, 2, 1.0)):
                if stages:
                    dq_prev, ds_prev = stages[-1][1], stages[-1][2]
                    q_stage, s_stage = pin.integrate(model, q, a * h * dq_prev), s + a * h * ds_prev
                    plant.snap_terrain(q_stage, s_stage)
                else:
                    q_stage, s_stage = q, s
                cmd = self._command(j + dj, q_stage, s_stage, check=not stages)
                if not stages and (i == 0 or self.every_step):
                    self._record(j, cmd, q, s)
                dq = plant.velocity(q_stage, s_stage, cmd.v, cmd.w, cmd.arm_rates, cmd.wheel_rates)
                stages.append((weight, dq, cmd.v))
            total = sum(weight * dq for weight, dq, _ in stages)
            self.q = pin.integrate(model, q, (h / 6.0) * total)
            self.s = s + (h / 6.0) * sum(weight * ds for weight, _, ds in stages)
            plant.snap_terrain(self.q, self.s)
            self.steps_done += 1

    # -- the record -----------------------------------------------------------------

    def result(self, stopped: str | None) -> SimulationResult:
        scenario, controller = self.scenario, self.controller
        columns = self.recorder.columns()
        summary = summarize(
            columns,
            n_control_steps=self.steps_done // self.substeps,
            n_integration_steps=self.steps_done,
            mode=self.mode,
            stopped=stopped,
        )
        from wmm import __version__

        metadata = {
            "scenario": scenario.name,
            "seam": repr(scenario.seam),
            "controller": controller.name,
            "controller_parameters": dict(controller.parameters),
            "mode": self.mode,
            "duration": scenario.duration,
            "control_period": scenario.control_period,
            "integration_step": scenario.integration_step,
            "start_pose": list(scenario.start_pose),
            "start_joints": list(scenario.start_joints),
            "terrain": None if scenario.terrain is None else repr(scenario.terrain),
            "pitch_model": scenario.pitch_model,
            "caster_offset": scenario.caster_offset,
            "compensation": scenario.compensation,
            **(
                {
                    "estimator": scenario.estimator,
                    "floor_behind": scenario.floor_behind,
                    "tracking_wavenumber": scenario.tracking_wavenumber,
                    "chord_window": scenario.chord_window,
                    "tilt_sensor": _sensor_metadata(self.terrain_feed),
                }
                if scenario.compensation == "estimated"
                else {}
            ),
            "description_parameters": dict(self.state.robot.params.overrides()),
            **({} if self.state.robot.arm is None else {"arm": self.state.robot.arm.describe()}),
            "wmm_version": __version__,
        }
        return SimulationResult(columns, summary, metadata)


def _sensor_metadata(feed: TerrainFeed) -> dict[str, object] | None:
    """The tilt sensor's settings, for a result's metadata."""
    sensor = feed.sensor
    if sensor is None:
        return None
    names = ("noise_std", "bias", "bandwidth", "sample_period", "resolution", "seed")
    return {name: getattr(sensor, name) for name in names}
