"""Sensor models: what the robot's sensors report of the true state."""

from wmm.sensors.tilt import TiltSensor

__all__ = ["TiltSensor"]
