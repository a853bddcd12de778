"""``wmm pose``: the torch pose at a configuration given in the thesis's coordinates."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from wmm.cli.export_urdf import add_set_argument
from wmm.description.parameters import Parameters
from wmm.exceptions import ParameterError, check_finite

_COORDINATES = ("x", "y", "phi", "d0", "theta1", "theta2", "theta3", "theta4")
_ANGLES = {"phi", "theta1", "theta2", "theta3", "theta4"}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``pose`` subcommand."""
    parser = subparsers.add_parser(
        "pose",
        help="print the torch pose at a configuration",
        description="Print the torch tip's pose at a configuration (angles in degrees, lengths in m).",
    )
    parser.add_argument(
        "--at",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="coordinate: x, y [m], phi [deg], d0 [m], theta1..theta4 [deg]; default: the thesis's start "
        "(theta2 = theta3 = theta4 = 30 deg)",
    )
    add_set_argument(parser)
    parser.set_defaults(handler=run)


def parse_coordinates(assignments: list[str]) -> dict[str, float]:
    """``NAME=VALUE`` strings to SI coordinates (degrees converted to radians)."""
    coordinates: dict[str, float] = {}
    for text in assignments:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or name not in _COORDINATES:
            raise ParameterError("--at", text, "NAME=VALUE with NAME one of " + ", ".join(_COORDINATES))
        number = check_finite(name, value)
        coordinates[name] = math.radians(number) if name in _ANGLES else number
    return coordinates


def run(args: argparse.Namespace) -> int:
    """Load the robot and print the torch pose."""
    import pinocchio as pin

    from wmm.robot import RobotState, load_robot

    robot = load_robot(Parameters.from_assignments(args.assignments))
    coordinates: dict[str, Any] = dict(parse_coordinates(args.at))
    state = RobotState(robot, robot.configuration(**coordinates))
    placement = state.placement()
    rpy = np.degrees(pin.rpy.matrixToRpy(placement.rotation)) + 0.0  # + 0.0: no "-0.000"
    axis = np.round(placement.rotation[:, 2], 12) + 0.0
    print("torch tip in the world [m]:     x = {:.6f}  y = {:.6f}  z = {:.6f}".format(*placement.translation))
    print(
        "torch tip in the moving frame:  P_mx = {:.6f}  P_my = {:.6f}  z = {:.6f}".format(
            *state.torch_in_moving_frame()
        )
    )
    print("torch axis (world):             ({:.6f}, {:.6f}, {:.6f})".format(*axis))
    print("torch frame rpy [deg]:          ({:.3f}, {:.3f}, {:.3f})".format(*rpy))
    print(f"singularity measure [m]:        {state.singularity_measure():.6f}")
    return 0
