"""Disturbance torques: Pinocchio's RNEA along the terrain's motion, split by cause.

At each sample (q, v, a) of a motion the generalized forces tau = rnea(q, v, a)
[N m on revolute joints, N on prismatic ones] split as:

- ``static``: gravity at the current tilt, ``rnea(q, 0, 0)``;
- ``dynamic``: the rest, ``rnea(q, v, a) - rnea(q, 0, 0)``, itself split by the
  velocity entries that cause it, each part ``rnea(q, v_g, a_g) - rnea(q, 0, 0)``
  with only the group's entries of v and a kept:

  - ``travel``: ``base_x``, ``base_y``, ``base_yaw`` and the wheels. At constant
    speed in a straight line it is zero: a uniform translation changes no force
    (Galilean invariance), and the wheels spin about axes parallel to every
    other joint axis, so their spin couples with nothing;
  - ``height``: d0 (``terrain_z``) alone; a pure translation has no velocity
    products, so this part is exactly ``M[:, d0] * d0_ddot``;
  - ``pitch``: theta1 (``terrain_pitch``) alone: ``M[:, theta1] * theta1_ddot``
    plus the centrifugal term in ``theta1_dot^2``;
  - ``arm``: joint2..joint4 alone (zero when the arm is held);
  - ``coupling``: what is left, ``dynamic`` minus the parts above.

The split is exact only to first order in the rates: the Coriolis and
centrifugal terms are quadratic in v, and a product of two groups' rates
belongs to no group alone; ``coupling`` holds such products. In this model
most of them vanish identically, so with the arm held the split is exact to
round-off (a property the tests check):

- d0 is a translation along the fixed world z: the mass matrix does not depend
  on d0, and the products ``d0_dot * qdot_k`` cancel in every equation (their
  Christoffel symbols are ``d2 z_com / dq_j dq_k`` minus itself), so d0 couples
  with nothing;
- the straight travel couples with nothing (above);
- what is left are the products of the pitch rate with the arm rates (revolute
  joints in series, about parallel axes): ``coupling`` is bilinear in
  ``theta1_dot`` and the arm rates, zero when the arm is held.

The pitch part itself is not linear in the floor's amplitude: it holds the
centrifugal ``theta1_dot^2`` term, smaller than the inertial one by a factor of
the order of the floor's slope ``2 pi A / P``.

Every record holds all nv entries: the arm joints' torques, and for completeness
the wheels' torques and the virtual joints' generalized forces (what the floor
must supply: the normal force on ``terrain_z`` [N], the pitching moment on
``terrain_pitch`` [N m]).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from wmm.dynamics.motion import terrain_motion
from wmm.exceptions import ConfigurationError, FrameNotFound, ParameterError
from wmm.robot.model import (
    ARM_JOINTS,
    BASE_JOINTS,
    TERRAIN_JOINTS,
    WHEEL_JOINTS,
    RobotModel,
)
from wmm.terrain.profile import FloatArray, TerrainProfile
from wmm.terrain.virtual_joints import PitchModel

Part = Literal["static", "dynamic", "travel", "height", "pitch", "arm", "coupling", "total"]
PARTS: tuple[Part, ...] = ("static", "dynamic", "travel", "height", "pitch", "arm", "coupling", "total")

#: The velocity groups of the dynamic split, by joint name.
GROUPS: dict[str, tuple[str, ...]] = {
    "travel": BASE_JOINTS + WHEEL_JOINTS,
    "height": TERRAIN_JOINTS[:1],
    "pitch": TERRAIN_JOINTS[1:],
    "arm": ARM_JOINTS,
}


@dataclass(frozen=True, eq=False)
class DisturbanceTorques:
    """Generalized forces along a motion, split by cause; each array has shape (n, nv).

    Units: N m on revolute joints (arm, wheels, yaw, pitch), N on prismatic ones
    (``base_x``, ``base_y``, ``terrain_z``). Read a joint's column with :meth:`on`.

    Attributes:
        names: the joint of each velocity entry, in Pinocchio's order (size nv).
        static: gravity at the current tilt, rnea(q, 0, 0).
        dynamic: rnea(q, v, a) - rnea(q, 0, 0).
        travel: the part of ``dynamic`` the platform's travel alone causes.
        height: the part d0's motion alone causes.
        pitch: the part theta1's motion alone causes.
        arm: the part the arm's own motion causes.
    """

    names: tuple[str, ...]
    static: FloatArray
    dynamic: FloatArray
    travel: FloatArray
    height: FloatArray
    pitch: FloatArray
    arm: FloatArray

    @property
    def coupling(self) -> FloatArray:
        """Velocity-product cross terms between groups: dynamic minus its four parts."""
        return self.dynamic - self.travel - self.height - self.pitch - self.arm

    @property
    def total(self) -> FloatArray:
        """The full inverse dynamics rnea(q, v, a): static plus dynamic."""
        return self.static + self.dynamic

    def index(self, joint: str) -> int:
        """Column of ``joint`` in the arrays.

        Raises:
            FrameNotFound: listing the joints.
        """
        try:
            return self.names.index(joint)
        except ValueError:
            raise FrameNotFound(joint, self.names, kind="joint") from None

    def on(self, joints: tuple[str, ...] = ARM_JOINTS, part: Part = "dynamic") -> FloatArray:
        """The columns of ``joints`` of one part, shape (n, len(joints)).

        Args:
            joints: joint names; default joint2..joint4.
            part: one of :data:`PARTS`.

        Raises:
            FrameNotFound: an unknown joint.
            ParameterError: an unknown part.
        """
        if part not in PARTS:
            raise ParameterError("part", part, "one of " + ", ".join(PARTS))
        values: FloatArray = getattr(self, part)
        return values[:, [self.index(joint) for joint in joints]]


def velocity_names(robot: RobotModel) -> tuple[str, ...]:
    """The joint of each velocity entry of ``robot``, in Pinocchio's order (size nv)."""
    names = [""] * robot.nv
    model = robot.model
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        for k in range(joint.nv):
            names[joint.idx_v + k] = model.names[joint_id]
    return tuple(names)


def _as_samples(name: str, value: ArrayLike, width: int) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    array = array[np.newaxis] if array.ndim == 1 else array
    if array.ndim != 2 or array.shape[1] != width:
        raise ConfigurationError(f"{name} has shape {np.shape(value)}; expected ({width},) or (n, {width})")
    if not np.isfinite(array).all():
        raise ConfigurationError(f"{name} has non-finite entries")
    return array


def disturbance_torques(robot: RobotModel, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> DisturbanceTorques:
    """Split the inverse dynamics at each sample (q, v, a) into static and dynamic parts.

    Costs one RNEA for gravity, one for the whole motion, and one per velocity
    group that moves (groups whose v and a entries are all zero are skipped).

    Args:
        robot: the loaded robot.
        q: configurations, shape (nq,) or (n, nq).
        v: generalized velocities, shape (nv,) or (n, nv).
        a: generalized accelerations, shape (nv,) or (n, nv).

    Raises:
        ConfigurationError: mis-shaped or non-finite inputs, or different sample counts.
    """
    qs = _as_samples("q", q, robot.nq)
    vs = _as_samples("v", v, robot.nv)
    accelerations = _as_samples("a", a, robot.nv)
    n = qs.shape[0]
    if vs.shape[0] != n or accelerations.shape[0] != n:
        raise ConfigurationError(
            f"q, v and a have {n}, {vs.shape[0]} and {accelerations.shape[0]} samples; expected equal counts"
        )
    model = robot.model
    data = model.createData()
    zero = np.zeros(robot.nv)
    static = np.empty((n, robot.nv))
    dynamic = np.empty((n, robot.nv))
    for i in range(n):
        static[i] = pin.rnea(model, data, qs[i], zero, zero)
        dynamic[i] = pin.rnea(model, data, qs[i], vs[i], accelerations[i]) - static[i]

    parts: dict[str, FloatArray] = {}
    for group, joints in GROUPS.items():
        columns = robot.v_indices(joints)
        group_v = np.zeros_like(vs)
        group_a = np.zeros_like(accelerations)
        group_v[:, columns] = vs[:, columns]
        group_a[:, columns] = accelerations[:, columns]
        part = np.zeros((n, robot.nv))
        moving = np.flatnonzero(np.any(group_v != 0.0, axis=1) | np.any(group_a != 0.0, axis=1))
        for i in moving.tolist():
            part[i] = pin.rnea(model, data, qs[i], group_v[i], group_a[i]) - static[i]
        parts[group] = part
    return DisturbanceTorques(names=velocity_names(robot), static=static, dynamic=dynamic, **parts)


def terrain_disturbance(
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
) -> DisturbanceTorques:
    """The disturbance torques while the robot travels over ``profile`` at constant speed.

    :func:`~wmm.dynamics.motion.terrain_motion` then :func:`disturbance_torques`;
    the arguments are those of :func:`~wmm.dynamics.motion.terrain_motion`.
    """
    motion = terrain_motion(
        robot,
        profile,
        s,
        speed,
        posture=posture,
        arm_rates=arm_rates,
        arm_accelerations=arm_accelerations,
        model=model,
        caster_offset=caster_offset,
    )
    return disturbance_torques(robot, motion.q, motion.v, motion.a)
