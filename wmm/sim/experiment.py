"""The thesis's experiment (4.2), emulated: sensors, controller, servo loops and plant at the DSP's rate.

Every DSP period T (10 ms, or 5 ms) :func:`run_experiment` does what the prototype did:

1. **Sensors** read the true state: the two-roller sensor gives e1, e2 and e4
   against the seam (:class:`~wmm.sensors.RollerSensor`), the joint potentiometers
   theta2..theta4 (:class:`~wmm.sensors.Potentiometer`), the tilt sensor the pitch
   theta1 (:class:`~wmm.sensors.TiltSensor`); d0 is taken as true (estimating it
   from the tilt is the terrain compensation's business).
2. **A measured state**: the controller keeps its protocol and sees a
   :class:`~wmm.robot.RobotState` built from the readings alone. Its heading is
   ``phi_r - e4``; its joints are the measured ones; the torch tip is put where the
   measured errors say, ``W = R - R(phi) [e1, e2]`` (2.16 inverted), and the
   platform centre where the measured joints then put it. Any controller on the
   :class:`~wmm.control.Controller` protocol (Lyapunov, QP) runs on it unchanged.
   e3 is not measured by the rollers: the controller gets it from the measured
   joints, as the prototype would.
3. **The controller** returns wheel and joint rates; five **servo loops**
   (:class:`~wmm.actuators.Servo`: encoder, the law (3.8), PWM, motor, backlash)
   turn them into the actual rates over the period.
4. **The plant** (:class:`~wmm.sim.plant.Plant`) integrates the actual rates at the
   scenario's integration step; the platform's (v, w) follow from the actual wheel
   rates (2.1).

With :meth:`ExperimentSettings.ideal` (no noise, quantisation, backlash or loops)
the loop is the simulator's, step for step, and gives its numbers to round-off.
The result is a :class:`~wmm.sim.result.SimulationResult` with the simulator's
columns (errors, rates and angles **true**; rates as applied) and more:
``e1_measured`` .. ``e4_measured``, ``theta1_measured`` .. ``theta4_measured``,
``<motor>_command`` and ``<motor>_measured`` (the encoder's estimate) for the five
motors (``wheel_left``, ``wheel_right``, ``theta2_rate`` .. ``theta4_rate``),
``duty_<motor>``, ``pwm_saturated`` and ``rollers_clipped`` (a roller left its stroke:
the arc preset's 0.26 m transient does, with the default 0.1 m stroke).
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace
from typing import Literal

import numpy as np

from wmm.actuators.backlash import Backlash
from wmm.actuators.servo import Servo
from wmm.control.controller import Command, Controller, Observation
from wmm.control.lyapunov import LyapunovController
from wmm.exceptions import ArmNotSupported, SimulationError, WmmError
from wmm.robot.model import ARM_JOINTS, TORCH_TIP, RobotModel, load_robot
from wmm.robot.state import RobotState
from wmm.sensors.potentiometer import JOINT_SPAN, Potentiometer
from wmm.sensors.rollers import RollerSensor
from wmm.sensors.tilt import TiltSensor
from wmm.sim.experiment_settings import ExperimentSettings
from wmm.sim.plant import Plant
from wmm.sim.recorder import Recorder, ReferenceTable
from wmm.sim.result import SimulationResult
from wmm.sim.scenario import Scenario
from wmm.sim.simulator import Stop, check_start, check_state
from wmm.sim.summary import summarize
from wmm.sim.terrain_feed import TerrainFeed

logger = logging.getLogger(__name__)

#: The five motors, in the order of the servo list: the record's rate columns.
MOTORS = ("wheel_left", "wheel_right", "theta2_rate", "theta3_rate", "theta4_rate")
#: Columns the emulation adds to :data:`~wmm.sim.result.COLUMNS`.
EXPERIMENT_COLUMNS: tuple[str, ...] = (
    *(f"e{k}_measured" for k in (1, 2, 3, 4)),
    *(f"theta{k}_measured" for k in (1, 2, 3, 4)),
    *(f"{m}_command" for m in MOTORS),
    *(f"{m}_measured" for m in MOTORS),
    *(f"duty_{m}" for m in MOTORS),
    "pwm_saturated",
    "rollers_clipped",
)


def run_experiment(
    scenario: Scenario,
    controller: Controller | None = None,
    *,
    settings: ExperimentSettings | None = None,
    robot: RobotModel | None = None,
) -> SimulationResult:
    """Emulate the experiment of 4.2 on ``scenario``; return its record.

    Args:
        scenario: what to run; its control period is replaced by ``settings.period``.
        controller: any controller; the scenario's Lyapunov law if None.
        settings: the prototype's imperfections; :class:`ExperimentSettings` () if None.
        robot: the robot; loaded from ``scenario.parameters`` if None.

    Raises:
        ParameterError: a period the integration step does not divide, a start outside
            the joint limits, or (with ``scenario.saturate``) rate limits the supply cannot reach.
        UnreachablePose: a seam that starts out of the arm's reach.
        SimulationError: the run diverged or reached the seam's end (``partial`` holds the record).
        ArmNotSupported: a scenario or robot with another arm than the thesis's (the
            emulation models its three potentiometers and motors).
    """
    if scenario.arm is not None or (robot is not None and not robot.is_thesis_arm):
        raise ArmNotSupported(
            "the experiment's emulation (4.2) models the thesis arm's three potentiometers and motors: "
            "simulate another arm without --experiment",
            arm=str(getattr(scenario.arm, "arm", None) or getattr(robot, "arm_name", "")),
        )
    settings = settings if settings is not None else ExperimentSettings()
    scenario = scenario.with_changes(control_period=settings.period)
    robot = robot if robot is not None else load_robot(None, **scenario.parameters)
    if scenario.saturate:
        settings.wheel_motor.check_reachable(float(robot.params["wheel_velocity_limit"]),
                                             name="wheel_velocity_limit")  # fmt: skip
        settings.arm_motor.check_reachable(float(robot.params["joint_velocity_limit"]),
                                           name="joint_velocity_limit")  # fmt: skip
    controller = controller if controller is not None else LyapunovController(
        scenario.gains, saturate=scenario.saturate
    )  # fmt: skip
    loop = _Experiment(scenario, controller, settings, robot)
    try:
        loop.run()
    except Stop as stop:
        logger.info("experiment %s stopped at t = %.3f s: %s", scenario.name, stop.time, stop.message)
        raise SimulationError(stop.message, time=stop.time, partial=loop.result(stop.message)) from None
    return loop.result(None)


class _Experiment:
    """One emulated run's state (private to :func:`run_experiment`)."""

    def __init__(self, scenario: Scenario, controller: Controller, settings: ExperimentSettings,
                 robot: RobotModel) -> None:  # fmt: skip
        self.scenario, self.controller, self.settings, self.robot = scenario, controller, settings, robot
        self.plant = Plant(robot, scenario.terrain, caster_offset=scenario.caster_offset,
                           pitch_model=scenario.pitch_model)  # fmt: skip
        x, y, phi = scenario.start_pose
        d0, theta1 = self.plant.terrain_joints(0.0)
        theta2, theta3, theta4 = scenario.start_joints
        q0 = robot.configuration(x=x, y=y, phi=phi, d0=d0, theta1=theta1, theta2=theta2, theta3=theta3,
                                 theta4=theta4)  # fmt: skip
        self.true = RobotState(robot, q0)
        self.measured = RobotState(robot, q0)
        self._scratch = RobotState(robot, q0)
        self.limits = check_start(scenario, self.true)
        self.q, self.s = q0.copy(), 0.0
        self.h, self.substeps, self.n = scenario.integration_step, scenario.substeps, scenario.control_steps
        self.period = scenario.control_period
        self.refs = ReferenceTable(scenario.seam, self.period, self.n)
        self.recorder = Recorder(self.true)
        self.extra: list[tuple[float, ...]] = []
        self.steps_done = 0
        self.last_v = 0.0
        # The terrain the controller compensates, as the simulator gives it: the true
        # floor, the tilt-sensor estimate (its own sensor model), or none.
        self.feed = TerrainFeed(scenario, self.plant)
        self.feed.reset()
        self._clipped = False
        self._tip = robot.frame_id(TORCH_TIP)
        self._ix, self._iy, self._iyaw = (robot.q_index(n) for n in ("base_x", "base_y", "base_yaw"))
        self._iz, self._ip = robot.q_index("terrain_z"), robot.q_index("terrain_pitch")
        self._arm = [robot.q_index(n) for n in ARM_JOINTS]
        self._r, self._b = float(robot.params["r"]), float(robot.params["b"])
        self._build_instruments(q0)
        controller.set_control_period(self.period)
        controller.reset(self.measured)

    def _build_instruments(self, q0: np.ndarray) -> None:
        st, seed = self.settings, self.settings.seed
        side: Literal["right", "left"] = "right" if self.robot.params["torch_side"] == "right" else "left"
        self.rollers = RollerSensor(st.roller_baseline, stroke=st.roller_stroke, bits=st.adc_bits,
                                    noise_std=st.roller_noise, odometer_resolution=st.odometer_resolution,
                                    odometer_noise=st.odometer_noise, side=side, seed=seed)  # fmt: skip
        self.pots = [Potentiometer(JOINT_SPAN, st.adc_bits, st.joint_noise, seed + 10 + k) for k in range(3)]
        self.tilt = TiltSensor(seed=seed + 20) if st.tilt_noise else TiltSensor.ideal(self.period)
        self.ideal = not st.motor_loops and st.wheel_backlash == 0.0 and st.arm_backlash == 0.0
        self.servos: list[Servo] = []
        self.plays: list[Backlash] = []
        angles = [0.0, 0.0] + [float(q0[k]) for k in self._arm]
        for k, angle in enumerate(angles):
            motor = st.wheel_motor if k < 2 else st.arm_motor
            play = st.wheel_backlash if k < 2 else st.arm_backlash
            if st.motor_loops:
                servo = Servo(motor, gain=st.loop_gain, period=self.period, discretisation=st.discretisation,
                              pulses_per_revolution=st.pulses_per_revolution, pwm_counts=st.pwm_counts,
                              backlash=play)  # fmt: skip
                servo.reset(0.0, angle)
                self.servos.append(servo)
            else:
                backlash = Backlash(play)
                backlash.reset(angle)
                self.plays.append(backlash)

    # -- one period -------------------------------------------------------------------

    def _sense(self, k: int) -> tuple[Observation, tuple[float, ...]]:
        """Read the sensors at sample k and build the controller's measured observation."""
        t, ref, q = k * self.period, self.refs[k], self.q
        self.true.update(q, check=False)
        self._check_state(q, t)
        c, s = float(q[self._iyaw]), float(q[self._iyaw + 1])
        x_w, y_w, _ = self.true.data.oMf[self._tip].translation.tolist()
        x_r, y_r, z_r = ref.position.tolist()
        dx, dy = x_r - x_w, y_r - y_w
        e4 = float(ref.heading) - math.atan2(s, c)
        v_r = float(ref.speed)
        curvature = float(ref.turn_rate) / v_r if v_r > 0.0 else 0.0
        reading = self.rollers.measure(c * dx + s * dy, c * dy - s * dx, e4, curvature=curvature,
                                       arc_length=float(ref.arc_length))  # fmt: skip
        joints = [pot.measure(float(q[i])) for pot, i in zip(self.pots, self._arm, strict=True)]
        theta1 = self.tilt.measure(float(q[self._ip]), self.period)
        d0 = float(q[self._iz])
        phi = float(ref.heading) - reading.e4
        scratch = self._scratch
        scratch.update(self.robot.configuration(phi=phi, d0=d0, theta1=theta1, theta2=joints[0],
                                                theta3=joints[1], theta4=joints[2]), check=False)  # fmt: skip
        ox, oy, oz = scratch.data.oMf[self._tip].translation.tolist()
        cm, sm = math.cos(phi), math.sin(phi)
        wx = x_r - (cm * reading.e1 - sm * reading.e2)  # (2.16) inverted
        wy = y_r - (sm * reading.e1 + cm * reading.e2)
        qm = scratch.q.copy()
        qm[self._ix], qm[self._iy] = wx - ox, wy - oy
        self.measured.update(qm, check=False)
        try:
            rates, gradient = self.feed.observe(t, self.s, self.last_v, sample=True)
        except WmmError as error:
            raise Stop(f"the terrain estimator failed: {error}", t) from None
        self._clipped = reading.clipped
        measured = (reading.e1, reading.e2, z_r - oz, reading.e4, theta1, *joints)
        return Observation(t, self.measured, ref, rates, gradient), measured

    def _command(self, observation: Observation) -> Command:
        try:
            cmd = self.controller.step(observation)
        except WmmError as error:
            raise Stop(f"the controller failed: {error}", observation.time) from None
        if not math.isfinite(cmd.v + cmd.w + float(cmd.arm_rates.sum()) + float(cmd.wheel_rates.sum())):
            raise Stop(f"non-finite command v={cmd.v}, w={cmd.w}, arm={cmd.arm_rates.tolist()}",
                        observation.time)  # fmt: skip
        return cmd

    def _period(self, k: int, final: bool = False) -> None:
        observation, measured = self._sense(k)
        cmd = self._command(observation)
        commanded = cmd.wheel_rates.tolist() + cmd.arm_rates.tolist()
        h, plant, q, s = self.h, self.plant, self.q, self.s
        sensed = commanded
        if final or self.ideal:
            mean = commanded
            v, w = cmd.v, cmd.w
            if not final:
                arm, wheels = (mean[2], mean[3], mean[4]), (mean[0], mean[1])
                for _ in range(self.substeps):
                    q, s = plant.hold(q, s, v, w, arm, wheels, h)
        else:
            if self.servos:
                sensed = [servo.sample(rate) for servo, rate in zip(self.servos, commanded, strict=True)]
            total = [0.0] * 5
            r, b = self._r, self._b
            for _ in range(self.substeps):
                rates = self._advance(commanded, h)
                total = [a + x for a, x in zip(total, rates, strict=True)]
                left, right = rates[0], rates[1]
                q, s = plant.hold(q, s, 0.5 * r * (left + right), 0.5 * r * (right - left) / b,
                                  (rates[2], rates[3], rates[4]), (left, right), h)  # fmt: skip
            mean = [x / self.substeps for x in total]
            v, w = 0.5 * r * (mean[0] + mean[1]), 0.5 * r * (mean[1] - mean[0]) / b
        applied = replace(cmd, v=v, w=w, wheel_rates=np.array(mean[:2]), arm_rates=np.array(mean[2:]))
        self._record(k, applied, observation, measured, commanded, sensed)
        self.last_v = v
        if not final:
            self.q, self.s = q, s
            self.steps_done += self.substeps

    def _advance(self, commanded: list[float], h: float) -> list[float]:
        if self.servos:
            return [servo.advance(h) for servo in self.servos]
        out = []
        for play, rate in zip(self.plays, commanded, strict=True):
            before = play.output
            out.append((play.update(play.drive + rate * h) - before) / h)
        return out

    def _record(self, k: int, cmd: Command, obs: Observation, measured: tuple[float, ...],
                commanded: list[float], sensed: list[float]) -> None:  # fmt: skip
        t = k * self.period
        a, n = cmd.arm_rates.tolist(), cmd.wheel_rates.tolist()
        velocity = self.plant.velocity(self.q, self.s, cmd.v, cmd.w, (a[0], a[1], a[2]), (n[0], n[1]))
        self.recorder.record(t, self.true, obs.reference, cmd, velocity, self.feed.believed_joints)
        duties = [servo.duty for servo in self.servos] or [math.nan] * 5
        saturated = any(servo.saturated for servo in self.servos)
        flags = (1.0 if saturated else 0.0, 1.0 if self._clipped else 0.0)
        self.extra.append((*measured, *commanded, *sensed, *duties, *flags))

    def _check_state(self, q: np.ndarray, t: float) -> None:
        check_state(q, t, self.limits)

    def run(self) -> None:
        for k in range(self.n):
            if k >= self.refs.size:
                break
            self._period(k)
        seam = self.scenario.seam
        if self.n >= self.refs.size:
            raise Stop(f"the seam ends at t = {seam.duration:.6g} s (length {seam.length:.6g} m)",
                        self.n * self.period)  # fmt: skip
        self._period(self.n, final=True)

    # -- the record -------------------------------------------------------------------

    def result(self, stopped: str | None) -> SimulationResult:
        columns = self.recorder.columns()
        n = len(self.recorder.rows)
        extra = np.array(self.extra[:n], dtype=float).reshape(n, len(EXPERIMENT_COLUMNS))
        columns.update({name: extra[:, j] for j, name in enumerate(EXPERIMENT_COLUMNS)})
        steps = self.steps_done
        summary = summarize(columns, n_control_steps=steps // self.substeps, n_integration_steps=steps,
                            mode="experiment", stopped=stopped)  # fmt: skip
        summary["pwm_saturation_count"] = int(np.count_nonzero(columns["pwm_saturated"]))
        summary["rollers_clipped_count"] = int(np.count_nonzero(columns["rollers_clipped"]))
        from wmm import __version__

        sc = self.scenario
        metadata = {
            "scenario": sc.name, "seam": repr(sc.seam), "controller": self.controller.name,
            "controller_parameters": dict(self.controller.parameters), "mode": "experiment",
            "duration": sc.duration, "control_period": sc.control_period,
            "integration_step": sc.integration_step, "start_pose": list(sc.start_pose),
            "start_joints": list(sc.start_joints),
            "terrain": None if sc.terrain is None else repr(sc.terrain), "pitch_model": sc.pitch_model,
            "caster_offset": sc.caster_offset, "compensation": sc.compensation,
            "description_parameters": dict(self.robot.params.overrides()),
            "experiment": self.settings.as_dict(), "wmm_version": __version__,
        }  # fmt: skip
        return SimulationResult(columns, summary, metadata)
