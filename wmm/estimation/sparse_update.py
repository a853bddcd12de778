"""One Kalman update of the state and its covariance by a few readings whose rows touch a few knots.

A reading of the floor spline draws on the four knots about one point (the
axle, the caster's contact) and perhaps a sensor bias: its row ``h`` over the
state has at most 4 + 4 + 1 nonzero entries, at places that change only when
the axle moves into another knot interval. :class:`SparseUpdate` keeps, for
each such pattern of rows, the arrays of the update allocated once, and fills
only the nonzero weights each time.

The state x (n entries) and its covariance P live side by side in one array,
``A = [[P, x], [0, -1]]`` ((n + 1) x (n + 1)). A reading's extended row is
``[h, e]`` with ``e = r + h x``, r its residual (measured minus predicted): one
product ``[H, e] A = [H P, -r]`` gives every row's ``h P`` and the residuals,
``H P H^T`` the innovations' covariance ``S`` (and that of rows read along,
the estimate's), and one rank-m product ``A -= (H P)^T S^-1 [H P, -r]`` is both
the covariance's update ``P -= K S K^T`` and the state's ``x += K r``
(``K = P H^T S^-1``).

For a state of some twenty entries the cost is the number of numpy calls, not
their arithmetic: an update makes seven.
"""

from __future__ import annotations

import numpy as np

#: A row's shape: the first columns of its 4-knot blocks, and its bias column (-1: none).
RowShape = tuple[tuple[int, ...], int]


class _Layout:
    """The arrays of one pattern of rows, allocated once, with views cut once."""

    def __init__(self, size: int, shapes: tuple[RowShape, ...], readings: int) -> None:
        rows, width = len(shapes), size + 1
        first = rows - readings
        self.H_ext = np.zeros((rows, width))  # [H, e]
        self.HT = self.H_ext[:, :size].T
        index: list[int] = []
        for row, (blocks, bias) in enumerate(shapes):
            for start in blocks:
                index.extend(row * width + start + offset for offset in range(4))
            if bias >= 0:
                self.H_ext[row, bias] = 1.0
            if row >= first:
                index.append(row * width + size)  # e
        self.index = np.array(index, dtype=np.intp)
        self.flat = self.H_ext.reshape(-1)
        self.HA = np.zeros((rows, width))  # [H P, -r]
        self.HP = self.HA[:, :size]
        self.readings = self.HA[first:]
        self.readings_PT = self.HA[first:, :size].T  # P H^T of the readings
        self.change = np.zeros((size, width))


class SparseUpdate:
    """The fused update of a state and covariance kept as ``A = [[P, x], [0, -1]]``, by sparse rows.

    Args:
        size: the state's length n.
    """

    def __init__(self, size: int) -> None:
        self.size = size
        self._layouts: dict[tuple[tuple[RowShape, ...], int], _Layout] = {}

    @staticmethod
    def array(size: int) -> np.ndarray:
        """A zero state and covariance in the layout, ``[[0, 0], [0, -1]]``."""
        A = np.zeros((size + 1, size + 1))
        A[size, size] = -1.0
        return A

    def moments(
        self, A: np.ndarray, shapes: tuple[RowShape, ...], values: list[float], readings: int
    ) -> tuple[_Layout, list[list[float]]]:
        """Fill the rows and return their layout and ``H P H^T`` (nested lists).

        Args:
            A: ``[[P, x], [0, -1]]``.
            shapes: each row's blocks and bias (the readings last).
            values: row after row, its blocks' weights, and for a reading ``e = r + h x``.
            readings: how many of the rows (the last ones) are readings.
        """
        key = (shapes, readings)
        layout = self._layouts.get(key)
        if layout is None:
            layout = self._layouts[key] = _Layout(self.size, shapes, readings)
        layout.flat[layout.index] = values
        np.dot(layout.H_ext, A, out=layout.HA)
        return layout, np.dot(layout.HP, layout.HT).tolist()

    def apply(self, A: np.ndarray, layout: _Layout, S_inv: list[list[float]]) -> None:
        """Update ``A`` in place by the readings of ``layout``: ``x += K r``, ``P -= K S K^T``.

        Args:
            A: the array :meth:`moments` read, unchanged since.
            layout: the layout :meth:`moments` returned.
            S_inv: the inverse of the readings' innovation covariance ``S``.
        """
        np.dot(layout.readings_PT, np.array(S_inv).dot(layout.readings), out=layout.change)
        top = A[: self.size]
        np.subtract(top, layout.change, out=top)


def read_along(T: list[list[float]], S_inv: list[list[float]]) -> tuple[float, float, float]:
    """The covariance of the two rows read along after the update: ``T_ee - T_er S^-1 T_re``.

    Args:
        T: ``H P H^T`` before the update, the two rows read along first.
        S_inv: the inverse of the readings' ``S``.

    Returns:
        The entries (0, 0), (0, 1) and (1, 1).
    """
    c0, c1 = T[0][2:], T[1][2:]
    if len(S_inv) == 3:  # the usual tilt, gyro and accelerometer, unrolled
        (s00, s01, s02), (s10, s11, s12), (s20, s21, s22) = S_inv
        a0, a1, a2 = c0
        b0, b1, b2 = c1
        g0, g1, g2 = (
            a0 * s00 + a1 * s10 + a2 * s20,
            a0 * s01 + a1 * s11 + a2 * s21,
            a0 * s02 + a1 * s12 + a2 * s22,
        )
        h0, h1, h2 = (
            b0 * s00 + b1 * s10 + b2 * s20,
            b0 * s01 + b1 * s11 + b2 * s21,
            b0 * s02 + b1 * s12 + b2 * s22,
        )
        return (
            T[0][0] - (g0 * a0 + g1 * a1 + g2 * a2),
            T[0][1] - (g0 * b0 + g1 * b1 + g2 * b2),
            T[1][1] - (h0 * b0 + h1 * b1 + h2 * b2),
        )
    m = len(S_inv)
    v00, v01, v11 = T[0][0], T[0][1], T[1][1]
    for a in range(m):
        g0 = g1 = 0.0
        for b in range(m):
            weight = S_inv[b][a]
            g0 += c0[b] * weight
            g1 += c1[b] * weight
        v00 -= g0 * c0[a]
        v01 -= g0 * c1[a]
        v11 -= g1 * c1[a]
    return v00, v01, v11
