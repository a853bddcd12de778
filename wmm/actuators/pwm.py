"""The PWM stage: the duty cycle that gives an average voltage, within the supply (3.3).

The LMD18200 H-bridge of the prototype (ch. 3) switches the supply V_s in
sign/magnitude mode, so the average voltage is ``V = duty * V_s`` with ``duty`` in
[-1, 1]. A command beyond the supply is clipped to it and reported. The DSP's PWM
timer sets the duty in whole counts: with ``counts`` per period (e.g. 1500 for a
20 kHz carrier from the TMS320LF2407's 30 MHz clock) the duty is rounded to
``1 / counts``; None leaves it continuous.
"""

from __future__ import annotations

from dataclasses import dataclass

from wmm.actuators.motor import THESIS_SUPPLY
from wmm.exceptions import ParameterError, check_positive


@dataclass(frozen=True, slots=True)
class PwmOutput:
    """What the PWM stage makes of a voltage command.

    Attributes:
        duty: the duty cycle in [-1, 1] (sign: the direction) [-].
        voltage: the average voltage applied, ``duty * V_s`` [V].
        saturated: True when the command exceeded the supply and was clipped.
    """

    duty: float
    voltage: float
    saturated: bool


class Pwm:
    """Duty cycle from a voltage command, within a supply of ``supply_voltage``.

    Args:
        supply_voltage: V_s [V], > 0.
        counts: timer counts per PWM period (duty resolution ``1 / counts``), or None.
    """

    def __init__(self, supply_voltage: float = THESIS_SUPPLY, counts: int | None = None) -> None:
        self.supply_voltage = check_positive("supply_voltage", supply_voltage)
        if counts is not None and (isinstance(counts, bool) or not isinstance(counts, int) or counts < 1):
            raise ParameterError("counts", counts, "None or a whole number of timer counts >= 1")
        self.counts = counts

    def __call__(self, voltage: float) -> PwmOutput:
        """The duty and the applied average voltage for a command ``voltage`` [V]."""
        duty = voltage / self.supply_voltage
        saturated = abs(duty) > 1.0
        if saturated:
            duty = 1.0 if duty > 0.0 else -1.0
        if self.counts is not None:
            duty = round(duty * self.counts) / self.counts
        return PwmOutput(duty, duty * self.supply_voltage, saturated)
