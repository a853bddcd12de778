"""A quadratic program, built apart from any solver so that it can be tested without one.

``minimize 1/2 x^T P x + q^T x  subject to  G x <= h,  lb <= x <= ub``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from wmm.exceptions import ConfigurationError


class QPProblem(NamedTuple):
    """A dense convex QP (a named tuple: immutable, and cheap to make every control step).

    Attributes:
        P: cost matrix, (n, n), symmetric positive definite.
        q: cost vector, (n,).
        G: inequality matrix, (m, n).
        h: inequality bounds, (m,).
        lb: lower bounds of x, (n,) (-inf where none).
        ub: upper bounds of x, (n,) (+inf where none).
        names: the variables' names, for messages.
    """

    P: np.ndarray
    q: np.ndarray
    G: np.ndarray
    h: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    names: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        """Number of variables."""
        return int(self.q.shape[0])

    def check(self) -> None:
        """Refuse a problem a solver must not see: wrong shapes, NaN, crossed bounds.

        Raises:
            ConfigurationError: naming the offending array and entries.
        """
        if (
            np.isfinite(self.P).all()
            and np.isfinite(self.q).all()
            and np.isfinite(self.G).all()
            and np.isfinite(self.h).all()
            and not np.isnan(self.lb).any()
            and not np.isnan(self.ub).any()
            and (self.lb <= self.ub).all()
            and self.P.shape == (self.n, self.n)
            and self.G.shape == (self.h.shape[0], self.n)
            and self.lb.shape == self.ub.shape == (self.n,)
        ):
            return  # the common case, in a few microseconds; the diagnosis below otherwise
        n = self.n
        shapes = {"P": (n, n), "q": (n,), "G": (self.h.shape[0], n), "lb": (n,), "ub": (n,)}
        for field, shape in shapes.items():
            if getattr(self, field).shape != shape:
                raise ConfigurationError(
                    f"QP {field} has shape {getattr(self, field).shape}; expected {shape}"
                )
        for field in ("P", "q", "G", "h"):
            bad = ~np.isfinite(getattr(self, field))
            if bad.any():
                raise ConfigurationError(f"QP {field} has non-finite entries at {np.argwhere(bad).tolist()}")
        for field in ("lb", "ub"):
            if np.isnan(getattr(self, field)).any():
                raise ConfigurationError(f"QP {field} has NaN entries")
        crossed = np.flatnonzero(self.lb > self.ub)
        if crossed.size:
            which = [self.names[i] if i < len(self.names) else str(i) for i in crossed]
            raise ConfigurationError(f"QP bounds cross (lb > ub) for {which}")

    def objective(self, x: np.ndarray) -> float:
        """The cost at x."""
        return float(0.5 * x @ self.P @ x + self.q @ x)

    def violation(self, x: np.ndarray) -> float:
        """Largest constraint violation at x (0 when feasible)."""
        parts = [0.0]
        if self.h.size:
            parts.append(float(np.max(self.G @ x - self.h)))
        parts.append(float(np.max(self.lb - x)))
        parts.append(float(np.max(x - self.ub)))
        return max(parts)

    def unconstrained_minimiser(self) -> np.ndarray:
        """``-P^-1 q``: the solution when no constraint is active."""
        return np.linalg.solve(self.P, -self.q)
