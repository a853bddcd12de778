"""The seam as it is, not as it was drawn: :class:`DeviatedSeam`.

A real seam departs from its drawing by the parts' fit-up and their distortion
(millimetres over a metre). :class:`DeviatedSeam` is the drawing (any
:class:`~wmm.paths.Seam`, the *nominal* seam) displaced by two deviation profiles of
the drawing's arc length u [m]::

    p(u) = P(u) + a(u) N(u) + b(u) U(u)

with P the drawing's point, T its unit tangent, N the horizontal normal to the left of
T (N = z x T / |z x T|) and U = T x N the normal in the vertical plane through T (z on a
level seam). ``a`` is the horizontal deviation across the seam (positive to the left of
the direction of travel), ``b`` the vertical one (positive up). Both are terrain profiles
(:class:`~wmm.terrain.TerrainProfile`, so any spec of :func:`parse_seam_deviation`),
each with its first three derivatives, so the deviated seam has the exact tangent,
curvature and its rate that its :class:`~wmm.paths.SeamReference` needs.

The deviated seam is itself a :class:`~wmm.paths.Seam` welded at the drawing's speed
by its **own** arc length s (it is longer than the drawing: by 0.25 mm per metre for a
5 mm / 1 m sine). s(u) is a composite 8-point Gauss-Legendre quadrature on 1 mm cells,
inverted by Newton steps with Simpson's rule inside a cell. The drawing's third
tangent derivative (needed for d3p/ds3) is a central difference of its second.

Gaps and tack welds (:mod:`wmm.paths.features`) do not move the seam; they change what
a sensor sees of it, and the seam carries them for the sensors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_positive
from wmm.paths.closest import SeamPoints
from wmm.paths.deviation_closest import deviated_closest_all
from wmm.paths.features import Gap, TackWeld, check_features
from wmm.paths.frames import (
    Vec,
    arc_length_geometry,
    combine,
    components,
    cross,
    heading_rates,
    stacked,
    unit_derivatives,
)
from wmm.paths.reference import SeamReference
from wmm.paths.seam import FloatArray, Seam, SeamGeometry, heading_near
from wmm.terrain.profile import TerrainProfile

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)
CELL = 1e-3  # width of the arc-length table's cells [m of drawing]
_DIFFERENCE_STEP = 1e-4  # central difference of the drawing's tangent_rate2 [m]
_MAX_CELLS = 1_000_000  # 1 km of drawing


@dataclass(frozen=True, eq=False)
class DeviatedSeam(Seam):
    """The drawing ``nominal`` displaced by ``horizontal`` and ``vertical`` deviations.

    Attributes:
        nominal: the drawing, the seam the controller plans with.
        horizontal: deviation a(u) across the seam, to the left of the travel [m], or None.
        vertical: deviation b(u) up, along U = T x N [m], or None.
        gaps: stretches where the seam has no visible groove (a sensor sees nothing).
        tacks: tack welds: the groove filled by a bead over a short stretch.
        extent: how much of the drawing is deviated, [0, extent] of its arc length [m];
            the drawing's length by default (required for a drawing without end).
        speed: welding speed along the deviated seam [m/s], the drawing's.
    """

    nominal: Seam
    horizontal: TerrainProfile | None = None
    vertical: TerrainProfile | None = None
    gaps: tuple[Gap, ...] = ()
    tacks: tuple[TackWeld, ...] = ()
    extent: float = math.inf
    speed: float = field(init=False)
    _table_u: FloatArray = field(init=False, repr=False)  # cell boundaries (c + 1,) [m of drawing]
    _table_s: FloatArray = field(init=False, repr=False)  # arc length at them (c + 1,) [m]

    def __init__(
        self,
        nominal: Seam,
        *,
        horizontal: TerrainProfile | None = None,
        vertical: TerrainProfile | None = None,
        gaps: tuple[Gap, ...] | list[Gap] = (),
        tacks: tuple[TackWeld, ...] | list[TackWeld] = (),
        extent: float | None = None,
    ) -> None:
        """Check the parts and tabulate the deviated seam's arc length."""
        if not isinstance(nominal, Seam):
            raise ParameterError("nominal", nominal, "a Seam (the drawing)")
        for name, profile in (("horizontal", horizontal), ("vertical", vertical)):
            if profile is not None and not isinstance(profile, TerrainProfile):
                raise ParameterError(name, profile, "a TerrainProfile of the drawing's arc length, or None")
        if extent is None:
            if nominal.length == math.inf:
                raise ParameterError("extent", None, "a length [m] of the drawing to deviate (it has no end)")
            extent = nominal.length
        extent = check_positive("extent", extent)
        if extent > nominal.length * (1.0 + 1e-12):
            raise ParameterError("extent", extent, f"at most the drawing's length {nominal.length:.9g} m")
        if extent / CELL > _MAX_CELLS:
            raise ParameterError("extent", extent, f"at most {_MAX_CELLS * CELL:g} m")
        gaps_checked, tacks_checked = check_features(gaps, tacks)
        for name, value in (("nominal", nominal), ("horizontal", horizontal), ("vertical", vertical),
                            ("gaps", gaps_checked), ("tacks", tacks_checked),
                            ("extent", min(extent, nominal.length)), ("speed", nominal.speed)):  # fmt: skip
            object.__setattr__(self, name, value)
        self._tabulate()

    @property
    def length(self) -> float:
        """3D arc length of the deviated seam over the drawing's [0, extent] [m]."""
        return float(self._table_s[-1])

    def _tabulate(self) -> None:
        cells = max(1, math.ceil(self.extent / CELL))
        bounds = np.linspace(0.0, self.extent, cells + 1)
        width = np.diff(bounds)
        nodes = bounds[:-1, None] + 0.5 * width[:, None] * (1.0 + _NODES)
        q = self._speed_ratio(nodes.reshape(-1)).reshape(nodes.shape)
        lengths = 0.5 * width * (q @ _WEIGHTS)
        object.__setattr__(self, "_table_u", bounds)
        object.__setattr__(self, "_table_s", np.concatenate([[0.0], np.cumsum(lengths)]))

    def _speed_ratio(self, u: FloatArray) -> FloatArray:
        """ds/du = |dp/du| [-] at drawing arc lengths u (n,)."""
        return np.linalg.norm(self.curve(u)[1], axis=1)

    def drawing_arc_length(self, s: float | npt.ArrayLike) -> FloatArray:
        """The drawing's arc length(s) u [m] at the deviated seam's arc length(s) s [m]."""
        flat, shape = self._arc_lengths(s)
        return self._drawing(flat).reshape(shape)

    def arc_length_at(self, u: float | npt.ArrayLike) -> FloatArray:
        """The deviated seam's arc length(s) s [m] at the drawing's arc length(s) u [m]."""
        values = np.asarray(u, dtype=float)
        flat = values.reshape(-1)
        if not np.all(np.isfinite(flat)) or np.any((flat < 0.0) | (flat > self.extent * (1.0 + 1e-12))):
            bad = flat[~np.isfinite(flat) | (flat < 0.0) | (flat > self.extent)][0]
            raise ParameterError("u", float(bad), f"a drawing arc length in [0, {self.extent:.9g}] m")
        flat = np.minimum(flat, self.extent)
        cell = np.clip(np.searchsorted(self._table_u, flat, side="right") - 1, 0, self._table_u.size - 2)
        start = self._table_u[cell]
        return (self._table_s[cell] + self._simpson(start, flat)).reshape(values.shape)

    def _simpson(self, start: FloatArray, u: FloatArray) -> FloatArray:
        """Arc length [m] from ``start`` to u inside one cell, by Simpson's rule."""
        mid = 0.5 * (start + u)
        q = self._speed_ratio(np.concatenate([start, mid, u])).reshape(3, -1)
        return (u - start) / 6.0 * (q[0] + 4.0 * q[1] + q[2])

    def _drawing(self, s: FloatArray) -> FloatArray:
        """Drawing arc lengths u (n,) at checked arc lengths s (n,) [m]."""
        table_s, table_u = self._table_s, self._table_u
        cell = np.clip(np.searchsorted(table_s, s, side="right") - 1, 0, table_s.size - 2)
        start = table_u[cell]
        span = table_s[cell + 1] - table_s[cell]
        u = start + (table_u[cell + 1] - start) * (s - table_s[cell]) / span
        for _ in range(2):  # Newton on s(u) - s = 0, ds/du = q
            residual = table_s[cell] + self._simpson(start, u) - s
            u = np.clip(u - residual / self._speed_ratio(u), table_u[cell], table_u[cell + 1])
        return u

    def curve(self, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """p(u) [m] and its first three derivatives by the drawing's arc length, each (n, 3).

        Args:
            u: drawing arc lengths (n,) in [0, extent] [m], not checked.
        """
        return self._curve(self.nominal._geometry(u), u)

    def _curve(self, g: SeamGeometry, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """:meth:`curve` from the drawing's geometry ``g`` at u."""
        a = None if self.horizontal is None else _derivatives(self.horizontal, u)
        b = None if self.vertical is None else _derivatives(self.vertical, u)
        return displaced_curve(g, self._tangent_rate3(u), a, b)

    def _tangent_rate3(self, u: FloatArray) -> FloatArray:
        """d3T/du3 of the drawing [1/m^3]: central difference of its tangent_rate2."""
        return tangent_rate3(self.nominal, u)

    def _geometry(self, s: FloatArray) -> SeamGeometry:
        u = self._drawing(s)
        g = self.nominal._geometry(u)
        p, p1, p2, p3 = self._curve(g, u)
        t, t1, t2, _ = arc_length_geometry(components(p1), components(p2), components(p3))
        tangent = stacked(t)
        return SeamGeometry(p, tangent, stacked(t1), stacked(t2), heading_near(g.heading, tangent))

    def deviation_at(self, u: float | npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The horizontal and vertical deviations a(u), b(u) [m] at drawing arc lengths u [m]."""
        values = np.asarray(u, dtype=float)
        zero = np.zeros(values.shape)
        a = zero if self.horizontal is None else np.asarray(self.horizontal.height(values))
        b = zero if self.vertical is None else np.asarray(self.vertical.height(values))
        return a, b

    def visible(self, u: float | npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Whether the groove is visible (not in a gap) at drawing arc lengths u [m]."""
        values = np.asarray(u, dtype=float)
        seen = np.ones(values.shape, dtype=bool)
        for gap in self.gaps:
            seen &= ~((values >= gap.start) & (values <= gap.end))
        return seen

    def tack_height(self, u: float | npt.ArrayLike) -> FloatArray:
        """Height [m] of the tack welds' beads above the groove at drawing arc lengths u [m]."""
        values = np.asarray(u, dtype=float)
        height = np.zeros(values.shape)
        for tack in self.tacks:
            height += tack.height_at(values)
        return height

    def _project_guesses(self) -> FloatArray:
        return np.linspace(0.0, self.length, max(513, int(self.length / 0.01) + 1))

    def closest_all(self, points: npt.ArrayLike, guess: float = 0.0) -> SeamPoints | None:
        """:meth:`~wmm.paths.Seam.closest` of points (n, 3) [m] at once, from the drawing's closest points.

        Newton steps on all points together from the drawing's closed form
        (:func:`~wmm.paths.deviation_closest.deviated_closest_all`); None where the
        drawing has none or a point's steps do not converge.
        """
        return deviated_closest_all(self, points, guess)


Derivatives = tuple[Any, Any, Any, Any]


def _derivatives(profile: TerrainProfile, u: FloatArray) -> Derivatives:
    d0, d1, d2, d3 = (np.asarray(profile.derivative(u, k), dtype=float) for k in range(4))
    return d0, d1, d2, d3


def displaced_curve(
    g: SeamGeometry, tangent_rate3: FloatArray, horizontal: Derivatives | None, vertical: Derivatives | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The drawing ``g`` displaced by a N + b U: p and its derivatives by the drawing's arc length u.

    Args:
        g: the drawing's geometry at n arc lengths u [m].
        tangent_rate3: the drawing's d3T/du3 there, (n, 3) [1/m^3].
        horizontal: a(u) [m] and its first three derivatives, each (n,), or None for 0.
        vertical: b(u) [m] and its first three derivatives, each (n,), or None for 0.

    Returns:
        p [m], dp/du [-], d2p/du2 [1/m], d3p/du3 [1/m^2], each (n, 3).
    """
    frame = (components(g.position), components(g.tangent), components(g.tangent_rate),
             components(g.tangent_rate2), components(tangent_rate3))  # fmt: skip
    if horizontal is None and vertical is None:
        return g.position.copy(), g.tangent.copy(), g.tangent_rate.copy(), g.tangent_rate2.copy()
    p, p1, p2, p3 = displace(drawing_frame(frame, np), horizontal, vertical)
    return stacked(p), stacked(p1), stacked(p2), stacked(p3)


#: The drawing's moving frame at a point: P, T, dT, d2T (by u), then N and U with three derivatives each.
Frame = tuple[Vec, Vec, Vec, Vec, Vec, Vec, Vec, Vec, Vec, Vec, Vec, Vec]


def drawing_frame(frame: tuple[Vec, Vec, Vec, Vec, Vec], xp: ModuleType = math) -> Frame:
    """The deviation directions N (z x T / |z x T|) and U = T x N with three derivatives by u.

    Args:
        frame: the drawing's P, T, dT/du, d2T/du2, d3T/du3 (components: floats or arrays).
        xp: ``math`` for floats, ``numpy`` for arrays.
    """
    position, t, t1, t2, t3 = frame

    def horizontal_normal(v: Vec) -> Vec:  # z x v
        return (-v[1], v[0], 0.0 * v[0])

    m = (horizontal_normal(t), horizontal_normal(t1), horizontal_normal(t2), horizontal_normal(t3))
    n, n1, n2, n3 = unit_derivatives(*m, xp=xp)
    up = cross(t, n)
    up1 = combine((1.0, cross(t1, n)), (1.0, cross(t, n1)))
    up2 = combine((1.0, cross(t2, n)), (2.0, cross(t1, n1)), (1.0, cross(t, n2)))
    up3 = combine((1.0, cross(t3, n)), (3.0, cross(t2, n1)), (3.0, cross(t1, n2)), (1.0, cross(t, n3)))
    return position, t, t1, t2, n, n1, n2, n3, up, up1, up2, up3


def displace(
    frame: Frame, horizontal: Derivatives | None, vertical: Derivatives | None
) -> tuple[Vec, Vec, Vec, Vec]:
    """P = P + a N + b U and its first three derivatives by u (Leibniz), vectors as components.

    Args:
        frame: the drawing's moving frame (:func:`drawing_frame`).
        horizontal: a and its first three derivatives by u, or None for 0.
        vertical: b and its first three derivatives by u, or None for 0.
    """
    p, p1, p2, p3 = frame[0], frame[1], frame[2], frame[3]
    for offset, e, e1, e2, e3 in ((horizontal, *frame[4:8]), (vertical, *frame[8:12])):
        if offset is None:
            continue
        a0, a1, a2, a3 = offset  # (a e)^(k) = sum C(k, j) a^(j) e^(k - j)
        p = combine((1.0, p), (a0, e))
        p1 = combine((1.0, p1), (a1, e), (a0, e1))
        p2 = combine((1.0, p2), (a2, e), (2.0 * a1, e1), (a0, e2))
        p3 = combine((1.0, p3), (a3, e), (3.0 * a2, e1), (3.0 * a1, e2), (a0, e3))
    return p, p1, p2, p3


def seam_frame(g: SeamGeometry) -> tuple[FloatArray, FloatArray]:
    """The drawing's horizontal normal N (left of the travel) and U = T x N, each (n, 3)."""
    t = g.tangent
    m = np.stack([-t[:, 1], t[:, 0], np.zeros(t.shape[0])], axis=1)
    n = m / np.linalg.norm(m, axis=1, keepdims=True)
    return n, np.cross(t, n)


def tangent_rate3(nominal: Seam, u: FloatArray) -> FloatArray:
    """d3T/du3 [1/m^3] of a seam at arc lengths u (n,): central difference of its tangent_rate2."""
    lo = np.maximum(u - _DIFFERENCE_STEP, 0.0)
    hi = np.minimum(u + _DIFFERENCE_STEP, nominal.length)
    rates = nominal._geometry(np.concatenate([lo, hi])).tangent_rate2
    return np.asarray((rates[u.size :] - rates[: u.size]) / (hi - lo)[:, None], dtype=float)


def reference_at(
    tangent: Vec,
    tangent_rate: Vec,
    tangent_rate2: Vec,
    *,
    position: Vec,
    heading: float,
    speed: float,
    time: float,
    arc_length: float,
) -> SeamReference:
    """The reference (float fields) at one point of a seam known by its geometry there.

    The relations of :meth:`Seam.reference`, for a seam known only around one point (a
    believed seam): vectors as float components, ``heading`` [rad] the tangent's,
    welded at ``speed`` [m/s].
    """
    v = speed
    heading_rate, heading_rate2 = heading_rates(tangent, tangent_rate, tangent_rate2)
    return SeamReference(
        time=time,
        arc_length=arc_length,
        position=np.array(position),
        velocity=np.array(combine((v, tangent))),
        acceleration=np.array(combine((v * v, tangent_rate))),
        heading=heading,
        speed=v * math.hypot(tangent[0], tangent[1]),
        turn_rate=v * heading_rate,
        turn_acceleration=v * v * heading_rate2,
        vertical_rate=v * tangent[2],
    )
