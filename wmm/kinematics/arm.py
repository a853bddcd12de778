"""Closed-form kinematics of the arm on the terrain's virtual joints (2.5 to 2.13), vectorised.

The chain in the moving frame (origin C, x along the heading, z up, level):
``T = A0(d0) A1(theta1) A2(theta2) A3(theta3) A4(theta4) A5`` (2.6), where
``A0`` lifts by d0, each ``A_i`` turns by theta_i about +y (positive tilts a
link from +z towards +x; theta1 > 0 is nose down) and then goes l_i along the
link's own z, and ``A5`` goes ``sigma l5`` sideways (sigma = -1 with the torch
on the right, +1 on the left). Writing ``S12 = sin(theta1 + theta2)`` etc.,
the general chain puts the torch tip at (2.8 without 2.7)::

    x = l1 S1 + l2 S12 + l3 S123 + l4 S1234
    y = sigma l5
    z = d0 + l1 C1 + l2 C12 + l3 C123 + l4 C1234

and link 4 at the pitch ``theta1 + theta2 + theta3 + theta4`` about +y. The
orientation constraint (2.7), ``theta1 + ... + theta4 = pi/2``, keeps link 4
level and pointing forward; with theta1 eliminated by (2.9) the tip is (2.10).

Errata to the thesis, in these conventions (the thesis's joint sense is ours,
so no sign flips): (2.6) and (2.8) print ``l4`` for ``l4 S1234`` and drop
``l4 C1234``, i.e. they already assume (2.7); (2.8) and (2.10) print ``+l5``
for the lateral offset, which (2.11) then subtracts: here it is ``sigma l5``.
(2.12) and (2.13) check out numerically as printed (see :func:`thesis_jacobian`).

Every function broadcasts its angle arguments (any shapes) and returns arrays
with trailing dimensions for vectors (3,) and matrices (3, 5), (4, 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wmm.description.parameters import Parameters
from wmm.exceptions import ParameterError, SingularConfiguration, check_finite, check_positive


@dataclass(frozen=True)
class ArmGeometry:
    """Lengths and torch mounting of the arm (thesis ch. 4, our defaults.yaml).

    Attributes:
        l1: mast, wheel contact line to joint2 [m].
        l2: link 2, joint2 to joint3 [m].
        l3: link 3, joint3 to joint4 [m].
        l4: link 4, joint4 to the lateral offset [m].
        l5: lateral offset of the torch tip [m].
        side: sigma, +1.0 with the torch on the left of the path (+y), -1.0 on the right.
        torch_tilt: torch axis from straight down towards the wall [rad].
    """

    l1: float
    l2: float
    l3: float
    l4: float
    l5: float
    side: float = -1.0
    torch_tilt: float = math.pi / 4.0

    def __post_init__(self) -> None:
        for name in ("l1", "l2", "l3", "l4", "l5"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.side not in (-1.0, 1.0):
            raise ParameterError("side", self.side, "-1.0 (torch on the right) or +1.0 (left)")
        object.__setattr__(self, "side", float(self.side))
        object.__setattr__(self, "torch_tilt", check_finite("torch_tilt", self.torch_tilt))

    @classmethod
    def from_parameters(cls, params: Parameters | None = None) -> ArmGeometry:
        """The geometry of a description's parameters (the defaults if None)."""
        p = params if params is not None else Parameters.defaults()
        lengths = (float(p["l1"]), float(p["l2"]), float(p["l3"]), float(p["l4"]), float(p["l5"]))
        return cls(*lengths, side=p.side_sign, torch_tilt=float(p["torch_tilt"]))


def _angles(*angles: ArrayLike) -> tuple[np.ndarray, ...]:
    """The arguments as float arrays, broadcast to one shape."""
    return tuple(np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in angles)))


def theta1_for_level(t2: ArrayLike, t3: ArrayLike, t4: ArrayLike) -> np.ndarray:
    """The theta1 [rad] that keeps link 4 level (2.9): ``pi/2 - theta2 - theta3 - theta4``."""
    t2, t3, t4 = _angles(t2, t3, t4)
    return math.pi / 2.0 - t2 - t3 - t4


def link4_pitch(t1: ArrayLike, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike) -> np.ndarray:
    """Pitch of link 4 about the moving frame's +y [rad]: ``theta1 + ... + theta4``; pi/2 is level (2.7)."""
    t1, t2, t3, t4 = _angles(t1, t2, t3, t4)
    return t1 + t2 + t3 + t4


def torch_tip_moving(
    geometry: ArmGeometry, d0: ArrayLike, t1: ArrayLike, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike
) -> np.ndarray:
    """The torch tip in the moving frame, general chain (2.8 without 2.7).

    Args:
        geometry: the arm.
        d0: terrain height of C [m].
        t1: terrain pitch theta1 [rad], positive nose down.
        t2: joint2 [rad].
        t3: joint3 [rad].
        t4: joint4 [rad].

    Returns:
        ``(x, y, z)`` [m], shape S + (3,).
    """
    d0, t1, t2, t3, t4 = _angles(d0, t1, t2, t3, t4)
    g = geometry
    a1, a12, a123 = t1, t1 + t2, t1 + t2 + t3
    a1234 = a123 + t4
    x = g.l1 * np.sin(a1) + g.l2 * np.sin(a12) + g.l3 * np.sin(a123) + g.l4 * np.sin(a1234)
    z = d0 + g.l1 * np.cos(a1) + g.l2 * np.cos(a12) + g.l3 * np.cos(a123) + g.l4 * np.cos(a1234)
    return np.stack((x, np.full_like(x, g.side * g.l5), z), axis=-1)


def arm_transform(
    geometry: ArmGeometry, d0: ArrayLike, t1: ArrayLike, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike
) -> np.ndarray:
    """``T = A0 A1 A2 A3 A4 A5`` (2.6), general: the torch tip with link 4's axes, in the moving frame.

    The rotation is ``R_y(theta1 + theta2 + theta3 + theta4)``: link 4's z (its
    length) is the moving x when level, and its x points straight down.

    Args:
        geometry: the arm.
        d0: terrain height of C [m].
        t1: theta1 [rad].
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].

    Returns:
        Homogeneous transforms from the tip frame to the moving frame, shape S + (4, 4).
    """
    position = torch_tip_moving(geometry, d0, t1, t2, t3, t4)
    pitch = link4_pitch(t1, t2, t3, t4)
    c, s = np.cos(pitch), np.sin(pitch)
    out = np.zeros(pitch.shape + (4, 4))
    out[..., 0, 0], out[..., 0, 2] = c, s
    out[..., 1, 1] = 1.0
    out[..., 2, 0], out[..., 2, 2] = -s, c
    out[..., :3, 3] = position
    out[..., 3, 3] = 1.0
    return out


def torch_tip_level(
    geometry: ArmGeometry, d0: ArrayLike, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike
) -> np.ndarray:
    """The torch tip in the moving frame with link 4 level (2.10, assumes 2.7).

    ``x = l4 + l3 C4 + l2 C34 + l1 C234``, ``y = sigma l5``,
    ``z = d0 + l3 S4 + l2 S34 + l1 S234``: (2.8) with theta1 from (2.9).

    Args:
        geometry: the arm.
        d0: terrain height of C [m].
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].

    Returns:
        ``(x, y, z)`` [m], shape S + (3,).
    """
    d0, t2, t3, t4 = _angles(d0, t2, t3, t4)
    g = geometry
    a4, a34, a234 = t4, t3 + t4, t2 + t3 + t4
    x = g.l4 + g.l3 * np.cos(a4) + g.l2 * np.cos(a34) + g.l1 * np.cos(a234)
    z = d0 + g.l3 * np.sin(a4) + g.l2 * np.sin(a34) + g.l1 * np.sin(a234)
    return np.stack((x, np.full_like(x, g.side * g.l5), z), axis=-1)


def arm_task_jacobian(
    geometry: ArmGeometry, t1: ArrayLike, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike
) -> np.ndarray:
    """The physical task Jacobian of the general chain, in the moving frame.

    Rows: the tip's moving-frame x and z rates [m/s] and link 4's pitch rate
    about the moving +y [rad/s]; columns: (d0, theta1, theta2, theta3, theta4),
    every joint independent (no 2.7). Column k of the arm joints is
    ``(sum_{i>=k} l_i C1..i, -sum_{i>=k} l_i S1..i, 1)``; d0's is ``(0, 1, 0)``.
    It is ``wmm.robot.RobotState.arm_task`` in closed form: columns 0-1 its
    J_terrain, columns 2-4 its J_arm.

    Args:
        geometry: the arm.
        t1: theta1 [rad].
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].

    Returns:
        Shape S + (3, 5).
    """
    t1, t2, t3, t4 = _angles(t1, t2, t3, t4)
    g = geometry
    sums = (t1, t1 + t2, t1 + t2 + t3, t1 + t2 + t3 + t4)
    lengths = (g.l1, g.l2, g.l3, g.l4)
    out = np.zeros(t1.shape + (3, 5))
    out[..., 1, 0] = 1.0
    x_rate = np.zeros_like(t1)
    z_rate = np.zeros_like(t1)
    for k in range(3, -1, -1):  # accumulate from link 4 down to link 1
        x_rate = x_rate + lengths[k] * np.cos(sums[k])
        z_rate = z_rate - lengths[k] * np.sin(sums[k])
        out[..., 0, k + 1] = x_rate
        out[..., 1, k + 1] = z_rate
    out[..., 2, 1:] = 1.0
    return out


def thesis_jacobian(geometry: ArmGeometry, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike) -> np.ndarray:
    """The thesis's arm Jacobian (2.12): ``[xdot_p, zdot_p - d0dot, w_p] = J [w2, w3, w4]``.

    Rows 1-2 differentiate (2.10), where theta1 = pi/2 - theta2 - theta3 - theta4
    is eliminated: column j is the physical column of theta_j minus that of
    theta1 (x and z rows of :func:`arm_task_jacobian`, evaluated with 2.7). Row 3
    is [1, 1, 1]: ``w_p = w2 + w3 + w4`` is link 4's pitch rate relative to the
    platform, not to the moving frame (the physical row of theta2..theta4).

    So ``J_thesis = J_arm - outer((Jx_1, Jz_1, 0), (1, 1, 1))`` with J_arm and the
    theta1 column from :func:`arm_task_jacobian`. It agrees with the physical
    Jacobian on motions that keep link 4 level: with ``w1 = theta1dot`` and
    ``w1 + w2 + w3 + w4 = 0`` (2.7), the physical rates are ``xdot_p`` and
    ``zdot_p - d0dot`` as (2.12) gives them, and ``w_p = -theta1dot``. To hold
    link 4 level on pitching terrain, ask (2.13) for ``w_p = -theta1dot``.
    Printed form checked: rows and signs are right in our conventions.

    Args:
        geometry: the arm.
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].

    Returns:
        Shape S + (3, 3); determinant ``-l2 l3 sin(theta3)``.
    """
    t2, t3, t4 = _angles(t2, t3, t4)
    g = geometry
    a = g.l1 * np.sin(t2 + t3 + t4)
    b = g.l2 * np.sin(t3 + t4)
    c = g.l3 * np.sin(t4)
    ca = g.l1 * np.cos(t2 + t3 + t4)
    cb = g.l2 * np.cos(t3 + t4)
    cc = g.l3 * np.cos(t4)
    out = np.empty(t2.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 1], out[..., 0, 2] = -a, -(a + b), -(a + b + c)
    out[..., 1, 0], out[..., 1, 1], out[..., 1, 2] = ca, ca + cb, ca + cb + cc
    out[..., 2, :] = 1.0
    return out


def thesis_jacobian_inverse(
    geometry: ArmGeometry, t2: ArrayLike, t3: ArrayLike, t4: ArrayLike, *, tolerance: float = 1e-12
) -> np.ndarray:
    """The inverse (2.13) of :func:`thesis_jacobian`, in closed form.

    ``[w2, w3, w4] = J^-1 [xdot_p, zdot_p - d0dot, w_p]``; every entry has
    ``sin(theta3)`` in its denominator (elbow straight is singular). The printed
    form is the exact inverse of (2.12) (checked numerically).

    Args:
        geometry: the arm.
        t2: theta2 [rad].
        t3: theta3 [rad].
        t4: theta4 [rad].
        tolerance: smallest accepted ``|sin(theta3)|`` (dimensionless).

    Returns:
        Shape S + (3, 3).

    Raises:
        SingularConfiguration: if ``|sin(theta3)| <= tolerance`` anywhere; its
            ``measure`` is the smallest ``|sin(theta3)|`` of the batch. Use the
            damped inverse (``wmm.robot.damped_pinv``) near the singularity.
    """
    t2, t3, t4 = _angles(t2, t3, t4)
    s3 = np.sin(t3)
    measure = float(np.min(np.abs(s3))) if s3.size else math.inf
    if not measure > tolerance:
        raise SingularConfiguration(
            f"sin(theta3) = {measure:.3g} <= {tolerance:.3g}: the elbow is straight and (2.13) is singular; "
            "keep theta3 away from 0 and pi or use the damped inverse",
            measure=measure,
        )
    g = geometry
    s2, s23, s4, c4 = np.sin(t2), np.sin(t2 + t3), np.sin(t4), np.cos(t4)
    s34, c34 = np.sin(t3 + t4), np.cos(t3 + t4)
    d2, d3, d23 = g.l2 * s3, g.l3 * s3, g.l2 * g.l3 * s3
    out = np.empty(t2.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 1], out[..., 0, 2] = c4 / d2, s4 / d2, (g.l1 * s23 + g.l2 * s3) / d2
    out[..., 1, 0] = -(g.l2 * c34 + g.l3 * c4) / d23
    out[..., 1, 1] = -(g.l2 * s34 + g.l3 * s4) / d23
    out[..., 1, 2] = -g.l1 * (g.l2 * s2 + g.l3 * s23) / d23
    out[..., 2, 0], out[..., 2, 1], out[..., 2, 2] = c34 / d3, s34 / d3, g.l1 * s2 / d3
    return out
