"""The closest points of a whole path on a deviated seam at once: :func:`deviated_closest_all`.

:meth:`DeviatedSeam.closest_all <wmm.paths.DeviatedSeam.closest_all>` answers with
this function. A deviated seam has no closed form, but it is its drawing displaced by
millimetres over metres, and the drawing (a line, an arc) has one. So each point
starts from its closest point on the drawing (the drawing's own ``closest_all``, its
arc length u mapped to the deviated seam's s by ``arc_length_at``: a few millimetres
from the answer) and takes the generic search's Newton steps on
f(s) = (c(s) - p) . t(s) = 0 (:mod:`wmm.paths.closest`), all points at once through the
seam's array geometry, each step clipped to the seam's ends.

The search stops when every step is below ``CONVERGED`` (1e-12 m) and moves its
answer by the last step to first order, as :meth:`~wmm.paths.Seam.closest` does; it
gives up (None, and the caller follows the points one by one) where the drawing has no
closed form, where a step cannot be taken (the derivative 1 + (c - p) . t' not
positive) or where the steps have not converged in ``MAX_STEPS``. From the same
starting points the one-by-one search (from the last answer) and this one end on
the same root of f, so their answers agree to the round-off of the seam's geometry
(its arc-length table's inversion): 1e-12 m in s and position in the tests, 1e-10 m
promised.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from wmm.paths.closest import SeamPoints, as_guess, as_points_array
from wmm.paths.seam import FloatArray, Seam, SeamGeometry

CONVERGED = 1e-12  # [m] every step below this: the search has converged
MAX_STEPS = 8  # Newton steps at most (from a millimetre away, 3 or 4 reach 1e-12 m)


class Deviated(Protocol):
    """What the search reads of a :class:`~wmm.paths.DeviatedSeam` (which imports this module)."""

    @property
    def nominal(self) -> Seam:
        """The drawing."""

    @property
    def extent(self) -> float:
        """The drawing's deviated length [m]."""

    @property
    def length(self) -> float:
        """The deviated seam's length [m]."""

    def drawing_arc_length(self, s: float | npt.ArrayLike) -> FloatArray:
        """The drawing's arc lengths [m] at the seam's s [m]."""

    def arc_length_at(self, u: float | npt.ArrayLike) -> FloatArray:
        """The seam's arc lengths [m] at the drawing's u [m]."""

    def _geometry(self, s: FloatArray) -> SeamGeometry:
        """The seam's geometry at arc lengths s (n,) [m]."""


def deviated_closest_all(seam: Deviated, points: npt.ArrayLike, guess: float = 0.0) -> SeamPoints | None:
    """The closest points of ``points`` (n, 3) [m] on ``seam``, from the drawing's, or None.

    Args:
        seam: the deviated seam.
        points: the points (n, 3) [m], world frame, in the order a torch passes them.
        guess: the deviated seam's arc length [m] near the first answer, clipped to
            [0, length] (the drawing's closed form follows the points from it).

    Returns:
        The answers as :meth:`~wmm.paths.Seam.closest_all` gives them, or None where
        the drawing has no closed form or a point's search does not converge.

    Raises:
        ParameterError: points that are not finite (n, 3), or a guess that is not a
            finite number.
    """
    p = as_points_array("points", points)
    guess = as_guess(guess, seam.length)
    if p.shape[0] == 0:
        return SeamPoints(np.empty(0), np.empty((0, 3)), np.empty((0, 3)), np.empty((0, 3)))
    drawing_guess = float(seam.drawing_arc_length(guess))
    drawn = seam.nominal.closest_all(p, drawing_guess)
    if drawn is None:
        return None
    s = seam.arc_length_at(np.clip(drawn.s, 0.0, seam.extent))
    length = seam.length
    for _ in range(MAX_STEPS):
        g = seam._geometry(s)
        offset = g.position - p
        slope = 1.0 + np.einsum("ij,ij->i", offset, g.tangent_rate)
        if not np.all(slope > 0.0):  # no step to take for some point: the one-by-one search decides
            return None
        new = np.clip(s - np.einsum("ij,ij->i", offset, g.tangent) / slope, 0.0, length)
        step = new - s
        if np.max(np.abs(step)) < CONVERGED:  # move by the last step to first order
            tangent = g.tangent + step[:, None] * g.tangent_rate
            tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
            return SeamPoints(new, g.position + step[:, None] * g.tangent, tangent, g.tangent_rate)
        s = new
    return None
