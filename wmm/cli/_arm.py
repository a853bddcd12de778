"""The ``--arm`` options shared by the commands that build the robot: which arm, where, which tool."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from wmm.exceptions import ParameterError

if TYPE_CHECKING:
    from wmm.description.compose import ArmMount


def add_arm_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--arm``, ``--tool-frame``, ``--mount-xyz``, ``--mount-rpy`` and ``--torch-tilt``."""
    group = parser.add_argument_group("another arm on the platform (instead of the thesis's)")
    group.add_argument(
        "--arm",
        metavar="NAME|FILE",
        help="an example-robot-data arm (ur5, panda, z1, ...) or a URDF file, mounted on the platform",
    )
    group.add_argument("--tool-frame", metavar="LINK", help="the arm's link the torch is mounted on")
    group.add_argument(
        "--mount-xyz", metavar="X,Y,Z", help="the arm's base in the platform frame [m] (default: on the deck)"
    )
    group.add_argument(
        "--mount-rpy", metavar="R,P,Y", help="the arm's base orientation [deg] (default: 0,0,0)"
    )
    group.add_argument("--torch-tilt", metavar="DEG", help="the torch from the tool's z, about its x [deg]")


def arm_mount(args: argparse.Namespace) -> ArmMount | None:
    """The mount the options ask for; None for the thesis's arm.

    Raises:
        ParameterError: a mount option without ``--arm``, or a bad number.
    """
    from wmm.description.compose import ArmMount

    arm = getattr(args, "arm", None)
    extras = {
        name: getattr(args, name, None) for name in ("tool_frame", "mount_xyz", "mount_rpy", "torch_tilt")
    }
    if arm is None:
        for name, value in extras.items():
            if value is not None:
                raise ParameterError("--" + name.replace("_", "-"), value, "--arm as well")
        return None
    xyz = _triple("--mount-xyz", extras["mount_xyz"], 1.0)
    rpy = _triple("--mount-rpy", extras["mount_rpy"], math.pi / 180.0) or (0.0, 0.0, 0.0)
    tilt_text = extras["torch_tilt"]
    tilt = 0.0 if tilt_text is None else math.radians(_number("--torch-tilt", tilt_text))
    return ArmMount(arm, tool_frame=extras["tool_frame"], xyz=xyz, rpy=rpy, torch_tilt=tilt)


def _triple(option: str, text: str | None, factor: float) -> tuple[float, float, float] | None:
    if text is None:
        return None
    parts = text.split(",")
    if len(parts) != 3:
        raise ParameterError(option, text, "three numbers separated by commas")
    x, y, z = (factor * _number(option, part) for part in parts)
    return x, y, z


def _number(option: str, text: str) -> float:
    try:
        number = float(text)
    except ValueError:
        raise ParameterError(option, text, "a finite number") from None
    if not math.isfinite(number):
        raise ParameterError(option, text, "a finite number")
    return number
