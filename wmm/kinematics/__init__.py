"""The thesis's closed-form kinematics (2.1 to 2.15) in wmm's conventions, vectorised with numpy.

These are the checks of the Pinocchio model (``wmm.robot``) and the fast path
of batch simulation: every function broadcasts its arguments and returns
arrays with trailing dimensions for vectors and matrices.
"""

from wmm.kinematics.arm import (
    ArmGeometry,
    arm_task_jacobian,
    arm_transform,
    link4_pitch,
    thesis_jacobian,
    thesis_jacobian_inverse,
    theta1_for_level,
    torch_tip_level,
    torch_tip_moving,
)
from wmm.kinematics.platform import (
    no_slip_matrix,
    platform_from_wheels,
    platform_qdot,
    platform_velocity,
    unicycle_step,
    wheel_rates,
)
from wmm.kinematics.torch import (
    TORCH_JACOBIAN_COLUMNS,
    torch_axis,
    torch_jacobian_world,
    torch_rotation,
    torch_velocity,
    torch_world,
    transform_torch_tip_to_world,
)

__all__ = [
    "ArmGeometry",
    "TORCH_JACOBIAN_COLUMNS",
    "arm_task_jacobian",
    "arm_transform",
    "link4_pitch",
    "no_slip_matrix",
    "platform_from_wheels",
    "platform_qdot",
    "platform_velocity",
    "thesis_jacobian",
    "thesis_jacobian_inverse",
    "theta1_for_level",
    "torch_axis",
    "torch_jacobian_world",
    "torch_rotation",
    "torch_tip_level",
    "torch_tip_moving",
    "torch_velocity",
    "torch_world",
    "transform_torch_tip_to_world",
    "unicycle_step",
    "wheel_rates",
]
