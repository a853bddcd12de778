"""One motor's servo module: encoder, the Lyapunov velocity law, PWM, motor, gearbox and backlash.

What the thesis's servo modules do (3.1, 3.3), for one of the five motors, at the
output shaft of its gearbox:

1. every period T, count the encoder's edges (3.2) and convert them to a speed
   (or, without an encoder, read the true speed);
2. apply the law (3.8) to the error against the commanded rate, integrate
   ``V_{k+1} = V_k + u_k T`` and set the PWM duty for ``V_{k+1}`` (clipped to the
   supply, which also stops V winding up);
3. hold that duty over the period while the motor (3.3, or the first-order motor)
   turns the gearbox, whose output follows through the backlash.

:meth:`Servo.sample` does steps 1 and 2; :meth:`Servo.advance` does step 3 over a
sub-step, so the plant can integrate finer than T. :func:`step_response` runs the
loop alone against a step (the thesis's Fig. 3-9); :func:`continuous_step_response`
runs the continuous law (RK4), the reference the sampled loops are held to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wmm.actuators.backlash import Backlash
from wmm.actuators.encoder import Encoder
from wmm.actuators.motor import MotorModel
from wmm.actuators.pwm import Pwm
from wmm.actuators.velocity_loop import THESIS_LOOP_GAIN, Discretisation, VelocityLoop
from wmm.exceptions import ParameterError, check_positive


class Servo:
    """A sampled velocity servo at a gearbox's output.

    Args:
        motor: the motor and its gearbox.
        gain: K1 of the law (3.6) [1/s].
        period: the servo's sampling period T [s].
        discretisation: ``"exact"`` or ``"euler"`` (see :mod:`wmm.actuators.velocity_loop`).
        pulses_per_revolution: the encoder's P at the motor shaft, or None to read the
            true speed.
        pwm_counts: the PWM timer's counts per period (duty resolution), or None.
        backlash: the gearbox's dead band [rad at the output].
    """

    def __init__(
        self,
        motor: MotorModel,
        *,
        gain: float = THESIS_LOOP_GAIN,
        period: float = 0.01,
        discretisation: Discretisation = "exact",
        pulses_per_revolution: int | None = None,
        pwm_counts: int | None = None,
        backlash: float = 0.0,
    ) -> None:
        self.motor = motor
        self.loop = VelocityLoop(motor.output_gain, gain, period, discretisation)
        self.period = self.loop.period if self.loop.period is not None else period
        self.encoder = None if pulses_per_revolution is None else Encoder(pulses_per_revolution, period)
        self.pwm = Pwm(motor.supply_voltage, pwm_counts)
        self.backlash = Backlash(backlash)
        self._k1 = self.loop.effective_gain
        self._gain = motor.output_gain
        self._ratio = motor.gear_ratio
        self.reset()

    def reset(self, speed: float = 0.0, angle: float = 0.0) -> None:
        """Start at output ``speed`` [rad/s] (the steady voltage for it) and output ``angle`` [rad]."""
        self.speed = speed  # output speed on the motor's side of the backlash [rad/s]
        out = self.pwm(self.motor.steady_voltage(speed))
        self.voltage, self.duty, self.saturated = out.voltage, out.duty, out.saturated
        self.motor_angle = angle * self._ratio  # [rad at the motor]
        if self.encoder is not None:
            self.encoder.reset(self.motor_angle)
        self.backlash.reset(angle)
        self.output = angle  # output angle [rad]
        self.measured = speed
        self.reference = speed

    def sample(self, reference: float, reference_rate: float = 0.0) -> float:
        """Measure, apply the law (3.8) and set the duty held until the next sample.

        Args:
            reference: commanded output rate w_r [rad/s].
            reference_rate: wdot_r [rad/s^2] (the increment of w_r over the coming
                period over T; 0 for a held command).

        Returns:
            The measured output speed [rad/s] the law used.
        """
        if self.encoder is not None:
            measured = self.encoder.speed(self.motor_angle) / self._ratio
        else:
            measured = self.speed
        u = (reference_rate - self._k1 * (measured - reference)) / self._gain  # (3.8), sign fixed
        out = self.pwm(self.voltage + u * self.period)
        self.voltage, self.duty, self.saturated = out.voltage, out.duty, out.saturated
        self.measured, self.reference = measured, reference
        return measured

    def advance(self, h: float) -> float:
        """Turn the motor for ``h`` [s] at the held duty; return the output's mean rate [rad/s]."""
        self.speed, mean = self.motor.advance(self.speed, self.voltage, h)
        self.motor_angle += mean * self._ratio * h
        before = self.output
        if self.backlash.width > 0.0:
            self.output = self.backlash.update(self.motor_angle / self._ratio)
        else:
            self.output = self.motor_angle / self._ratio
        return (self.output - before) / h


@dataclass(frozen=True)
class StepResponse:
    """A velocity servo's response to a step of the reference.

    Attributes:
        t: times [s].
        speed: the output speed at those times [rad/s].
        reference: the reference [rad/s].
        voltage: the applied average voltage [V].
        saturated: True where the PWM clipped the command.
    """

    t: np.ndarray
    speed: np.ndarray
    reference: float
    voltage: np.ndarray
    saturated: np.ndarray

    def time_within(self, band: float) -> float:
        """The first time [s] after which ``|speed - reference| <= band * |reference|`` for good."""
        outside = np.abs(self.speed - self.reference) > band * abs(self.reference)
        if not outside.any():
            return float(self.t[0])
        last = int(np.flatnonzero(outside)[-1])
        return float(self.t[last + 1]) if last + 1 < self.t.size else float("inf")


def step_response(servo: Servo, reference: float, duration: float, *, substeps: int = 10) -> StepResponse:
    """Run ``servo`` from rest against a step to ``reference`` [rad/s] for ``duration`` [s].

    Records the speed at every sub-step (``substeps`` per period).

    Raises:
        ParameterError: a reference the supply cannot hold, a bad duration or sub-step count.
    """
    servo.motor.check_reachable(reference, name="reference")
    duration = check_positive("duration", duration)
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise ParameterError("substeps", substeps, "a whole number >= 1")
    servo.reset()
    h = servo.period / substeps
    n = max(1, round(duration / servo.period))
    t, speed, voltage, saturated = [0.0], [servo.speed], [servo.voltage], [False]
    for k in range(n):
        servo.sample(reference)
        for i in range(substeps):
            servo.advance(h)
            t.append((k * substeps + i + 1) * h)
            speed.append(servo.speed)
            voltage.append(servo.voltage)
            saturated.append(servo.saturated)
    return StepResponse(np.array(t), np.array(speed), reference, np.array(voltage), np.array(saturated))


def continuous_step_response(
    motor: MotorModel,
    reference: float,
    duration: float,
    *,
    gain: float = THESIS_LOOP_GAIN,
    step: float = 1e-4,
) -> StepResponse:
    """The continuous law (3.8) on ``motor`` against a step, integrated by RK4 at ``step`` [s].

    With the static motor the state is V alone and the speed ``K V / N``; the
    first-order motor adds its speed (Coulomb friction signed by the speed). The
    supply clips V.

    Raises:
        ParameterError: a reference the supply cannot hold, a bad duration or step.
    """
    motor.check_reachable(reference, name="reference")
    duration, step = check_positive("duration", duration), check_positive("step", step)
    loop = VelocityLoop(motor.output_gain, gain)
    k, n_ratio, v_max = motor.output_gain, motor.gear_ratio, motor.supply_voltage
    tau = motor.time_constant

    def rates(x: np.ndarray) -> np.ndarray:
        volts = min(max(x[0], -v_max), v_max)
        speed = k * volts if tau == 0.0 else x[1]
        du = loop.voltage_rate(speed, reference)
        if tau == 0.0:
            return np.array([du, 0.0])
        motor_speed = speed * n_ratio
        friction = motor.coulomb_speed * float(np.sign(motor_speed))
        drive = motor.speed_constant * volts
        return np.array([du, (drive - (1.0 + motor.viscous_ratio) * motor_speed - friction) / tau / n_ratio])

    n = max(1, round(duration / step))
    x = np.zeros(2)
    t, speed, voltage = [0.0], [0.0], [0.0]
    for i in range(n):
        a = rates(x)
        b = rates(x + 0.5 * step * a)
        c = rates(x + 0.5 * step * b)
        d = rates(x + step * c)
        x = x + (step / 6.0) * (a + 2.0 * b + 2.0 * c + d)
        x[0] = min(max(x[0], -v_max), v_max)
        t.append((i + 1) * step)
        speed.append(k * x[0] if tau == 0.0 else x[1])
        voltage.append(x[0])
    saturated = np.abs(np.array(voltage)) >= v_max
    return StepResponse(np.array(t), np.array(speed), reference, np.array(voltage), saturated)
