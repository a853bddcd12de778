"""wmm: modelling, control and simulation of a welding mobile manipulator.

The public API is re-exported here; see the README for a tour.
"""

from wmm.description.parameters import Parameters
from wmm.description.render import export_urdf, render_urdf
from wmm.exceptions import (
    ConfigurationError,
    DescriptionError,
    FrameNotFound,
    NoSolution,
    ParameterError,
    SimulationError,
    SingularConfiguration,
    SolverNotFound,
    UnknownParameter,
    UnreachablePose,
    ValidationError,
    WmmError,
)
from wmm.robot import RobotModel, RobotState, load_robot

__version__ = "0.1.0"

__all__ = [
    "ConfigurationError",
    "DescriptionError",
    "FrameNotFound",
    "NoSolution",
    "ParameterError",
    "Parameters",
    "RobotModel",
    "RobotState",
    "SimulationError",
    "SingularConfiguration",
    "SolverNotFound",
    "UnknownParameter",
    "UnreachablePose",
    "ValidationError",
    "WmmError",
    "__version__",
    "export_urdf",
    "load_robot",
    "render_urdf",
]
