"""The robot's motion over a floor at constant speed: q, v and a along the travel.

The platform travels along the world x axis (heading 0) at a constant speed
``u``: ``base_x`` moves at ``u``, both wheels roll at ``u / r``. The floor moves
the virtual joints d0 (``terrain_z``) and theta1 (``terrain_pitch``) as
:func:`wmm.terrain.terrain_joints` prescribes, with their exact first and
second time derivatives. The arm is held at a posture, or follows rates and
accelerations given per sample.

Each sample is independent: the inverse dynamics is pointwise, so a posture
that should be the integral of the given arm rates is the caller's business.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wmm.exceptions import ConfigurationError, ParameterError
from wmm.robot.model import ARM_JOINTS, DEFAULT_ARM_ANGLES, WHEEL_JOINTS, RobotModel
from wmm.terrain.profile import FloatArray, TerrainProfile
from wmm.terrain.virtual_joints import PitchModel, terrain_joints


@dataclass(frozen=True, eq=False)
class TerrainMotion:
    """Configurations, velocities and accelerations of the robot at n samples of travel.

    Attributes:
        s: distance travelled by the axle at each sample [m], shape (n,).
        speed: travel speed u at each sample [m/s], shape (n,).
        q: configurations, shape (n, nq).
        v: generalized velocities [m/s, rad/s], shape (n, nv).
        a: generalized accelerations [m/s^2, rad/s^2], shape (n, nv).
    """

    s: FloatArray
    speed: FloatArray
    q: FloatArray
    v: FloatArray
    a: FloatArray

    def __len__(self) -> int:
        return int(self.s.shape[0])


def _arm_array(name: str, value: ArrayLike | None, n: int, default: Sequence[float]) -> FloatArray:
    """Return ``value`` broadcast to (n, 3), or raise :class:`ParameterError` naming it."""
    try:
        array = np.asarray(default if value is None else value, dtype=np.float64)
        out = np.broadcast_to(array, (n, len(ARM_JOINTS)))
    except (TypeError, ValueError):
        expected = f"3 values (joint2..joint4), or an array of shape ({n}, 3)"
        raise ParameterError(name, value, expected) from None
    if not np.isfinite(out).all():
        raise ParameterError(name, value, "finite values")
    return out


def terrain_motion(
    robot: RobotModel,
    profile: TerrainProfile,
    s: ArrayLike,
    speed: ArrayLike,
    *,
    posture: ArrayLike | None = None,
    arm_rates: ArrayLike | None = None,
    arm_accelerations: ArrayLike | None = None,
    model: PitchModel = "two_contact",
    caster_offset: float | None = None,
) -> TerrainMotion:
    """Return the robot's q, v and a while it travels over ``profile`` at constant speed.

    Args:
        robot: the loaded robot.
        profile: the floor height f(s).
        s: distances travelled by the axle [m], a float or a 1-D array.
        speed: travel speed u [m/s], a float or an array broadcast against ``s``.
        posture: (theta2, theta3, theta4) [rad], or an (n, 3) array; default the
            thesis's start posture, 30 deg each.
        arm_rates: joint2..joint4 rates [rad/s], 3 values or (n, 3); default 0.
        arm_accelerations: joint2..joint4 accelerations [rad/s^2], 3 values or (n, 3);
            default 0.
        model: the pitch model, ``"two_contact"`` (default) or ``"point_slope"``.
        caster_offset: axle-to-caster distance c [m] for the two-contact model;
            default the description's ``caster_offset``.

    Raises:
        ParameterError: non-finite or mis-shaped inputs, an unknown pitch model, or
            ``s`` outside the profile's domain.
    """
    try:
        position, velocity = np.broadcast_arrays(
            np.atleast_1d(np.asarray(s, dtype=np.float64)), np.asarray(speed, dtype=np.float64)
        )
    except (TypeError, ValueError):
        raise ParameterError("speed", speed, "a float or an array of the shape of s") from None
    if position.ndim != 1:
        raise ParameterError("s", s, "a float or a one-dimensional array of distances [m]")
    if not np.isfinite(velocity).all():
        raise ParameterError("speed", speed, "finite speeds [m/s]")
    n = position.shape[0]
    offset = float(robot.params["caster_offset"]) if caster_offset is None else caster_offset
    joints = terrain_joints(profile, position, velocity, 0.0, caster_offset=offset, model=model)
    arm_q = _arm_array("posture", posture, n, DEFAULT_ARM_ANGLES)
    arm_v = _arm_array("arm_rates", arm_rates, n, (0.0, 0.0, 0.0))
    arm_a = _arm_array("arm_accelerations", arm_accelerations, n, (0.0, 0.0, 0.0))

    radius = float(robot.params["r"])
    q = np.tile(robot.configuration(), (n, 1))
    v = np.zeros((n, robot.nv))
    a = np.zeros((n, robot.nv))
    q[:, robot.q_index("base_x")] = position
    v[:, robot.v_index("base_x")] = velocity
    for name in WHEEL_JOINTS:  # rolling without slip: the angle s / r, the rate u / r
        index = robot.q_index(name)
        q[:, index] = np.cos(position / radius)
        q[:, index + 1] = np.sin(position / radius)
        v[:, robot.v_index(name)] = velocity / radius
    for name, angle, rate, acceleration in (
        ("terrain_z", joints.d0, joints.d0_dot, joints.d0_ddot),
        ("terrain_pitch", joints.theta1, joints.theta1_dot, joints.theta1_ddot),
    ):
        q[:, robot.q_index(name)] = angle
        v[:, robot.v_index(name)] = rate
        a[:, robot.v_index(name)] = acceleration
    for column, name in enumerate(ARM_JOINTS):
        q[:, robot.q_index(name)] = arm_q[:, column]
        v[:, robot.v_index(name)] = arm_v[:, column]
        a[:, robot.v_index(name)] = arm_a[:, column]
    if not (np.isfinite(q).all() and np.isfinite(v).all() and np.isfinite(a).all()):
        raise ConfigurationError("the terrain gave non-finite joint values")  # pragma: no cover
    return TerrainMotion(position.copy(), velocity.copy(), q, v, a)
