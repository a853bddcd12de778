"""From the floor under the platform to the virtual joints d0 and theta1 and their rates.

The terrain enters the arm's chain as two virtual joints (MODEL.md section 1):
``d0``, the height of the platform centre C (the wheel contact), and ``theta1``,
the platform pitch, positive nose down, so that an uphill floor ahead gives a
negative theta1. Two models of the pitch:

- ``"two_contact"``: the wheel axle contact at ``s`` and the caster contact a
  distance ``c`` behind it set the pitch, ``tan(-theta1) = (f(s) - f(s - c)) / c``.
  The caster is taken ``c`` behind in ``s`` (not ``c cos theta1``: 0.06 % at 2 deg).
- ``"point_slope"``: the thesis's, ``tan(-theta1) = f'(s)``, the limit c -> 0.

In both, ``d0 = f(s)``. The wheel is taken to touch the floor right under its axle
(the contact point's shift on a curved floor is neglected, as in the thesis).

Time derivatives follow by the chain rule from the travel ``s(t)``: with
``u = tan(-theta1)`` and ``u_s = du/ds``,
``theta1_dot = -u_s s_dot / (1 + u^2)`` and
``theta1_ddot = -u_ddot / (1 + u^2) + 2 u u_dot^2 / (1 + u^2)^2``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from wmm.exceptions import ParameterError, check_nonnegative
from wmm.terrain.profile import FloatArray, TerrainProfile

PitchModel = Literal["two_contact", "point_slope"]
#: Default distance from the wheel axle contact back to the caster contact [m].
DEFAULT_CASTER_OFFSET = 0.20


@dataclass(frozen=True)
class VirtualJoints:
    """The terrain's virtual joints and their time derivatives.

    Each field is a float, or an array of the broadcast shape of the inputs.

    Attributes:
        d0: height of the platform centre C [m].
        theta1: platform pitch [rad], positive nose down.
        d0_dot: rate of d0 [m/s].
        theta1_dot: rate of theta1 [rad/s].
        d0_ddot: acceleration of d0 [m/s^2].
        theta1_ddot: acceleration of theta1 [rad/s^2].
    """

    d0: float | FloatArray
    theta1: float | FloatArray
    d0_dot: float | FloatArray
    theta1_dot: float | FloatArray
    d0_ddot: float | FloatArray
    theta1_ddot: float | FloatArray


def pitch_slope(
    profile: TerrainProfile,
    s: FloatArray,
    *,
    caster_offset: float = DEFAULT_CASTER_OFFSET,
    model: PitchModel = "two_contact",
    order: int = 0,
) -> FloatArray:
    """Return ``d^order u / ds^order`` of the pitch slope ``u = tan(-theta1)`` at ``s``.

    Args:
        profile: the floor.
        s: axle positions [m], a float array.
        caster_offset: c [m], used by the two-contact model.
        model: ``"two_contact"`` or ``"point_slope"``.
        order: 0 to 2.
    """
    if model == "point_slope":
        return np.asarray(profile.derivative(s, order + 1), dtype=np.float64)
    if model == "two_contact":
        if caster_offset == 0.0:
            raise ParameterError("caster_offset", 0.0, "> 0 for the two-contact model")
        ahead = np.asarray(profile.derivative(s, order), dtype=np.float64)
        behind = np.asarray(profile.derivative(s - caster_offset, order), dtype=np.float64)
        return (ahead - behind) / caster_offset
    raise ParameterError("model", model, "'two_contact' or 'point_slope'")


def terrain_joints(
    profile: TerrainProfile,
    s: ArrayLike,
    s_dot: ArrayLike,
    s_ddot: ArrayLike = 0.0,
    *,
    caster_offset: float = DEFAULT_CASTER_OFFSET,
    model: PitchModel = "two_contact",
) -> VirtualJoints:
    """Return d0, theta1 and their exact first and second time derivatives.

    Vectorised: ``s``, ``s_dot`` and ``s_ddot`` broadcast together; all floats
    give float fields.

    Args:
        profile: the floor height f(s).
        s: distance travelled by the axle [m].
        s_dot: travel speed [m/s] (signed).
        s_ddot: travel acceleration [m/s^2].
        caster_offset: c, the axle-to-caster distance [m], > 0 for the two-contact
            model (ignored by the point-slope model).
        model: ``"two_contact"`` (default) or ``"point_slope"`` (the thesis's).

    Raises:
        ParameterError: an unknown model, a caster offset not > 0 (two-contact),
            non-finite inputs, or ``s`` (or ``s - c``) outside the profile's domain.
    """
    caster_offset = check_nonnegative("caster_offset", caster_offset)
    position, speed, acceleration = np.broadcast_arrays(
        np.asarray(s, dtype=np.float64),
        np.asarray(s_dot, dtype=np.float64),
        np.asarray(s_ddot, dtype=np.float64),
    )
    for name, values in (("s_dot", speed), ("s_ddot", acceleration)):
        if not np.isfinite(values).all():
            raise ParameterError(name, values, "finite values")
    scalar = position.ndim == 0

    height = np.asarray(profile.derivative(position, 0), dtype=np.float64)
    slope = np.asarray(profile.derivative(position, 1), dtype=np.float64)
    curvature = np.asarray(profile.derivative(position, 2), dtype=np.float64)
    d0_dot = slope * speed
    d0_ddot = curvature * speed**2 + slope * acceleration

    u, u_s, u_ss = (
        pitch_slope(profile, position, caster_offset=caster_offset, model=model, order=order)
        for order in (0, 1, 2)
    )
    u_dot = u_s * speed
    u_ddot = u_ss * speed**2 + u_s * acceleration
    denominator = 1.0 + u**2
    theta1 = -np.arctan(u)
    theta1_dot = -u_dot / denominator
    theta1_ddot = -u_ddot / denominator + 2.0 * u * u_dot**2 / denominator**2

    fields = (height, theta1, d0_dot, theta1_dot, d0_ddot, theta1_ddot)
    if scalar:
        return VirtualJoints(*(float(value) for value in fields))
    return VirtualJoints(*fields)
