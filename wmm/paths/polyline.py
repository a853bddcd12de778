"""Straight legs joined by circular fillets, in closed form: :class:`PolylineSeam`."""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths._checks import as_point, as_points, horizontal_fraction_ok, turn_sign
from wmm.paths.closest import SeamPoint, Vec3
from wmm.paths.seam import FloatArray, Seam, SeamGeometry, heading_near

_STRAIGHT = 1e-12  # [rad] below this turn a vertex needs no fillet


@dataclass(frozen=True, eq=False)
class PolylineSeam(Seam):
    """The polyline through ``points`` with each inner corner rounded by a circular arc.

    Every fillet is tangent to both legs at a vertex, with radius ``corner_radius``,
    in the plane of the two legs: the seam is exact lines and arcs, C1 (tangent
    continuous) everywhere, with its curvature jumping from 0 to 1/corner_radius at
    the joins. The seam starts at the first point and ends at the last; it cuts each
    corner, so it misses the inner points by corner_radius (1/cos(b/2) - 1) for a turn b.

    Attributes:
        points: the polyline's vertices, in order, shape (N, 3) [m].
        speed: welding speed along the seam [m/s].
        corner_radius: radius of every fillet [m].
    """

    points: FloatArray
    speed: float
    corner_radius: float
    _is_arc: npt.NDArray[np.bool_] = field(init=False, repr=False)  # (p,) kind of each piece
    _origin: FloatArray = field(init=False, repr=False)  # (p, 3) line start or arc centre [m]
    _axis_u: FloatArray = field(init=False, repr=False)  # (p, 3) arc: centre to arc start
    _axis_v: FloatArray = field(init=False, repr=False)  # (p, 3) tangent at the piece start
    _starts: FloatArray = field(init=False, repr=False)  # (p + 1,) arc length [m]
    _headings: FloatArray = field(init=False, repr=False)  # (p,) unwrapped start heading [rad]
    _piece_floats: tuple[list[float], list[bool], list[tuple[Vec3, Vec3, Vec3]]] = field(
        init=False, repr=False
    )  # _starts, _is_arc and (origin, axis_u, axis_v) in floats, for _point

    def __init__(self, points: npt.ArrayLike, speed: float, *, corner_radius: float) -> None:
        """Check the polyline and build its pieces (lines and arcs)."""
        vertices = as_points("points", points)
        radius = check_positive("corner_radius", corner_radius)
        object.__setattr__(self, "points", vertices)
        object.__setattr__(self, "speed", check_positive("speed", speed))
        object.__setattr__(self, "corner_radius", radius)
        legs = np.diff(vertices, axis=0)
        leg_lengths = np.linalg.norm(legs, axis=1)
        directions = legs / leg_lengths[:, None]
        for i, direction in enumerate(directions):
            if not horizontal_fraction_ok(direction):
                raise ParameterError(
                    f"points[{i + 1}]", vertices[i + 1].tolist(), "a leg that is not vertical"
                )
        cosines = np.clip(np.sum(directions[:-1] * directions[1:], axis=1), -1.0, 1.0)
        sines = np.linalg.norm(np.cross(directions[:-1], directions[1:]), axis=1)
        turns = np.arctan2(sines, cosines)  # turn at each inner vertex, in [0, pi]
        reversal = np.flatnonzero(turns > math.pi - 1e-9)
        if reversal.size:
            i = int(reversal[0]) + 1
            raise ParameterError(
                f"points[{i}]",
                vertices[i].tolist(),
                "a corner sharper than a reversal (the legs doubling back cannot be filleted)",
            )
        cut = np.concatenate([[0.0], np.tan(0.5 * turns), [0.0]])  # tangent length / radius
        room = leg_lengths / np.maximum(cut[:-1] + cut[1:], 1e-300)
        if radius > room.min() * (1.0 + 1e-12):
            i = int(np.argmin(room))
            expected = f"at most {room.min():.9g} m, so that the fillets fit on leg {i}"
            raise ParameterError("corner_radius", radius, expected)
        self._build(vertices, directions, leg_lengths, turns, radius * cut)

    def _build(
        self,
        vertices: FloatArray,
        directions: FloatArray,
        leg_lengths: FloatArray,
        turns: FloatArray,
        cuts: FloatArray,
    ) -> None:
        """Tabulate the pieces: start arc length, kind, origin, axes, radius, heading."""
        radius = self.corner_radius
        pieces: list[tuple[bool, FloatArray, FloatArray, FloatArray, float]] = []
        for i, direction in enumerate(directions):
            line_length = leg_lengths[i] - cuts[i] - cuts[i + 1]
            if line_length > 1e-15:
                origin = vertices[i] + cuts[i] * direction
                pieces.append((False, origin, direction, direction, float(line_length)))
            if i + 1 < directions.shape[0] and turns[i] > _STRAIGHT:
                inward = directions[i + 1] - (directions[i + 1] @ direction) * direction
                inward /= np.linalg.norm(inward)
                centre = vertices[i + 1] - cuts[i + 1] * direction + radius * inward
                pieces.append((True, centre, -inward, direction, float(radius * turns[i])))
        is_arc = np.array([piece[0] for piece in pieces])
        origin, axis_u, axis_v = (np.array([piece[k] for piece in pieces]) for k in (1, 2, 3))
        starts = np.concatenate([[0.0], np.cumsum([piece[4] for piece in pieces])])
        samples = np.linspace(0.0, 1.0, 65)[:, None, None] * (np.diff(starts) / radius)[:, None]
        arc_tangents = -np.sin(samples) * axis_u + np.cos(samples) * axis_v
        if not horizontal_fraction_ok(arc_tangents[:, is_arc]):
            raise ParameterError(
                "points",
                vertices.tolist(),
                "corners whose fillets are never vertical (the heading is undefined there)",
            )
        headings = [math.atan2(axis_v[0, 1], axis_v[0, 0])]
        for k in range(1, len(pieces)):  # unwrap: each piece turns by less than pi
            headings.append(float(heading_near(np.array([headings[-1]]), axis_v[k : k + 1])[0]))
        object.__setattr__(self, "_is_arc", is_arc)
        object.__setattr__(self, "_origin", origin)
        object.__setattr__(self, "_axis_u", axis_u)
        object.__setattr__(self, "_axis_v", axis_v)
        object.__setattr__(self, "_starts", starts)
        object.__setattr__(self, "_headings", np.array(headings))
        floats = [
            (tuple(o), tuple(u), tuple(v))
            for o, u, v in zip(origin.tolist(), axis_u.tolist(), axis_v.tolist(), strict=True)
        ]
        object.__setattr__(self, "_piece_floats", (starts.tolist(), is_arc.tolist(), floats))

    @property
    def length(self) -> float:
        """Total arc length [m]: the legs less what the fillets cut, plus the fillets."""
        return float(self._starts[-1])

    def _geometry(self, s: FloatArray) -> SeamGeometry:
        last = self._is_arc.size - 1
        piece = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, last)
        ds = (s - self._starts[piece])[:, None]
        origin, u, v = self._origin[piece], self._axis_u[piece], self._axis_v[piece]
        radius = self.corner_radius
        arc = self._is_arc[piece][:, None]
        angle = np.where(arc, ds / radius, 0.0)
        cos_a, sin_a = np.cos(angle), np.sin(angle)
        tangent = np.where(arc, -sin_a * u + cos_a * v, v)
        inward = -(cos_a * u + sin_a * v)
        position = np.where(arc, origin - radius * inward, origin + ds * v)
        tangent_rate = np.where(arc, inward / radius, 0.0)
        tangent_rate2 = np.where(arc, -tangent / radius**2, 0.0)
        heading = heading_near(self._headings[piece], tangent)
        return SeamGeometry(position, tangent, tangent_rate, tangent_rate2, heading)

    def _point(self, s: float) -> SeamPoint:
        """:meth:`_geometry` at one arc length in floats (the generic closest-point search's)."""
        starts, is_arc, floats = self._piece_floats
        piece = min(max(bisect_right(starts, s) - 1, 0), len(is_arc) - 1)
        ds = s - starts[piece]
        (ox, oy, oz), (ux, uy, uz), (vx, vy, vz) = floats[piece]
        if not is_arc[piece]:
            return SeamPoint(s, (ox + ds * vx, oy + ds * vy, oz + ds * vz), (vx, vy, vz), (0.0, 0.0, 0.0))
        radius = self.corner_radius
        angle = ds / radius
        c, n = math.cos(angle), math.sin(angle)
        ix, iy, iz = -(c * ux + n * vx), -(c * uy + n * vy), -(c * uz + n * vz)  # towards the centre
        return SeamPoint(
            s,
            (ox - radius * ix, oy - radius * iy, oz - radius * iz),
            (-n * ux + c * vx, -n * uy + c * vy, -n * uz + c * vz),
            (ix / radius, iy / radius, iz / radius),
        )

    def _project_guesses(self) -> FloatArray:
        per_piece = [np.linspace(a, b, 33) for a, b in zip(self._starts[:-1], self._starts[1:], strict=True)]
        return np.unique(np.concatenate(per_piece))


def corner_seam(
    start: npt.ArrayLike,
    heading: float,
    legs: Sequence[float],
    corner_radius: float,
    speed: float,
    *,
    turn: str = "left",
    angle: float = 0.5 * math.pi,
) -> PolylineSeam:
    """A level seam of straight legs, turning by ``angle`` between legs, with fillets.

    For example ``corner_seam([0, 0, 0.1], 0.0, [0.5, 0.5], 0.02, 0.1)`` is a 90 deg
    left corner with a 20 mm radius between two 0.5 m legs.

    Args:
        start: first point of the seam (3,) [m].
        heading: direction of the first leg, from +x towards +y [rad].
        legs: lengths of the legs, vertex to vertex (the fillets cut the corners) [m].
        corner_radius: radius of every fillet [m].
        speed: welding speed along the seam [m/s].
        turn: ``"left"`` (counter-clockwise from above) or ``"right"`` at every corner.
        angle: angle turned at every corner, in (0, pi) [rad].

    Returns:
        The :class:`PolylineSeam` through the corners.
    """
    origin = as_point("start", start)
    sign = turn_sign("turn", turn)
    angle = check_finite("angle", angle)
    if not 0.0 < angle < math.pi:
        raise ParameterError("angle", angle, "a turn in (0, pi) [rad] at every corner")
    heading = check_finite("heading", heading)
    try:
        lengths = np.array(legs, dtype=float)
    except (TypeError, ValueError):
        lengths = np.empty((0, 0))
    if lengths.ndim != 1 or lengths.size == 0:
        raise ParameterError("legs", legs, "a non-empty sequence of leg lengths [m]")
    vertices = [origin]
    for i, leg in enumerate(lengths):
        length = check_positive(f"legs[{i}]", leg)
        direction = heading + sign * angle * i
        vertices.append(vertices[-1] + length * np.array([math.cos(direction), math.sin(direction), 0.0]))
    return PolylineSeam(np.array(vertices), speed, corner_radius=corner_radius)
