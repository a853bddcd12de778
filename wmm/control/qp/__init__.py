"""The QP-based resolved-rate controller: problem, builder, solvers, controller."""

from wmm.control.qp.build import VARIABLES, QPBuilder
from wmm.control.qp.controller import QPController
from wmm.control.qp.problem import QPProblem
from wmm.control.qp.settings import QPSettings
from wmm.control.qp.solution import QPSolution
from wmm.control.qp.solvers import (
    SOLVERS,
    DaqpSolver,
    OsqpSolver,
    ProxqpSolver,
    QPSolver,
    QpsolversSolver,
    make_solver,
)

__all__ = [
    "DaqpSolver",
    "OsqpSolver",
    "ProxqpSolver",
    "QPBuilder",
    "QPController",
    "QPProblem",
    "QPSettings",
    "QPSolution",
    "QPSolver",
    "QpsolversSolver",
    "SOLVERS",
    "VARIABLES",
    "make_solver",
]
