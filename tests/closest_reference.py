"""A frozen copy of the weld metrics' closest-point search before seams answered it themselves.

Kept only for tests/test_paths_closest.py and tests/test_weld_fast.py, which check that
:meth:`wmm.paths.Seam.closest` (closed forms on straight seams and arcs, the generic
Newton search in floats elsewhere) and the weld stage built on it give the old
answers, to round-off. Do not edit it: it is the record of the old behaviour
(numpy Newton steps on one point at a time through ``seam._geometry``).
"""

# ruff: noqa

from __future__ import annotations

import numpy as np

from wmm.paths.closest import SeamPoint
from wmm.paths.seam import Seam, SeamGeometry


def closest_geometry(seam: Seam, point: np.ndarray, guess: float) -> tuple[float, SeamGeometry]:
    """The arc length [m] of the seam point closest to ``point``, by Newton steps from ``guess``, and the geometry there."""
    s = min(max(guess, 0.0), seam.length)
    px, py, pz = (float(x) for x in point)
    for _ in range(50):
        g = seam._geometry(np.array([s]))
        (cx, cy, cz), (tx, ty, tz), (rx, ry, rz) = g.position[0], g.tangent[0], g.tangent_rate[0]
        ox, oy, oz = cx - px, cy - py, cz - pz
        slope = 1.0 + ox * rx + oy * ry + oz * rz
        if slope <= 0.0:
            s = seam.project(point)
            return s, seam._geometry(np.array([s]))
        new = min(max(s - (ox * tx + oy * ty + oz * tz) / slope, 0.0), seam.length)
        if new == s:
            return s, g
        step = new - s
        if abs(step) < 1e-9:  # the answer to curvature x 1e-18 m: move the geometry there to first order
            tangent = g.tangent + step * g.tangent_rate
            tangent /= np.linalg.norm(tangent)
            moved = SeamGeometry(
                g.position + step * g.tangent, tangent, g.tangent_rate, g.tangent_rate2, g.heading
            )
            return new, moved
        s = new
    return s, seam._geometry(np.array([s]))


def slow_closest(seam: Seam, point: object, guess: float = 0.0) -> SeamPoint:
    """:func:`closest_geometry` shaped as :meth:`wmm.paths.Seam.closest`'s answer (to patch it in)."""
    s, g = closest_geometry(seam, np.asarray(point, dtype=float), float(guess))
    return SeamPoint(
        float(s),
        tuple(g.position[0].tolist()),
        tuple(g.tangent[0].tolist()),
        tuple(g.tangent_rate[0].tolist()),
    )
