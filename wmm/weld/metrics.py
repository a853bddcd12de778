"""Weld metrics at every sample, from the torch tip's pose and the true seam, vectorised.

The geometry (MODEL.md section 2): the seam lies on a vertical wall beside the path,
on the torch's side; the torch's z axis (the ``torch_tip`` frame's) points along the
torch towards the tip, in the plane normal to the seam, 45 deg between straight
down and the wall. At a seam point with unit tangent t the seam frame is

- ``w``: horizontal, perpendicular to t, pointing from the wall towards the robot
  (the wall's normal; to the left of the travel with the torch on the right);
- ``u``: the vertical projected into the plane normal to t (straight up on a level seam).

With the torch axis a (unit) and a_n its projection into the normal plane,
normalised, the metrics are (AWS A3.0 for the angles):

- ``seam_s`` [m]: the arc length of the seam point closest to the tip (followed
  continuously along the run, :func:`seam_frame`);
- ``ctwd_error`` [m]: -(d . a_n), d the tip's offset from the seam point in the
  normal plane: positive when the contact tip is farther from the work than the
  procedure's CTWD (the torch pulled back along its axis);
- ``lateral_error`` [m]: d . l - weave, l = (a_n . u) w - (a_n . w) u, the direction
  in the normal plane perpendicular to the torch (a_n turned by +90 deg from "down"
  towards "the wall"): positive up and towards the wall for the 45 deg torch,
  towards the wall for a torch pointing straight down;
- ``work_angle`` [rad]: the angle, less than 90 deg, between the wall's normal and
  the plane of the torch axis and the seam: asin(|w . (t x a)| / |t x a|); 90 deg
  minus the torch tilt from straight down (45 deg for the thesis's torch);
- ``travel_angle`` [rad]: the angle between the torch axis and the plane normal to
  the seam, -asin(a . t): positive for a drag angle (the tip pointing back along
  the finished weld), negative for push;
- ``travel_speed`` [m/s]: d(seam_s)/dt = (v_tip . t) / (1 - d . t'), t' the seam's
  curvature vector, from the tip's world velocity v_tip;
- ``heat_input`` [J/m]: arc_efficiency * voltage * current over the travel speed's
  moving mean over the procedure's ``heat_input_window`` (truncated at the start);
  infinite where that mean is not positive.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError
from wmm.paths.seam import Seam, SeamGeometry

FloatArray = npt.NDArray[np.float64]
#: The metric columns, with their units, in the order of ``timeseries.csv``.
WELD_COLUMNS: Mapping[str, str] = MappingProxyType(
    {
        "seam_s": "m",
        "ctwd_error": "m",
        "lateral_error": "m",
        "work_angle": "rad",
        "travel_angle": "rad",
        "travel_speed": "m/s",
        "heat_input": "J/m",
    }
)


class SeamFrame(NamedTuple):
    """The seam at the tip's closest points, (n,) or (n, 3) arrays.

    Attributes:
        s: arc length [m].
        point: the centreline point [m].
        tangent: unit tangent t [-].
        tangent_rate: dt/ds, the curvature vector [1/m].
        wall_normal: w, horizontal, from the wall towards the robot [-].
        up: u, the vertical in the plane normal to t [-].
    """

    s: FloatArray
    point: FloatArray
    tangent: FloatArray
    tangent_rate: FloatArray
    wall_normal: FloatArray
    up: FloatArray


def seam_frame(seam: Seam, tips: npt.ArrayLike, *, torch_side: str, start: float = 0.0) -> SeamFrame:
    """The seam frame at the points of ``seam`` closest to the torch tips (n, 3) [m].

    The closest point is followed along the run (:meth:`~wmm.paths.Seam.closest`
    from the previous sample's arc length, the first from ``start``): a closed form on
    straight seams and arcs, else Newton steps on (c(s) - p) . t(s) = 0 clipped to the
    seam's ends, with the seam's global :meth:`~wmm.paths.Seam.project` where a step
    cannot be taken (a tip beyond the centre of curvature). So a seam that comes back
    near itself (the laps of an endless arc) keeps counting arc length, and a tip
    behind the seam's start projects on its start.

    Args:
        seam: the true seam.
        tips: torch tip positions (n, 3) [m], in time order.
        torch_side: ``"right"`` or ``"left"`` of the path: the wall's side.
        start: the arc length [m] the first tip is looked for from.
    """
    points = np.asarray(tips, dtype=float).reshape(-1, 3)
    s = np.empty(points.shape[0])
    previous = float(start)
    for k, point in enumerate(points.tolist()):
        previous = s[k] = seam.closest(point, previous).s
    return frame_at(seam, s, torch_side=torch_side)


def frame_at(seam: Seam, s: npt.ArrayLike, *, torch_side: str) -> SeamFrame:
    """The seam frame at arc lengths s (n,) [m] (see :class:`SeamFrame`)."""
    if torch_side not in ("right", "left"):
        raise ParameterError("torch_side", torch_side, "'right' or 'left'")
    s = np.asarray(s, dtype=float).reshape(-1)
    geometry: SeamGeometry = seam._geometry(np.clip(s, 0.0, seam.length))
    t = geometry.tangent
    left = np.stack((-t[:, 1], t[:, 0], np.zeros(t.shape[0])), axis=1)
    left /= np.linalg.norm(left, axis=1, keepdims=True)
    wall_normal = left if torch_side == "right" else -left
    up = np.zeros_like(t)
    up[:, 2] = 1.0
    up -= t[:, 2:3] * t
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    return SeamFrame(s, geometry.position, t, geometry.tangent_rate, wall_normal, up)


def nominal_axis(frame: SeamFrame, work_angle: float, travel_angle: float) -> FloatArray:
    """The torch axis a procedure asks for (n, 3) [-]: its work and travel angles [rad] in ``frame``.

    In the normal plane the axis points towards the wall and down, at ``work_angle``
    from the wall's normal (-cos w - sin u); the travel angle then tips it back along
    the seam (drag, positive) or forward (push).
    """
    in_plane = -math.cos(work_angle) * frame.wall_normal - math.sin(work_angle) * frame.up
    return math.cos(travel_angle) * in_plane - math.sin(travel_angle) * frame.tangent


def lateral_direction(frame: SeamFrame, axis: npt.ArrayLike) -> FloatArray:
    """l, the direction across the seam perpendicular to the torch ``axis`` (n, 3) [-] (module docstring)."""
    a_n = _normal_part(frame, axis)
    a_w = np.einsum("ij,ij->i", a_n, frame.wall_normal)[:, None]
    a_u = np.einsum("ij,ij->i", a_n, frame.up)[:, None]
    return a_u * frame.wall_normal - a_w * frame.up


class Pose(NamedTuple):
    """The torch's pose relative to the seam, (n,) arrays.

    Attributes:
        ctwd_error: along the torch axis, + farther than nominal [m].
        lateral: the tip's position across the seam along l, about the centreline [m].
        work_angle: [rad].
        travel_angle: + drag [rad].
    """

    ctwd_error: FloatArray
    lateral: FloatArray
    work_angle: FloatArray
    travel_angle: FloatArray


def torch_pose(frame: SeamFrame, tips: npt.ArrayLike, axes: npt.ArrayLike) -> Pose:
    """The torch's CTWD error, lateral position and angles from tips (n, 3) [m] and unit axes (n, 3).

    The offset of the tip from the seam point is taken in the plane normal to the seam
    (its part along the seam, non-zero only beyond the seam's ends, is left out).
    """
    p = np.asarray(tips, dtype=float).reshape(-1, 3)
    a = np.asarray(axes, dtype=float).reshape(-1, 3)
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    t = frame.tangent
    offset = _normal_part(frame, p - frame.point, normalise=False)
    a_n = _normal_part(frame, a)
    side = lateral_direction(frame, a)
    normal = np.cross(t, a)
    sine_work = np.abs(np.einsum("ij,ij->i", normal, frame.wall_normal)) / np.linalg.norm(normal, axis=1)
    return Pose(
        ctwd_error=-np.einsum("ij,ij->i", offset, a_n),
        lateral=np.einsum("ij,ij->i", offset, side),
        work_angle=np.arcsin(np.clip(sine_work, 0.0, 1.0)),
        travel_angle=-np.arcsin(np.clip(np.einsum("ij,ij->i", a, t), -1.0, 1.0)),
    )


def travel_speed(frame: SeamFrame, tips: npt.ArrayLike, tip_velocities: npt.ArrayLike) -> FloatArray:
    """d(seam_s)/dt [m/s] of tips (n, 3) [m] moving at world velocities (n, 3) [m/s].

    Differentiating (p - c(s)) . t(s) = 0: ds/dt = (v . t) / (1 - (p - c) . dt/ds).
    """
    p = np.asarray(tips, dtype=float).reshape(-1, 3)
    v = np.asarray(tip_velocities, dtype=float).reshape(-1, 3)
    along = np.einsum("ij,ij->i", v, frame.tangent)
    return along / (1.0 - np.einsum("ij,ij->i", p - frame.point, frame.tangent_rate))


def moving_mean(time: npt.ArrayLike, values: npt.ArrayLike, window: float) -> FloatArray:
    """The mean of ``values`` over the last ``window`` [s] at each sample time (trapezoid rule).

    Over the first ``window`` the mean runs from the first sample; at the first sample
    it is the value itself.
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(values, dtype=float)
    if t.size == 0:
        return y.copy()
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))))
    start = np.maximum(t - window, t[0])
    span = t - start
    mean = (integral - np.interp(start, t, integral)) / np.where(span > 0.0, span, 1.0)
    return np.where(span > 0.0, mean, y)


def heat_input(time: npt.ArrayLike, speed: npt.ArrayLike, *, power: float, window: float) -> FloatArray:
    """Heat input [J/m]: ``power`` (arc_efficiency * voltage * current) [W] over the windowed mean speed.

    Args:
        time: sample times [s].
        speed: the travel speed at each sample [m/s] (:func:`travel_speed`).
        power: the arc's thermal power into the work [W].
        window: the moving window of the travel speed [s].

    Returns:
        The heat input at each sample, ``inf`` where the mean speed is not positive.
    """
    mean = moving_mean(time, speed, window)
    with np.errstate(divide="ignore"):
        return np.where(mean > 0.0, power / np.where(mean > 0.0, mean, 1.0), math.inf)


def _normal_part(frame: SeamFrame, vectors: npt.ArrayLike, *, normalise: bool = True) -> FloatArray:
    """The part of vectors (n, 3) in the plane normal to the seam, unit length if ``normalise``."""
    x = np.asarray(vectors, dtype=float).reshape(-1, 3)
    part = x - np.einsum("ij,ij->i", x, frame.tangent)[:, None] * frame.tangent
    if normalise:
        part = part / np.linalg.norm(part, axis=1, keepdims=True)
    return part


def sample_metrics(
    tip: tuple[float, float, float],
    axis: tuple[float, float, float],
    velocity: tuple[float, float, float] | None,
    point: tuple[float, float, float],
    tangent: tuple[float, float, float],
    tangent_rate: tuple[float, float, float],
    *,
    torch_side: str,
) -> tuple[float, float, float, float, float]:
    """One sample's metrics in plain floats (the stage's hot path; :func:`torch_pose` vectorised).

    Args:
        tip: the torch tip [m].
        axis: the torch axis, unit [-].
        velocity: the tip's world velocity [m/s], or None (the travel speed is then nan).
        point: the seam's closest point [m].
        tangent: its unit tangent [-].
        tangent_rate: its curvature vector dt/ds [1/m].
        torch_side: ``"right"`` or ``"left"``.

    Returns:
        (ctwd_error [m], lateral position across the seam [m], work_angle [rad],
        travel_angle [rad], travel_speed [m/s]).
    """
    tx, ty, tz = tangent
    h = math.hypot(tx, ty)
    sign = 1.0 if torch_side == "right" else -1.0
    wx, wy = -sign * ty / h, sign * tx / h  # the wall's normal, horizontal
    un = math.sqrt(max(1.0 - tz * tz, 0.0))
    ux, uy, uz = -tz * tx / un, -tz * ty / un, (1.0 - tz * tz) / un
    dx, dy, dz = tip[0] - point[0], tip[1] - point[1], tip[2] - point[2]
    along = dx * tx + dy * ty + dz * tz
    dx, dy, dz = dx - along * tx, dy - along * ty, dz - along * tz
    ax, ay, az = axis
    a_t = ax * tx + ay * ty + az * tz
    nx, ny, nz = ax - a_t * tx, ay - a_t * ty, az - a_t * tz
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    nx, ny, nz = nx / norm, ny / norm, nz / norm
    a_w = nx * wx + ny * wy
    a_u = nx * ux + ny * uy + nz * uz
    lx, ly, lz = a_u * wx - a_w * ux, a_u * wy - a_w * uy, -a_w * uz
    cx, cy, cz = ty * az - tz * ay, tz * ax - tx * az, tx * ay - ty * ax  # t x a
    work = math.asin(min(abs(cx * wx + cy * wy) / math.sqrt(cx * cx + cy * cy + cz * cz), 1.0))
    speed = math.nan
    if velocity is not None:
        d_rate = (tip[0] - point[0]) * tangent_rate[0] + (tip[1] - point[1]) * tangent_rate[1]
        d_rate += (tip[2] - point[2]) * tangent_rate[2]
        speed = (velocity[0] * tx + velocity[1] * ty + velocity[2] * tz) / (1.0 - d_rate)
    return (
        -(dx * nx + dy * ny + dz * nz),
        dx * lx + dy * ly + dz * lz,
        work,
        -math.asin(max(-1.0, min(1.0, a_t))),
        speed,
    )
