"""The seam point closest to a point, followed from a guess: the answer, :class:`SeamPoint`, and its checks.

:meth:`Seam.closest <wmm.paths.Seam.closest>` answers, for one point p [m] and a
guessed arc length s0 [m] (the last sample's, say), the arc length s of the seam
point nearest p *on the stretch of seam the guess is on*: a seam that comes back near
itself (the laps of an endless arc) keeps counting arc length, and a point behind the
start or past the end gets the end. It is a per-sample call, so its answer is in plain
floats (:class:`SeamPoint`), not numpy arrays.

The generic search (``Seam._closest``, every seam's unless it has a closed form)
takes Newton steps on f(s) = (c(s) - p) . t(s) = 0, whose derivative is
1 + (c(s) - p) . t'(s) (t the unit tangent, t' = dt/ds the curvature vector), from
s0 clipped to [0, length], each step clipped to the seam's ends. Where a step cannot
be taken (the derivative not positive: p beyond the centre of curvature, the guess
more than a quarter turn away) the seam's global :meth:`~wmm.paths.Seam.project`
answers instead. :class:`~wmm.paths.StraightSeam` (a projection) and
:class:`~wmm.paths.ArcSeam` (an angle) give the same answer in closed form, to
round-off; :class:`~wmm.paths.PolylineSeam` evaluates its pieces in floats.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from wmm.exceptions import ParameterError

Vec3 = tuple[float, float, float]


class SeamPoint(NamedTuple):
    """The seam at one arc length, in plain floats (the per-sample callers' geometry).

    Attributes:
        s: arc length [m].
        position: the seam point c(s), world frame [m].
        tangent: the unit tangent t = dc/ds [-].
        tangent_rate: dt/ds, the curvature vector [1/m] (zero on a straight seam).
    """

    s: float
    position: Vec3
    tangent: Vec3
    tangent_rate: Vec3


def as_xyz(name: str, value: object) -> Vec3:
    """``value`` (a point (3,), array or sequence) as three finite floats, or a :class:`ParameterError`."""
    try:
        x, y, z = value.tolist() if isinstance(value, np.ndarray) else value  # type: ignore[misc]
        x, y, z = float(x), float(y), float(z)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a point [x, y, z] of 3 real numbers") from None
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ParameterError(name, value, "a point [x, y, z] of finite numbers")
    return x, y, z


def as_guess(value: object, length: float) -> float:
    """A guessed arc length [m] as a float clipped to [0, length], or a :class:`ParameterError`."""
    try:
        guess = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        guess = math.nan
    if not math.isfinite(guess):
        raise ParameterError("guess", value, "a finite arc length [m] (it is clipped to the seam)")
    return min(max(guess, 0.0), length)
