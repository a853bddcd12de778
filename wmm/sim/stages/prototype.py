"""The thesis's prototype (3.2, 4.2) as kernel parts: its sensors and its motors.

The sensors read the true state: the joint potentiometers theta2..theta4
(:class:`~wmm.sensors.Potentiometer`), the tilt sensor the pitch theta1
(:class:`~wmm.sensors.TiltSensor`); d0 is taken as true (estimating it is the
terrain compensation's business). The seam sensor is a seam stage
(:mod:`wmm.sim.stages.seam`) of the settings' ``seam_sensor``: by default the
thesis's two-roller sensor (e1, e2 and e4 against the seam's wall,
:class:`~wmm.sensors.RollerSensor`, built by :func:`prototype_rollers`). The
controller's state is then built from these readings alone (:mod:`wmm.sim.belief_state`).

The five motors (two wheels, three arm joints) each run a servo loop
(:class:`~wmm.actuators.Servo`: encoder, the law (3.8), PWM, motor, backlash), or
pass their command through a gear with backlash when the loops are off; the
platform's (v, w) follow from the actual wheel rates (2.1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Literal

import numpy as np

from wmm import law
from wmm.actuators.backlash import Backlash
from wmm.actuators.servo import Servo
from wmm.control.controller import Command
from wmm.robot.model import RobotModel
from wmm.sensors.potentiometer import JOINT_SPAN, Potentiometer
from wmm.sensors.rollers import RollerSensor
from wmm.sensors.tilt import TiltSensor
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.experiment_settings import ExperimentSettings
from wmm.sim.plant import Plant
from wmm.sim.stages.stage import Actuation, Stage
from wmm.sim.truth import Truth

#: The five motors, in the order of the servo list: the record's rate columns.
MOTORS = ("wheel_left", "wheel_right", "theta2_rate", "theta3_rate", "theta4_rate")

_MEASURED = (
    *(Column(f"e{k}_measured", "rad" if k == 4 else "m", f"e{k} as measured") for k in (1, 2, 3, 4)),
    *(Column(f"theta{k}_measured", "rad", f"theta{k} as its sensor read it") for k in (1, 2, 3, 4)),
)  # fmt: skip
_SERVO = (
    *(Column(f"{m}_command", "rad/s", f"{m} rate commanded") for m in MOTORS),
    *(Column(f"{m}_measured", "rad/s", f"{m} rate as its encoder estimated it") for m in MOTORS),
    *(Column(f"duty_{m}", "-", f"{m} PWM duty, signed fraction; nan without motor loops") for m in MOTORS),
    Column("pwm_saturated", "-", "1 when a PWM duty saturated"),
)


def prototype_rollers(settings: ExperimentSettings, robot: RobotModel) -> RollerSensor:
    """The prototype's two-roller seam sensor, of the settings' figures, on the torch's side."""
    st = settings
    side: Literal["right", "left"] = "right" if robot.params["torch_side"] == "right" else "left"
    return RollerSensor(st.roller_baseline, stroke=st.roller_stroke, bits=st.adc_bits,
                        noise_std=st.roller_noise, odometer_resolution=st.odometer_resolution,
                        odometer_noise=st.odometer_noise, side=side,
                        seed=st.seed)  # fmt: skip


class PrototypeSensing(Stage):
    """The prototype's potentiometers and tilt sensor, and the errors as measured (see the module docstring).

    Args:
        settings: the sensors' resolutions, noises and seed.
        robot: the robot (the thesis's arm: three potentiometers).
        period: the DSP period [s] (the tilt sensor's sample period when ideal).
    """

    name = "prototype sensors"
    columns = _MEASURED

    def __init__(self, settings: ExperimentSettings, robot: RobotModel, period: float) -> None:
        st, seed = settings, settings.seed
        self.pots = [Potentiometer(JOINT_SPAN, st.adc_bits, st.joint_noise, seed + 10 + k) for k in range(3)]
        self.tilt = TiltSensor(seed=seed + 20) if st.tilt_noise else TiltSensor.ideal(period)
        self.period = period
        self._arm = [robot.q_index(n) for n in robot.arm_joints]
        self._d0, self._theta1 = robot.q_index("terrain_z"), robot.q_index("terrain_pitch")
        self._belief: Belief | None = None
        self._reading: tuple[float, ...] = (math.nan,) * 4

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Keep the belief, to read the measured state's e3 at record time."""
        self._belief = belief

    def sense(self, truth: Truth, belief: Belief) -> None:
        """Read the potentiometers and the tilt; d0 stays true."""
        q = truth.state.q
        joints = tuple(pot.measure(float(q[i])) for pot, i in zip(self.pots, self._arm, strict=True))
        theta1 = self.tilt.measure(float(q[self._theta1]), self.period)
        belief.joints = joints
        if belief.terrain_joints is None:  # true compensation: the true height, the measured pitch
            belief.terrain_joints = (float(q[self._d0]), theta1)
        self._reading = (theta1, *joints)

    def row(self) -> tuple[float, ...]:
        """e1..e4 as the controller had them (the seam sensor's, or its state's), and the angles."""
        belief = self._belief
        assert belief is not None
        state, ref = belief.state, belief.reference
        x_c, y_c, c, s = state.planar_pose()
        x_w, y_w, z_w = state.torch_xyz()
        x_r, y_r, z_r = ref.position.tolist()
        e1, e2, e3, _, _ = law.tracking_errors(c, s, x_c, y_c, x_w, y_w, z_w, x_r, y_r, z_r)  # (2.16)
        e4 = law.wrap_angle(float(ref.heading) - math.atan2(s, c))
        if belief.errors is not None:  # the seam sensor's own readings
            e1, e2, e4 = belief.errors
        return (e1, e2, e3, e4, *self._reading)


class ServoActuation(Actuation):
    """The prototype's five motors: servo loops, PWM, encoders and backlash (see the module's docstring).

    With no loops and no backlash (:meth:`ExperimentSettings.ideal`) it holds the
    command exactly, as :class:`~wmm.sim.stages.actuation.IdealActuation` does.

    Args:
        settings: the motors, loop gain, encoders, PWM and backlash.
        robot: the robot (wheel radius and half track).
        period: the DSP period [s].
    """

    name = "servo loops"
    columns = _SERVO

    def __init__(self, settings: ExperimentSettings, robot: RobotModel, period: float) -> None:
        self.settings = settings
        self.period = period
        self._r, self._b = float(robot.params["r"]), float(robot.params["b"])
        self._arm = [robot.q_index(n) for n in robot.arm_joints]
        self.ideal_motors = (
            not settings.motor_loops and settings.wheel_backlash == 0.0 and settings.arm_backlash == 0.0
        )
        self.servos: list[Servo] = []
        self.plays: list[Backlash] = []
        self._plant: Plant | None = None
        self._command: Command | None = None
        self._commanded: list[float] = [0.0] * 5
        self._sensed: list[float] = [0.0] * 5
        self._total: list[float] = [0.0] * 5
        self._steps = 0

    def reset(self, truth: Truth) -> None:
        """The motors at rest, the arm's gears at the start angles."""
        st = self.settings
        q0 = truth.state.q
        angles = [0.0, 0.0] + [float(q0[k]) for k in self._arm]
        self.servos, self.plays = [], []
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

    def start(self, command: Command, plant: Plant, *, final: bool = False) -> None:
        """Sample the encoders and set the loops' references for the period (not at the final sample)."""
        self._plant, self._command = plant, command
        self._commanded = command.wheel_rates.tolist() + command.arm_rates.tolist()
        self._sensed = self._commanded
        if self.servos and not self.ideal_motors and not final:
            self._sensed = [
                servo.sample(rate) for servo, rate in zip(self.servos, self._commanded, strict=True)
            ]
        self._total = [0.0] * 5
        self._steps = 0

    def advance(self, q: np.ndarray, s: float, h: float) -> tuple[np.ndarray, float]:
        """One integration step of the motors' actual rates."""
        plant, cmd = self._plant, self._command
        assert plant is not None and cmd is not None
        self._steps += 1
        if self.ideal_motors:
            c = self._commanded
            return plant.hold(q, s, cmd.v, cmd.w, (c[2], c[3], c[4]), (c[0], c[1]), h)
        rates = self._rates(h)
        self._total = [a + x for a, x in zip(self._total, rates, strict=True)]
        left, right = rates[0], rates[1]
        v, w = law.platform_rates(left, right, self._r, self._b)  # (2.1) inverted
        return plant.hold(q, s, v, w, (rates[2], rates[3], rates[4]), (left, right), h)

    def _rates(self, h: float) -> list[float]:
        if self.servos:
            return [servo.advance(h) for servo in self.servos]
        out = []
        for play, rate in zip(self.plays, self._commanded, strict=True):
            before = play.output
            out.append((play.update(play.drive + rate * h) - before) / h)
        return out

    def applied(self) -> Command:
        """The period's mean rates, and the (v, w) they give."""
        cmd = self._command
        assert cmd is not None
        if self.ideal_motors or self._steps == 0:
            return cmd
        mean = [x / self._steps for x in self._total]
        v, w = law.platform_rates(mean[0], mean[1], self._r, self._b)
        return cmd._replace(v=v, w=w, wheel_rates=np.array(mean[:2]), arm_rates=np.array(mean[2:]))

    def row(self) -> tuple[float, ...]:
        """Commanded and encoder-estimated rates, duties and the PWM saturation flag."""
        duties = [servo.duty for servo in self.servos] or [math.nan] * 5
        saturated = any(servo.saturated for servo in self.servos)
        return (*self._commanded, *self._sensed, *duties, 1.0 if saturated else 0.0)

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """``pwm_saturation_count``: samples at which a PWM duty saturated."""
        summary["pwm_saturation_count"] = int(np.count_nonzero(columns["pwm_saturated"]))
