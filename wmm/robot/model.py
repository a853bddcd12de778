"""The Pinocchio model of the wmm robot, loaded from its description, with named indices.

Velocity layout: Pinocchio orders joints depth-first as the URDF tree has them;
never assume it. :class:`RobotModel` looks every index up by joint name once:

- ``base_x``, ``base_y`` (prismatic, world x and y of C), ``base_yaw``
  (continuous: two entries in q, cos and sin, one in v);
- ``terrain_z`` (d0) and ``terrain_pitch`` (theta1), the terrain's virtual joints;
- ``joint2``, ``joint3``, ``joint4``, the driven arm;
- ``wheel_left``, ``wheel_right`` (continuous).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import pinocchio as pin

from wmm.description.parameters import Parameters
from wmm.description.render import render_urdf
from wmm.exceptions import ConfigurationError, FrameNotFound

BASE_JOINTS = ("base_x", "base_y", "base_yaw")
TERRAIN_JOINTS = ("terrain_z", "terrain_pitch")
ARM_JOINTS = ("joint2", "joint3", "joint4")
WHEEL_JOINTS = ("wheel_left", "wheel_right")
TORCH_TIP = "torch_tip"
TORCH = "torch"
MOVING_FRAME = "moving_frame"

# The thesis's start posture (table 4-1): theta2 = theta3 = theta4 = 30 deg.
DEFAULT_ARM_ANGLES = (math.radians(30.0), math.radians(30.0), math.radians(30.0))


@dataclass(frozen=True, eq=False)
class RobotModel:
    """A loaded wmm robot: parameters, URDF, Pinocchio models and named indices.

    Build one with :func:`load_robot`. The Pinocchio objects are shared: make a
    :class:`~wmm.robot.state.RobotState` for each thread of computation.

    Attributes:
        params: the description parameters the model was built from.
        urdf: the URDF text.
        model: the kinematic and inertial model.
        visual_model: the visual geometries.
        collision_model: the collision geometries.
    """

    params: Parameters
    urdf: str
    model: pin.Model
    visual_model: pin.GeometryModel
    collision_model: pin.GeometryModel
    _q_index: Mapping[str, int] = field(repr=False, default_factory=dict)
    _v_index: Mapping[str, int] = field(repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        names = list(self.model.names)
        q_index: dict[str, int] = {}
        v_index: dict[str, int] = {}
        for name in BASE_JOINTS + TERRAIN_JOINTS + ARM_JOINTS + WHEEL_JOINTS:
            if name not in names:
                raise FrameNotFound(name, names[1:], kind="joint")
            joint = self.model.joints[self.model.getJointId(name)]
            q_index[name] = joint.idx_q
            v_index[name] = joint.idx_v
        object.__setattr__(self, "_q_index", q_index)
        object.__setattr__(self, "_v_index", v_index)

    @property
    def nq(self) -> int:
        """Size of a configuration vector q."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Size of a velocity vector v (the tangent space)."""
        return int(self.model.nv)

    def q_index(self, joint: str) -> int:
        """First index of ``joint`` in q."""
        try:
            return self._q_index[joint]
        except KeyError:
            raise FrameNotFound(joint, list(self._q_index), kind="joint") from None

    def v_index(self, joint: str) -> int:
        """Index of ``joint`` in v."""
        try:
            return self._v_index[joint]
        except KeyError:
            raise FrameNotFound(joint, list(self._v_index), kind="joint") from None

    def v_indices(self, joints: tuple[str, ...]) -> np.ndarray:
        """Indices in v of several joints, in the order given."""
        return np.array([self.v_index(joint) for joint in joints], dtype=int)

    def frame_id(self, name: str) -> int:
        """Pinocchio's id of the frame ``name``.

        Raises:
            FrameNotFound: listing the frames the model has.
        """
        if not self.model.existFrame(name):
            raise FrameNotFound(name, [frame.name for frame in self.model.frames])
        return int(self.model.getFrameId(name))

    def configuration(
        self,
        *,
        x: float = 0.0,
        y: float = 0.0,
        phi: float = 0.0,
        d0: float = 0.0,
        theta1: float = 0.0,
        theta2: float = DEFAULT_ARM_ANGLES[0],
        theta3: float = DEFAULT_ARM_ANGLES[1],
        theta4: float = DEFAULT_ARM_ANGLES[2],
        wheel_left: float = 0.0,
        wheel_right: float = 0.0,
    ) -> np.ndarray:
        """A configuration vector q from the thesis's coordinates (2.2, 2.5).

        Args:
            x: world x of the platform centre C [m].
            y: world y of C [m].
            phi: heading [rad], counter-clockwise from the world x axis.
            d0: terrain height of C [m].
            theta1: terrain pitch [rad], positive nose down.
            theta2: joint2 [rad].
            theta3: joint3 [rad].
            theta4: joint4 [rad].
            wheel_left: left wheel angle [rad].
            wheel_right: right wheel angle [rad].

        Raises:
            ConfigurationError: if any value is not finite.
        """
        values = (x, y, phi, d0, theta1, theta2, theta3, theta4, wheel_left, wheel_right)
        if not all(math.isfinite(value) for value in values):
            raise ConfigurationError(f"non-finite coordinate in {values}")
        q = pin.neutral(self.model)
        q[self._q_index["base_x"]] = x
        q[self._q_index["base_y"]] = y
        for name, angle in (("base_yaw", phi), ("wheel_left", wheel_left), ("wheel_right", wheel_right)):
            index = self._q_index[name]
            q[index : index + 2] = (math.cos(angle), math.sin(angle))
        for name, value in zip(
            TERRAIN_JOINTS + ARM_JOINTS, (d0, theta1, theta2, theta3, theta4), strict=True
        ):
            q[self._q_index[name]] = value
        return q

    def coordinates(self, q: np.ndarray) -> dict[str, float]:
        """The thesis's coordinates of a configuration q: the inverse of :meth:`configuration`."""
        self.check_configuration(q)
        out = {"x": float(q[self._q_index["base_x"]]), "y": float(q[self._q_index["base_y"]])}
        for key, name in (("phi", "base_yaw"), ("wheel_left", "wheel_left"), ("wheel_right", "wheel_right")):
            index = self._q_index[name]
            out[key] = math.atan2(q[index + 1], q[index])
        for key, name in zip(
            ("d0", "theta1", "theta2", "theta3", "theta4"), TERRAIN_JOINTS + ARM_JOINTS, strict=True
        ):
            out[key] = float(q[self._q_index[name]])
        return out

    def check_configuration(self, q: np.ndarray) -> None:
        """Raise :class:`ConfigurationError` unless q has size nq and finite entries."""
        if np.shape(q) != (self.nq,):
            raise ConfigurationError(f"q has shape {np.shape(q)}; expected ({self.nq},)")
        if not np.all(np.isfinite(q)):
            raise ConfigurationError(
                f"q has non-finite entries at {np.flatnonzero(~np.isfinite(q)).tolist()}"
            )


def load_robot(params: Parameters | None = None, **overrides: object) -> RobotModel:
    """Load the wmm robot: render the xacro, validate, and build the Pinocchio models.

    Args:
        params: checked description parameters; the defaults if None.
        **overrides: parameter values to change, checked (``l1=0.3``, ``torch_side="left"``).

    Raises:
        ParameterError: an unknown name or a bad value.
        DescriptionError: a description that fails to render, parse or validate.
    """
    base = params if params is not None else Parameters.defaults()
    if overrides:
        base = base.replace(**overrides)
    return _load_cached(base)


@lru_cache(maxsize=16)
def _load_cached(params: Parameters) -> RobotModel:
    urdf = render_urdf(params)
    return robot_from_urdf(urdf, params)


def robot_from_urdf(urdf: str, params: Parameters) -> RobotModel:
    """Build a :class:`RobotModel` from URDF text, validated before and after loading.

    Raises:
        DescriptionError: the URDF cannot be loaded or breaks a physical rule.
        FrameNotFound: it lacks one of wmm's joints (``base_x`` ... ``joint4``).
    """
    from wmm.description.load import load_urdf_models

    models = load_urdf_models(urdf, source="wmm URDF")
    return RobotModel(params, urdf, models.model, models.visual_model, models.collision_model)
