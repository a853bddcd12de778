"""Checks shared by the seam constructors; each raises :class:`ParameterError`."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from wmm.exceptions import ParameterError, check_finite

TURNS = {"left": 1.0, "right": -1.0}  # sign of the heading rate: left is counter-clockwise


def as_point(name: str, value: object) -> npt.NDArray[np.float64]:
    """Return ``value`` as a finite, read-only point of shape (3,) [m]."""
    try:
        point = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a point [x, y, z] of 3 real numbers") from None
    if point.shape != (3,):
        raise ParameterError(name, value, f"a point [x, y, z] of shape (3,), not {point.shape}")
    if not np.all(np.isfinite(point)):
        raise ParameterError(name, value, "a point [x, y, z] of finite numbers")
    point.flags.writeable = False
    return point


def as_points(name: str, value: object, *, minimum: int = 2) -> npt.NDArray[np.float64]:
    """Return ``value`` as finite, read-only points (N, 3) [m], N >= ``minimum``.

    Repeated consecutive points are refused: the seam would have no direction there.
    """
    try:
        points = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "an array of points of shape (N, 3)") from None
    if points.ndim != 2 or points.shape[1] != 3:
        raise ParameterError(name, value, f"an array of shape (N, 3), not {points.shape}")
    if points.shape[0] < minimum:
        raise ParameterError(name, value, f"at least {minimum} points, not {points.shape[0]}")
    bad = np.flatnonzero(~np.all(np.isfinite(points), axis=1))
    if bad.size:
        index = int(bad[0])
        raise ParameterError(f"{name}[{index}]", points[index].tolist(), "finite coordinates")
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    repeated = np.flatnonzero(steps <= 1e-12 * max(1.0, float(np.abs(points).max())))
    if repeated.size:
        index = int(repeated[0]) + 1
        raise ParameterError(
            f"{name}[{index}]",
            points[index].tolist(),
            f"a point different from {name}[{index - 1}] (no repeated consecutive points)",
        )
    points.flags.writeable = False
    return points


def turn_sign(name: str, value: object) -> float:
    """Return +1 for ``"left"`` (counter-clockwise from above), -1 for ``"right"``."""
    if not isinstance(value, str) or value not in TURNS:
        raise ParameterError(name, value, "'left' (counter-clockwise) or 'right' (clockwise)")
    return TURNS[value]


def optional_length(name: str, value: float | None) -> float:
    """Return a finite length > 0 [m], or ``math.inf`` for None or inf (unbounded)."""
    if value is None or value == math.inf:
        return math.inf
    number = check_finite(name, value)
    if number <= 0.0:
        raise ParameterError(name, value, "a length > 0 [m], or None for an unbounded seam")
    return number


def horizontal_fraction_ok(tangent: npt.NDArray[np.float64]) -> bool:
    """Whether unit tangents (..., 3) all have a horizontal part, so a heading exists."""
    return bool(np.all(np.hypot(tangent[..., 0], tangent[..., 1]) > 1e-9))
