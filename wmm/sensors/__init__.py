"""Sensor models: what the robot's sensors report of the true state.

:class:`TiltSensor` (the platform's pitch), :class:`Imu` (pitch rate and specific
force, ADIS16470 class), :class:`Potentiometer` (the joint angles, on the DSP's
ADC), :class:`RollerSensor` (the two-roller sensor of section 3.2 that measures
e1, e2 and e4 against the seam's wall), :class:`LaserScanner` (a laser line seam
scanner ahead of the torch), whose readings :class:`SeamTracker` turns into the
believed seam through the platform's :class:`WheelOdometry` (dead reckoning from the
wheel encoders), and the torch height sensors :class:`ThroughArcSensor` and
:class:`LaserHeightSensor` (the same scanner's height reading; both
:class:`TorchHeightSensor`).
"""

from wmm.sensors.height_sensor import TorchHeightSensor
from wmm.sensors.imu import Imu, ImuReading
from wmm.sensors.laser_height import LaserHeightSensor
from wmm.sensors.laser_scanner import LaserReading, LaserScanner
from wmm.sensors.odometry import WheelOdometry
from wmm.sensors.potentiometer import DSP_ADC_BITS, JOINT_SPAN, Potentiometer
from wmm.sensors.rollers import RollerReading, RollerSensor
from wmm.sensors.seam_tracker import ScanPose, SeamTracker
from wmm.sensors.through_arc import ThroughArcSensor
from wmm.sensors.tilt import TiltSensor

__all__ = [
    "DSP_ADC_BITS",
    "Imu",
    "ImuReading",
    "JOINT_SPAN",
    "LaserHeightSensor",
    "LaserReading",
    "LaserScanner",
    "Potentiometer",
    "RollerReading",
    "RollerSensor",
    "ScanPose",
    "SeamTracker",
    "ThroughArcSensor",
    "TiltSensor",
    "TorchHeightSensor",
    "WheelOdometry",
]
