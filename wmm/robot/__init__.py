"""The Pinocchio model of the wmm robot and the state object over it."""

from wmm.robot.damped import damped_pinv
from wmm.robot.model import (
    ARM_JOINTS,
    BASE_JOINTS,
    TERRAIN_JOINTS,
    TORCH,
    TORCH_TIP,
    WHEEL_JOINTS,
    RobotModel,
    load_robot,
    robot_from_urdf,
)
from wmm.robot.state import RobotState

__all__ = [
    "ARM_JOINTS",
    "BASE_JOINTS",
    "RobotModel",
    "RobotState",
    "TERRAIN_JOINTS",
    "TORCH",
    "TORCH_TIP",
    "WHEEL_JOINTS",
    "damped_pinv",
    "load_robot",
    "robot_from_urdf",
]
