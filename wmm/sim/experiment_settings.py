"""What the emulated experiment (thesis 4.2) includes: :class:`ExperimentSettings`.

The defaults are the prototype as wmm models it: the DSP at 10 ms, the five
Lyapunov servo loops (K1 = 30) on the thesis's static motor, encoders of 500
pulses per revolution, a PWM of 1500 counts, gear backlash, and sensors with
noise and the DSP's 10-bit ADC. :meth:`ExperimentSettings.ideal` switches all of
it off (and the loops too): the emulation then reproduces :func:`wmm.sim.simulate`.
Values the thesis does not give are assumed and marked so.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import get_args

from wmm.actuators.encoder import DEFAULT_PULSES
from wmm.actuators.motor import MotorModel
from wmm.actuators.velocity_loop import THESIS_LOOP_GAIN, Discretisation
from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.sensors.potentiometer import DSP_ADC_BITS, check_bits
from wmm.sensors.rollers import (
    DEFAULT_BASELINE,
    DEFAULT_ODOMETER_NOISE,
    DEFAULT_ODOMETER_RESOLUTION,
    DEFAULT_ROLLER_NOISE,
    DEFAULT_STROKE,
)
from wmm.sim.scenario import SeamSensor

#: The DSP's periods (3.1): 10 ms, and 5 ms "in some critical applications" [s].
DSP_PERIODS = (0.01, 0.005)


@dataclass(frozen=True)
class ExperimentSettings:
    """The emulated prototype: DSP period, servo loops, actuators' and sensors' imperfections.

    Attributes:
        period: the DSP's period T [s] (sensing, the control law and the servo loops).
        motor_loops: run the five servo loops (else each motor gives its command at once).
        loop_gain: K1 of the velocity law (3.6) [1/s].
        discretisation: ``"exact"`` or ``"euler"`` form of the sampled law.
        wheel_motor: the wheels' motor and gearbox (static 1:30 by default).
        arm_motor: the arm joints' motor and gearbox (static 1:100 by default).
        pulses_per_revolution: encoder pulses P at the motor shaft (assumed 500), or
            None to give the loops the true speed.
        pwm_counts: PWM timer counts per period (assumed 1500: 20 kHz at 30 MHz), or None.
        wheel_backlash: the wheel gearbox's dead band [rad at the wheel] (assumed 0.5 deg).
        arm_backlash: the arm gearboxes' dead band [rad at the joint] (assumed 0.2 deg).
        roller_baseline: O1O2 of the roller sensor [m] (assumed 50 mm).
        roller_stroke: stroke of its linear potentiometers [m].
        roller_noise: noise of each roller reading [m rms] (rough wall, circuit).
        odometer_resolution: step of the rollers' travel along the wall [m].
        odometer_noise: noise of that travel [m rms].
        joint_noise: noise of the joint potentiometers [rad rms] (assumed 0.05 deg).
        adc_bits: resolution of the DSP's ADC [bits] (10, 3.4), or None.
        tilt_noise: use the default (noisy, filtered) tilt sensor; else an ideal one.
        seam_sensor: the prototype's seam sensor (:mod:`wmm.sim.stages.seam`): ``"rollers"``,
            the thesis's (its figures are the roller fields above); ``"laser"``, a line
            scanner on the prototype (the scenario's ``laser_scanner``); ``"ideal"`` (the
            true seam) or ``"none"`` (the drawing), as in :func:`wmm.sim.simulate`.
        seed: seed of every noise source (each sensor draws from its own offset).
    """

    period: float = DSP_PERIODS[0]
    motor_loops: bool = True
    loop_gain: float = THESIS_LOOP_GAIN
    discretisation: Discretisation = "exact"
    wheel_motor: MotorModel = field(default_factory=MotorModel.wheel)
    arm_motor: MotorModel = field(default_factory=MotorModel.arm)
    pulses_per_revolution: int | None = DEFAULT_PULSES
    pwm_counts: int | None = 1500
    wheel_backlash: float = math.radians(0.5)
    arm_backlash: float = math.radians(0.2)
    roller_baseline: float = DEFAULT_BASELINE
    roller_stroke: float = DEFAULT_STROKE
    roller_noise: float = DEFAULT_ROLLER_NOISE
    odometer_resolution: float = DEFAULT_ODOMETER_RESOLUTION
    odometer_noise: float = DEFAULT_ODOMETER_NOISE
    joint_noise: float = math.radians(0.05)
    adc_bits: int | None = DSP_ADC_BITS
    tilt_noise: bool = True
    seam_sensor: SeamSensor = "rollers"
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "period", check_positive("period", self.period))
        object.__setattr__(self, "loop_gain", check_positive("loop_gain", self.loop_gain))
        if self.discretisation not in ("exact", "euler"):
            raise ParameterError("discretisation", self.discretisation, "'exact' or 'euler'")
        for name in ("wheel_motor", "arm_motor"):
            if not isinstance(getattr(self, name), MotorModel):
                raise ParameterError(name, getattr(self, name), "a wmm.actuators.MotorModel")
        pulses = self.pulses_per_revolution
        if pulses is not None and (isinstance(pulses, bool) or not isinstance(pulses, int) or pulses < 1):
            raise ParameterError("pulses_per_revolution", pulses, "None or a whole number >= 1")
        counts = self.pwm_counts
        if counts is not None and (isinstance(counts, bool) or not isinstance(counts, int) or counts < 1):
            raise ParameterError("pwm_counts", counts, "None or a whole number >= 1")
        for name in ("wheel_backlash", "arm_backlash", "roller_noise", "odometer_resolution",
                     "odometer_noise", "joint_noise"):  # fmt: skip
            object.__setattr__(self, name, check_nonnegative(name, getattr(self, name)))
        for name in ("roller_baseline", "roller_stroke"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        check_bits(self.adc_bits)
        if self.seam_sensor not in get_args(SeamSensor):
            raise ParameterError("seam_sensor", self.seam_sensor, "one of " + ", ".join(get_args(SeamSensor)))
        if isinstance(self.seed, bool) or not isinstance(self.seed, int):
            raise ParameterError("seed", self.seed, "an integer")
        object.__setattr__(self, "motor_loops", bool(self.motor_loops))
        object.__setattr__(self, "tilt_noise", bool(self.tilt_noise))

    @classmethod
    def ideal(cls, period: float = DSP_PERIODS[0], **changes: object) -> ExperimentSettings:
        """No noise, quantisation or backlash, exact sensors, and no servo loops (unless changed)."""
        fields: dict[str, object] = {
            "period": period, "motor_loops": False, "pulses_per_revolution": None, "pwm_counts": None,
            "wheel_backlash": 0.0, "arm_backlash": 0.0, "roller_stroke": 1e3, "roller_noise": 0.0,
            "odometer_resolution": 0.0, "odometer_noise": 0.0, "joint_noise": 0.0, "adc_bits": None,
            "tilt_noise": False,
        }  # fmt: skip
        fields.update(changes)
        return cls(**fields)  # type: ignore[arg-type]

    @property
    def exact_sensors(self) -> bool:
        """True when no sensor adds noise or quantises."""
        return (
            self.roller_noise == 0.0 and self.odometer_resolution == 0.0 and self.odometer_noise == 0.0
            and self.joint_noise == 0.0 and self.adc_bits is None and not self.tilt_noise
        )  # fmt: skip

    def with_changes(self, **changes: object) -> ExperimentSettings:
        """A copy with some fields changed, checked again."""
        return replace(self, **changes)  # type: ignore[arg-type]

    def as_dict(self) -> dict[str, object]:
        """The settings as JSON types, for a result's metadata."""
        return asdict(self)
