"""C2 cubic interpolating splines in numpy (no scipy): the fit behind SplineSeam."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

END_CONDITIONS = ("not-a-knot", "natural", "periodic")


def fit_cubic(knots: FloatArray, values: FloatArray, end_condition: str) -> FloatArray:
    """Coefficients of the C2 cubic spline through ``values`` at ``knots``.

    The spline is solved for its second derivatives M_i at the knots (the classical
    moment equations, three-term rows for C2 continuity) with a dense solve, fine for
    the hundreds of points a seam has.

    Args:
        knots: increasing parameter values u_0 < ... < u_m, shape (m + 1,).
        values: points at the knots, shape (m + 1, d); for ``"periodic"`` the last row
            must equal the first.
        end_condition: ``"not-a-knot"`` (third derivative continuous at the second and
            the second-to-last knot; with 3 points the parabola through them),
            ``"natural"`` (zero second derivative at both ends) or ``"periodic"``
            (first and second derivatives equal at both ends).

    Returns:
        Array (m, 4, d): row i holds [a, b, c, e] with S_i(x) = a + b x + c x^2 + e x^3
        for x = u - u_i in [0, u_{i+1} - u_i].
    """
    h = np.diff(knots)
    slope = np.diff(values, axis=0) / h[:, None]
    m = h.size
    if end_condition == "periodic":
        moments = _periodic_moments(h, slope)
        moments = np.vstack([moments, moments[:1]])
    else:
        moments = _open_moments(h, slope, end_condition)
    coefficients = np.empty((m, 4, values.shape[1]))
    coefficients[:, 0] = values[:-1]
    coefficients[:, 1] = slope - h[:, None] * (2.0 * moments[:-1] + moments[1:]) / 6.0
    coefficients[:, 2] = 0.5 * moments[:-1]
    coefficients[:, 3] = (moments[1:] - moments[:-1]) / (6.0 * h[:, None])
    return coefficients


def _open_moments(h: FloatArray, slope: FloatArray, end_condition: str) -> FloatArray:
    """Second derivatives (m + 1, d) at the knots of an open spline."""
    m = h.size
    matrix = np.zeros((m + 1, m + 1))
    rhs = np.zeros((m + 1, slope.shape[1]))
    rows = np.arange(1, m)
    matrix[rows, rows - 1] = h[:-1]
    matrix[rows, rows] = 2.0 * (h[:-1] + h[1:])
    matrix[rows, rows + 1] = h[1:]
    rhs[1:-1] = 6.0 * (slope[1:] - slope[:-1])
    if m == 1 or end_condition == "natural":  # two points: the straight line
        matrix[0, 0] = matrix[m, m] = 1.0
    elif m == 2:  # not-a-knot through three points: one parabola, M_0 = M_1 = M_2
        matrix[0, :2] = [1.0, -1.0]
        matrix[2, 1:] = [-1.0, 1.0]
    else:  # not-a-knot: (M_1 - M_0) / h_0 = (M_2 - M_1) / h_1, and at the other end
        matrix[0, :3] = [-h[1], h[0] + h[1], -h[0]]
        matrix[m, m - 2 :] = [-h[-1], h[-2] + h[-1], -h[-2]]
    return np.asarray(np.linalg.solve(matrix, rhs), dtype=np.float64)


def _periodic_moments(h: FloatArray, slope: FloatArray) -> FloatArray:
    """Second derivatives (m, d) at the m distinct knots of a closed spline."""
    m = h.size
    matrix = np.zeros((m, m))
    rows = np.arange(m)
    previous = np.roll(rows, 1)
    h_previous = np.roll(h, 1)
    np.add.at(matrix, (rows, previous), h_previous)
    np.add.at(matrix, (rows, rows), 2.0 * (h_previous + h))
    np.add.at(matrix, (rows, (rows + 1) % m), h)
    rhs = 6.0 * (slope - np.roll(slope, 1, axis=0))
    return np.asarray(np.linalg.solve(matrix, rhs), dtype=np.float64)


def evaluate_cubic(
    coefficients: FloatArray, segment: npt.NDArray[np.intp], x: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Value and first three derivatives by the parameter, each shape (n, d).

    Args:
        coefficients: the output of :func:`fit_cubic`, shape (m, 4, d).
        segment: segment index of each evaluation, shape (n,).
        x: local parameter u - u_segment of each evaluation, shape (n,).
    """
    a, b, c, e = (coefficients[segment, k] for k in range(4))
    x = x[:, None]
    value = a + x * (b + x * (c + x * e))
    first = b + x * (2.0 * c + 3.0 * x * e)
    second = 2.0 * c + 6.0 * x * e
    return value, first, second, 6.0 * e
