"""What a seam asks of the torch at a given time: :class:`SeamReference`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatOrArray = float | npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class SeamReference:
    """The reference the controller tracks: the seam point reached at time ``time``.

    For a scalar time every scalar field is a ``float`` and the vector fields have
    shape (3,); for times of shape S the scalar fields have shape S and the vector
    fields shape S + (3,). All quantities are in the world frame (z up).

    Attributes:
        time: time since the start of the seam t [s].
        arc_length: 3D arc length reached, s = speed * t [m].
        position: seam point (x_r, y_r, z_r) [m].
        velocity: its time derivative [m/s]; its norm is the welding speed.
        acceleration: second time derivative of the position [m/s^2].
        heading: phi_r, direction of the horizontal tangent, atan2(ydot_r, xdot_r),
            unwrapped continuously along the seam (not wrapped to (-pi, pi]) [rad].
        speed: v_r, the horizontal speed, norm of (xdot_r, ydot_r) [m/s]: the v_r of
            the control law (2.21). Equal to the welding speed on a level seam.
        turn_rate: w_r = dphi_r/dt [rad/s]; positive when turning left
            (counter-clockwise seen from above).
        turn_acceleration: dw_r/dt [rad/s^2].
        vertical_rate: dz_r/dt [m/s].
    """

    time: FloatOrArray
    arc_length: FloatOrArray
    position: npt.NDArray[np.float64]
    velocity: npt.NDArray[np.float64]
    acceleration: npt.NDArray[np.float64]
    heading: FloatOrArray
    speed: FloatOrArray
    turn_rate: FloatOrArray
    turn_acceleration: FloatOrArray
    vertical_rate: FloatOrArray
