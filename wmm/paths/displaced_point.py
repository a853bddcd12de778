"""A drawing displaced by a deviation at one point, in plain floats: :func:`displaced_parts`.

A believed seam (:class:`~wmm.sensors.SeamTracker`) is its drawing displaced by a local
fit of the measured deviations, p(u) = P(u) + a(u) N(u) + b(u) U(u), and the controller
tracks its reference at one drawing arc length u each control period. That is
:func:`~wmm.paths.deviation.displace`, :func:`~wmm.paths.frames.arc_length_geometry` and
:func:`~wmm.paths.deviation.reference_at` over one point: here written out over floats
(about a fifth of their cost on a point, which matters at 100 Hz), with the same
operations in the same order, so the results are the same to the last bit but for the
square root's and atan2's.

The deviations are a quadratic in u (the tracker's fit), so a''' = b''' = 0.

:func:`displaced_parts` gives the reference's fields as plain floats
(:data:`ReferenceParts`), so that a caller can move the reference before the controller
sees it (the laser's believed seam, placed by the odometry's offset) without making
arrays twice; :func:`reference_from_parts` makes the :class:`~wmm.paths.SeamReference`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from wmm.paths.reference import SeamReference

#: Offsets in a flat drawing frame (36 floats: P, T, T', T'', N, N', N'', N''', U, U', U'', U''').
FRAME_SIZE = 36
_Triple = tuple[float, float, float]
#: A scalar :class:`~wmm.paths.SeamReference`'s fields in its order, as floats (its vectors as triples).
ReferenceParts = tuple[float, float, _Triple, _Triple, _Triple, float, float, float, float, float]


def reference_from_parts(parts: ReferenceParts) -> SeamReference:
    """The :class:`~wmm.paths.SeamReference` of ``parts`` (its vectors as (3,) arrays)."""
    time, arc_length, position, velocity, acceleration, heading, speed, turn, turn_rate, rise = parts
    return SeamReference(
        time=time,
        arc_length=arc_length,
        position=np.array(position),
        velocity=np.array(velocity),
        acceleration=np.array(acceleration),
        heading=heading,
        speed=speed,
        turn_rate=turn,
        turn_acceleration=turn_rate,
        vertical_rate=rise,
    )


def displaced_parts(
    frame: Sequence[float],
    drawn_heading: float,
    horizontal: tuple[float, float, float],
    vertical: tuple[float, float, float],
    *,
    speed: float,
    time: float,
    arc_length: float,
    straight: bool = False,
) -> tuple[ReferenceParts, float]:
    """The reference at one point of the drawing displaced by a N + b U, in plain floats, and ds/du there.

    Args:
        frame: the drawing's moving frame at u, flat (:data:`FRAME_SIZE` floats; the
            vectors of :func:`~wmm.paths.deviation.drawing_frame` in its order).
        drawn_heading: the drawing's heading at u [rad] (the displaced heading is unwrapped near it).
        horizontal: a, da/du, d2a/du2 at u [m, -, 1/m].
        vertical: b, db/du, d2b/du2 at u [m, -, 1/m].
        speed: welding speed along the displaced seam [m/s].
        time: the reference's time [s].
        arc_length: the reference's arc length [m].
        straight: whether the frame's derivatives are all zero (a straight drawing):
            then their terms, zeros, are left out (the same result, faster).

    Returns:
        The reference's fields (:data:`ReferenceParts`; :func:`reference_from_parts`
        makes the :class:`~wmm.paths.SeamReference`) and q = |dp/du| [-].
    """
    (px, py, pz, tx, ty, tz, t1x, t1y, t1z, t2x, t2y, t2z,
     nx, ny, nz, n1x, n1y, n1z, n2x, n2y, n2z, n3x, n3y, n3z,
     ux, uy, uz, u1x, u1y, u1z, u2x, u2y, u2z, u3x, u3y, u3z) = frame  # fmt: skip
    a0, a1, a2 = horizontal
    b0, b1, b2 = vertical
    # p and its derivatives by u (Leibniz), horizontal then vertical, as deviation.displace adds them
    p = (px + a0 * nx + b0 * ux, py + a0 * ny + b0 * uy, pz + a0 * nz + b0 * uz)
    if straight:
        d1x, d1y, d1z = tx + a1 * nx + b1 * ux, ty + a1 * ny + b1 * uy, tz + a1 * nz + b1 * uz
        d2x, d2y, d2z = a2 * nx + b2 * ux, a2 * ny + b2 * uy, a2 * nz + b2 * uz
        d3x = d3y = d3z = 0.0
    else:
        d1x = tx + a1 * nx + a0 * n1x + b1 * ux + b0 * u1x
        d1y = ty + a1 * ny + a0 * n1y + b1 * uy + b0 * u1y
        d1z = tz + a1 * nz + a0 * n1z + b1 * uz + b0 * u1z
        c1, c2 = 2.0 * a1, 2.0 * b1
        d2x = t1x + a2 * nx + c1 * n1x + a0 * n2x + b2 * ux + c2 * u1x + b0 * u2x
        d2y = t1y + a2 * ny + c1 * n1y + a0 * n2y + b2 * uy + c2 * u1y + b0 * u2y
        d2z = t1z + a2 * nz + c1 * n1z + a0 * n2z + b2 * uz + c2 * u1z + b0 * u2z
        e2, e1, f2, f1 = 3.0 * a2, 3.0 * a1, 3.0 * b2, 3.0 * b1
        d3x = t2x + e2 * n1x + e1 * n2x + a0 * n3x + f2 * u1x + f1 * u2x + b0 * u3x
        d3y = t2y + e2 * n1y + e1 * n2y + a0 * n3y + f2 * u1y + f1 * u2y + b0 * u3y
        d3z = t2z + e2 * n1z + e1 * n2z + a0 * n3z + f2 * u1z + f1 * u2z + b0 * u3z
    # by the displaced seam's own arc length s (frames.arc_length_geometry)
    q = math.sqrt(d1x * d1x + d1y * d1y + d1z * d1z)
    inv = 1.0 / q
    gx, gy, gz = inv * d1x, inv * d1y, inv * d1z  # the unit tangent
    q_u = gx * d2x + gy * d2y + gz * d2z
    bx, by, bz = d2x - q_u * gx, d2y - q_u * gy, d2z - q_u * gz
    hx, hy, hz = inv * bx, inv * by, inv * bz  # dT/du
    q_uu = hx * d2x + hy * d2y + hz * d2z + (gx * d3x + gy * d3y + gz * d3z)
    rx, ry, rz = inv * hx, inv * hy, inv * hz  # d2p/ds2
    inv3 = inv * inv * inv
    k1, k2, k3 = -q_u * inv3, -q_uu * inv3, -2.0 * q_u * inv3 * inv
    sx = inv3 * d3x + k1 * hx + k2 * gx + k3 * bx  # d3p/ds3
    sy = inv3 * d3y + k1 * hy + k2 * gy + k3 * by
    # the heading near the drawing's, and its rates (frames.heading_rates)
    step = math.atan2(gy, gx) - drawn_heading
    heading = drawn_heading + (step + math.pi) % (2.0 * math.pi) - math.pi
    h2 = gx * gx + gy * gy
    cross_z = gx * ry - gy * rx
    cross_rate = gx * sy - gy * sx
    h2_rate = 2.0 * (gx * rx + gy * ry)
    heading_rate, heading_rate2 = cross_z / h2, cross_rate / h2 - cross_z * h2_rate / (h2 * h2)
    v = speed
    vv = v * v
    parts = (time, arc_length, p, (v * gx, v * gy, v * gz), (vv * rx, vv * ry, vv * rz), heading,
             v * math.hypot(gx, gy), v * heading_rate, vv * heading_rate2, v * gz)  # fmt: skip
    return parts, q
