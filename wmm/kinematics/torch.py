"""The welding torch in the world (2.11, 2.14, 2.15), vectorised.

The moving frame has its origin at C (world height 0), x along the heading
phi and z up, so a point P = (P_mx, P_my, P_z) of the moving frame is at
``(x_c, y_c, 0) + R_z(phi) P`` in the world. (2.11) is the special case of
heading 0 with the torch on the right (P_my = -l5); the thesis's text says
90 deg there, which is an erratum: use (2.14).

The ``torch_tip`` frame (as in the URDF): z along the torch axis towards the
tip, x along link 4 (forward when level), y = z x x. In link 4's frame
(x down, z forward when level) the axis is ``(cos tilt, sigma sin tilt, 0)``;
with link 4 level it is ``(0, sigma sin tilt, -cos tilt)`` in the moving frame:
torch_tilt from straight down towards the wall on the torch's side.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wmm.kinematics.arm import ArmGeometry, _angles, arm_task_jacobian, link4_pitch, torch_tip_moving

#: Columns of :func:`torch_jacobian_world`, by joint name of the robot description.
TORCH_JACOBIAN_COLUMNS = (
    "base_x",
    "base_y",
    "base_yaw",
    "terrain_z",
    "terrain_pitch",
    "joint2",
    "joint3",
    "joint4",
)


def _yaw_matrix(phi: np.ndarray) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    out = np.zeros(phi.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 1] = c, -s
    out[..., 1, 0], out[..., 1, 1] = s, c
    out[..., 2, 2] = 1.0
    return out


def torch_world(x_c: ArrayLike, y_c: ArrayLike, phi: ArrayLike, P: ArrayLike) -> np.ndarray:
    """World position of a moving-frame point, the torch tip W of (2.14).

    Args:
        x_c: world x of C [m].
        y_c: world y of C [m].
        phi: heading [rad].
        P: the point in the moving frame, (P_mx, P_my, z) [m], shape S + (3,).

    Returns:
        ``(x_w, y_w, z_w)`` [m], shape S + (3,).
    """
    P = np.asarray(P, dtype=float)
    x_c, y_c, phi = _angles(x_c, y_c, phi)
    c, s = np.cos(phi), np.sin(phi)
    x_w = x_c + P[..., 0] * c - P[..., 1] * s
    y_w = y_c + P[..., 0] * s + P[..., 1] * c
    return np.stack(np.broadcast_arrays(x_w, y_w, P[..., 2]), axis=-1)


def torch_velocity(
    phi: ArrayLike,
    P_mx: ArrayLike,
    P_my: ArrayLike,
    v: ArrayLike,
    w: ArrayLike,
    vxm: ArrayLike,
    vzm: ArrayLike,
) -> np.ndarray:
    """The torch tip's world velocity from the platform and arm rates (2.15).

    ``(xdot_w, ydot_w) = R(phi) (v - w P_my + vxm, w P_mx)``, ``zdot_w = vzm``,
    ``phidot_w = w``: the derivative of (2.14) with ``Pdot_my = 0`` (every joint
    of the chain turns about the moving y, so P_my is fixed). The thesis's
    printed matrix agrees.

    Args:
        phi: heading [rad].
        P_mx: tip x in the moving frame [m].
        P_my: tip y in the moving frame [m] (sigma l5).
        v: forward speed of C [m/s].
        w: yaw rate [rad/s].
        vxm: ``Pdot_mx``, the tip's moving-frame x rate from the arm and terrain [m/s].
        vzm: the tip's vertical rate from the arm and terrain [m/s] (``zdot_p``,
            including the terrain's d0dot: (2.12) gives ``zdot_p - d0dot``).

    Returns:
        ``(xdot_w, ydot_w, zdot_w, phidot_w)`` [m/s, m/s, m/s, rad/s], shape S + (4,).
    """
    phi, P_mx, P_my, v, w, vxm, vzm = _angles(phi, P_mx, P_my, v, w, vxm, vzm)
    c, s = np.cos(phi), np.sin(phi)
    forward = v - w * P_my + vxm  # moving-frame x velocity of the tip
    lateral = w * P_mx  # moving-frame y velocity of the tip
    return np.stack((c * forward - s * lateral, s * forward + c * lateral, vzm, w.copy()), axis=-1)


def torch_rotation(
    geometry: ArmGeometry,
    t1: ArrayLike,
    t2: ArrayLike,
    t3: ArrayLike,
    t4: ArrayLike,
    phi: ArrayLike = 0.0,
) -> np.ndarray:
    """Rotation of the ``torch_tip`` (and ``torch``) frame: ``R_z(phi) R_y(pitch) R_mount``.

    Args:
        geometry: the arm (side and torch tilt).
        t1: theta1 [rad].
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].
        phi: heading [rad]; 0 gives the rotation in the moving frame.

    Returns:
        Rotation from the torch frame to the world (moving frame if phi = 0), shape S + (3, 3).
    """
    pitch, phi = np.broadcast_arrays(link4_pitch(t1, t2, t3, t4), np.asarray(phi, dtype=float))
    ct, st = np.cos(geometry.torch_tilt), geometry.side * np.sin(geometry.torch_tilt)
    # columns x, y, z of the torch frame in link 4's frame
    mount = np.array([[0.0, st, ct], [0.0, -ct, st], [1.0, 0.0, 0.0]])
    cp, sp = np.cos(pitch), np.sin(pitch)
    link4 = np.zeros(pitch.shape + (3, 3))
    link4[..., 0, 0], link4[..., 0, 2] = cp, sp
    link4[..., 1, 1] = 1.0
    link4[..., 2, 0], link4[..., 2, 2] = -sp, cp
    return _yaw_matrix(phi) @ link4 @ mount


def torch_axis(
    geometry: ArmGeometry,
    t1: ArrayLike,
    t2: ArrayLike,
    t3: ArrayLike,
    t4: ArrayLike,
    phi: ArrayLike = 0.0,
) -> np.ndarray:
    """Unit direction of the torch, towards the tip: the torch frame's z.

    ``(cos(pitch) cos(tilt), sigma sin(tilt), -sin(pitch) cos(tilt))`` in the
    moving frame, with ``pitch = theta1 + ... + theta4``; with (2.7) (pitch = pi/2)
    it is ``(0, sigma sin tilt, -cos tilt)`` whatever d0 and theta1 are.

    Args:
        geometry: the arm.
        t1: theta1 [rad].
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].
        phi: heading [rad]; 0 gives the direction in the moving frame.

    Returns:
        Shape S + (3,).
    """
    return torch_rotation(geometry, t1, t2, t3, t4, phi)[..., :, 2]


def transform_torch_tip_to_world(
    geometry: ArmGeometry,
    x_c: ArrayLike,
    y_c: ArrayLike,
    phi: ArrayLike,
    d0: ArrayLike,
    t1: ArrayLike,
    t2: ArrayLike,
    t3: ArrayLike,
    t4: ArrayLike,
) -> np.ndarray:
    """Placement of the ``torch_tip`` frame in the world, (2.6) and (2.14) with the torch's axes.

    Returns:
        Homogeneous transforms, shape S + (4, 4).
    """
    rotation = torch_rotation(geometry, t1, t2, t3, t4, phi)
    position = torch_world(x_c, y_c, phi, torch_tip_moving(geometry, d0, t1, t2, t3, t4))
    out = np.zeros(np.broadcast_shapes(rotation.shape[:-2], position.shape[:-1]) + (4, 4))
    out[..., :3, :3] = rotation
    out[..., :3, 3] = position
    out[..., 3, 3] = 1.0
    return out


def torch_jacobian_world(
    geometry: ArmGeometry,
    phi: ArrayLike,
    d0: ArrayLike,
    t1: ArrayLike,
    t2: ArrayLike,
    t3: ArrayLike,
    t4: ArrayLike,
) -> np.ndarray:
    """The torch tip's Jacobian, [linear; angular], at the tip with world axes (LOCAL_WORLD_ALIGNED).

    Columns :data:`TORCH_JACOBIAN_COLUMNS` (the wheels' columns are zero and left
    out); the terrain and arm columns are :func:`arm_task_jacobian` turned by
    R_z(phi); the yaw column is ``e_z x R_z(phi) P`` and ``e_z``.

    Returns:
        Shape S + (6, 8).
    """
    phi, d0, t1, t2, t3, t4 = _angles(phi, d0, t1, t2, t3, t4)
    offset = torch_world(0.0, 0.0, phi, torch_tip_moving(geometry, d0, t1, t2, t3, t4))
    task = arm_task_jacobian(geometry, t1, t2, t3, t4)
    c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
    out = np.zeros(phi.shape + (6, 8))
    out[..., 0, 0] = 1.0
    out[..., 1, 1] = 1.0
    out[..., 0, 2], out[..., 1, 2], out[..., 5, 2] = -offset[..., 1], offset[..., 0], 1.0
    out[..., 0, 3:] = c * task[..., 0, :]  # R_z(phi) (Jx, 0, Jz)
    out[..., 1, 3:] = s * task[..., 0, :]
    out[..., 2, 3:] = task[..., 1, :]
    out[..., 3, 3:] = -s * task[..., 2, :]  # R_z(phi) (0, Jpitch, 0)
    out[..., 4, 3:] = c * task[..., 2, :]
    return out
