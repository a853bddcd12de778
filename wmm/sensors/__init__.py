"""Sensor models: what the robot's sensors report of the true state.

:class:`TiltSensor` (the platform's pitch), :class:`Potentiometer` (the joint
angles, on the DSP's ADC) and :class:`RollerSensor` (the two-roller sensor of
section 3.2 that measures e1, e2 and e4 against the seam's wall).
"""

from wmm.sensors.potentiometer import DSP_ADC_BITS, JOINT_SPAN, Potentiometer
from wmm.sensors.rollers import RollerReading, RollerSensor
from wmm.sensors.tilt import TiltSensor

__all__ = ["DSP_ADC_BITS", "JOINT_SPAN", "Potentiometer", "RollerReading", "RollerSensor", "TiltSensor"]
