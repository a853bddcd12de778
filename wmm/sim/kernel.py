"""The closed loop, once: :class:`Kernel` runs a scenario through its stages, controller and actuation.

One control period (LOOP.md; :mod:`wmm.sim.stages.stage` for the parts):

1. the plant's truth at the period's start: the true state, travel, true seam
   reference; the stop policy (:mod:`wmm.sim.stop`) checks the state;
2. the sensing stages, in order, write the :class:`~wmm.sim.belief.Belief`;
3. the controller steps on a state built from the belief alone
   (:class:`~wmm.sim.belief_state.BeliefStateBuilder`); the stop policy checks
   its command and the arm's singularity;
4. the actuation holds the command over the period's integration steps (exact
   unicycle arcs, or the prototype's servo loops);
5. the recorder appends the true errors and state, the command as applied, and
   every stage's columns.

Two integrators: ``"sampled"`` (the real one: the command held, zero-order hold)
and ``"continuous"`` (the law evaluated inside every stage of a classical RK4
step on the closed loop, so that the run approximates the continuous closed loop
of (2.22) to O(h^4): the Lyapunov test; ideal actuation only). Samples are
recorded every control period, or every integration step if asked.

:func:`wmm.sim.simulate` and :func:`wmm.sim.run_experiment` are configurations of
this kernel; the vectorised batch path (:mod:`wmm.sim.batch`) uses the same law
functions and stop policy on arrays.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np
import pinocchio as pin

from wmm.control.controller import Command, Controller, Observation
from wmm.exceptions import ParameterError, SimulationError, WmmError
from wmm.robot.model import RobotModel
from wmm.robot.state import RobotState
from wmm.sim import stop
from wmm.sim.belief import Belief
from wmm.sim.belief_state import BeliefStateBuilder
from wmm.sim.metadata import build_metadata, build_summary
from wmm.sim.plant import Plant
from wmm.sim.recorder import Recorder, ReferenceTable
from wmm.sim.result import SimulationResult
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Actuation, Stage
from wmm.sim.start import check_start, start_configuration
from wmm.sim.stop import Stop
from wmm.sim.truth import Truth

logger = logging.getLogger(__name__)

Mode = Literal["sampled", "continuous"]
#: Called with (simulated time [s], duration [s]) about every 1 % of a run.
Progress = Callable[[float, float], None]


class Kernel:
    """One run of ``scenario``: plant, stages, controller, actuation and record.

    Args:
        scenario: what to run (checked when built).
        controller: the controller (reset by the kernel at the first instant).
        robot: the robot, the plant's and the controller's model.
        stages: the sensing and estimation stages, in the order they run.
        actuation: how commands move the plant.
        mode: ``"sampled"`` or ``"continuous"`` (ideal actuation only).
        record_every_step: record every integration step, not only every control period.
        label: the run's mode in the summary and metadata (``"experiment"``, ...); ``mode`` if None.
        experiment: settings recorded under the metadata's ``experiment`` key.
        column_order: the order of the stages' and actuation's columns in the record, if not theirs.
        progress: called with (t [s], duration [s]) about every 1 % of the run.

    Raises:
        ParameterError: a bad mode, the continuous mode with a non-ideal actuation, a
            start outside the joint limits.
        UnreachablePose: a seam that starts out of the arm's reach.
    """

    def __init__(
        self,
        scenario: Scenario,
        controller: Controller,
        robot: RobotModel,
        *,
        stages: Sequence[Stage],
        actuation: Actuation,
        mode: Mode = "sampled",
        record_every_step: bool = False,
        label: str | None = None,
        experiment: dict[str, object] | None = None,
        column_order: Sequence[str] | None = None,
        progress: Progress | None = None,
    ) -> None:
        if mode not in ("sampled", "continuous"):
            raise ParameterError("mode", mode, "'sampled' or 'continuous'")
        if mode == "continuous" and not actuation.ideal:
            raise ParameterError(
                "mode", mode, "'sampled' with a non-ideal actuation (the motors run in steps)"
            )
        self.scenario, self.controller, self.robot = scenario, controller, robot
        self.stages, self.actuation = tuple(stages), actuation
        self.mode, self.every_step = mode, bool(record_every_step)
        self.label = label or mode
        self.experiment = experiment
        self.column_order = tuple(column_order) if column_order is not None else None
        self.progress = progress
        self.plant = Plant(robot, scenario.terrain, caster_offset=scenario.caster_offset,
                           pitch_model=scenario.pitch_model)  # fmt: skip
        self.state = RobotState(robot, start_configuration(scenario, robot, self.plant))
        self.limits = check_start(scenario, self.state)
        self.h, self.substeps, self.n_control = (
            scenario.integration_step,
            scenario.substeps,
            scenario.control_steps,
        )
        fine = 2 if mode == "continuous" else (1 if self.every_step else 0)
        self.stride = self.substeps * fine if fine else 1  # grid points per control period
        self.grid_dt = scenario.control_period / self.stride
        self.refs = ReferenceTable(scenario.seam, self.grid_dt, self.n_control * self.stride)
        self.truth = Truth(self.state, scenario.seam, self.plant, self.refs[0], scenario.control_period)
        self.belief = Belief(self.refs[0], self.state)
        self.builder = BeliefStateBuilder(robot)
        extra = tuple(c for stage in self.stages for c in stage.columns) + actuation.columns
        self.recorder = Recorder(self.state, extra)
        self.q = self.state.q.copy()
        self.s = 0.0
        self.steps_done = 0
        self._reset_controller = True

    # -- one instant ------------------------------------------------------------------

    def _instant(self, j: int, q: np.ndarray, s: float, check: bool) -> Command:
        """Truth at grid point j, the stages, the controller and the stop policy: the command."""
        t = j * self.grid_dt
        if j >= self.refs.size:
            seam = self.scenario.seam
            raise Stop(stop.seam_end(seam.duration, seam.length), t)
        state, truth, belief = self.state, self.truth, self.belief
        state.update(q, check=False)
        if check:
            stop.check_state(q, t, self.limits)
        truth.time, truth.s, truth.reference = t, s, self.refs[j]
        truth.sample = check and j % self.stride == 0
        belief.start_instant(truth.reference)
        for stage in self.stages:
            try:
                stage.sense(truth, belief)
            except WmmError as error:
                raise Stop(stop.stage_failed(stage.name, error), t) from None
        observed = self.builder.build(truth, belief)
        belief.state = observed
        if self._reset_controller:
            self.controller.reset(observed)
            self._reset_controller = False
        observation = Observation(
            t, observed, belief.reference, belief.terrain_rates, belief.terrain_gradient
        )
        try:
            cmd = self.controller.step(observation)
        except WmmError as error:
            raise Stop(f"the controller failed: {error}", t) from None
        stop.check_command(cmd.v, cmd.w, cmd.arm_rates, cmd.wheel_rates, t)
        if cmd.damping > 0.0:
            stop.check_singular(cmd.damping, state.singularity_measure(), t)
        truth.v, truth.w = cmd.v, cmd.w
        return cmd

    def _record(self, j: int, cmd: Command, q: np.ndarray, s: float) -> None:
        a, n = cmd.arm_rates.tolist(), cmd.wheel_rates.tolist()
        velocity = self.plant.velocity(q, s, cmd.v, cmd.w, a, (n[0], n[1]))  # the floor's rates included
        tip_velocity = self.state.jacobian()[:3] @ velocity  # once, for the record and the metrics stages
        truth = self.truth
        truth.record_time, truth.velocity, truth.tip_velocity = j * self.grid_dt, velocity, tip_velocity
        extra: tuple[float, ...] = ()
        for stage in self.stages:
            extra += stage.row()
        extra += self.actuation.row()
        self.recorder.record(j * self.grid_dt, self.state, self.refs[j], cmd, velocity,
                             self.belief.terrain_estimate, extra, torch_velocity=tip_velocity)  # fmt: skip

    # -- the loops --------------------------------------------------------------------

    def run(self) -> SimulationResult:
        """Run to the end and return the record.

        Raises:
            SimulationError: the run stopped early (the stop policy, a stage, the
                controller); ``partial`` holds the record up to then.
        """
        self.controller.set_control_period(self.scenario.control_period)
        for stage in self.stages:
            stage.reset(self.truth, self.belief)
        self.actuation.reset(self.truth)
        period = self._sampled_period if self.mode == "sampled" else self._continuous_period
        every = max(1, self.n_control // 100)
        try:
            for k in range(self.n_control):
                period(k)
                if self.progress is not None and k % every == 0:
                    self.progress(k * self.scenario.control_period, self.scenario.duration)
            j = self.n_control * self.stride
            cmd = self._instant(j, self.q, self.s, check=True)
            self.actuation.start(cmd, self.plant, final=True)
            self._record(j, self.actuation.applied(), self.q, self.s)
        except Stop as signal:
            result = self.result(stopped=signal.message)
            logger.info("%s %s stopped at t = %.3f s: %s", self.label, self.scenario.name, signal.time,
                        signal.message)  # fmt: skip
            raise SimulationError(signal.message, time=signal.time, partial=result) from None
        if self.progress is not None:
            self.progress(self.scenario.duration, self.scenario.duration)
        return self.result(stopped=None)

    def _sampled_period(self, k: int) -> None:
        j = k * self.stride
        q, s = self.q, self.s
        cmd = self._instant(j, q, s, check=True)
        actuation = self.actuation
        actuation.start(cmd, self.plant)
        if not actuation.ideal:
            self.q, self.s = actuation.advance_period(q, s, self.h, self.substeps)
            applied = actuation.applied()
            self._record(j, applied, q, s)  # the state at the period's start, the rates it got
            self.truth.v, self.truth.w = applied.v, applied.w
        elif self.every_step:
            self._record(j, cmd, q, s)
            for i in range(self.substeps):
                if i > 0:
                    self.state.update(q, check=False)
                    self._record(j + i, cmd, q, s)
                q, s = actuation.advance(q, s, self.h)
            self.q, self.s = q, s
        else:
            self._record(j, cmd, q, s)
            self.q, self.s = actuation.advance_period(q, s, self.h, self.substeps)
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
                cmd = self._instant(j + dj, q_stage, s_stage, check=not stages)
                if not stages and (i == 0 or self.every_step):
                    self._record(j, cmd, q, s)
                arm, wheels = cmd.arm_rates.tolist(), cmd.wheel_rates.tolist()
                dq = plant.velocity(q_stage, s_stage, cmd.v, cmd.w, arm, (wheels[0], wheels[1]))
                stages.append((weight, dq, cmd.v))
            total = sum(weight * dq for weight, dq, _ in stages)
            self.q = pin.integrate(model, q, (h / 6.0) * total)
            self.s = s + (h / 6.0) * sum(weight * ds for weight, _, ds in stages)
            plant.snap_terrain(self.q, self.s)
            self.steps_done += 1

    # -- the record -------------------------------------------------------------------

    def result(self, stopped: str | None) -> SimulationResult:
        """The record so far, its summary and metadata."""
        columns = self.recorder.columns()
        if self.column_order is not None:
            base = {name: columns[name] for name in columns if name not in self.column_order}
            columns = {**base, **{name: columns[name] for name in self.column_order}}
        parts: tuple[Stage | Actuation, ...] = (*self.stages, self.actuation)
        steps = self.steps_done
        summary = build_summary(columns, parts, control_steps=steps // self.substeps,
                                integration_steps=steps, mode=self.label, stopped=stopped)  # fmt: skip
        metadata = build_metadata(self.scenario, self.controller, self.robot, mode=self.label,
                                  stages=self.stages, actuation=self.actuation,
                                  experiment=self.experiment)  # fmt: skip
        info = {column.name: column for column in self.recorder.declared}
        return SimulationResult(columns, summary, metadata, info)
