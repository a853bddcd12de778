"""What a QP solver returned: a typed result, never a bare ``x`` from a failed solve."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from wmm.control.qp.problem import QPProblem
from wmm.exceptions import NoSolution


class QPSolution(NamedTuple):
    """A solver's answer (a named tuple: immutable, and cheap to make every control step).

    Attributes:
        solver: the solver's name.
        status: the solver's status, by name ("optimal", "infeasible", ...).
        found: True only when the solver reported an optimal solution.
        x: the solution when found, else None.
        iterations: the solver's iteration count, if it reports one.
    """

    solver: str
    status: str
    found: bool
    x: np.ndarray | None
    iterations: int = -1

    def unwrap(self, problem: QPProblem | None = None) -> np.ndarray:
        """The solution, or :class:`~wmm.exceptions.NoSolution` with the status and the problem."""
        if not self.found or self.x is None:
            raise NoSolution(
                f"{self.solver} did not solve the QP: status {self.status!r}",
                status=self.status,
                problem=problem,
            )
        return self.x
