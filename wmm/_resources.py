"""Where wmm finds its data files, installed from a wheel or from a source checkout."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from wmm.exceptions import DescriptionError


@cache
def robot_description_dir() -> Path:
    """The ``robot_description`` folder: inside the package (wheel) or beside it (checkout).

    Raises:
        DescriptionError: if neither place holds it (a broken install).
    """
    package = Path(__file__).resolve().parent
    for candidate in (package / "robot_description", package.parent / "robot_description"):
        if (candidate / "urdf" / "wmm.urdf.xacro").is_file():
            return candidate
    raise DescriptionError(
        f"robot_description not found next to {package}: reinstall wmm "
        "(the wheel force-includes it as wmm/robot_description)"
    )


def xacro_file() -> Path:
    """The top-level xacro file of the wmm robot."""
    return robot_description_dir() / "urdf" / "wmm.urdf.xacro"


def defaults_file() -> Path:
    """The YAML file of default parameters, with units and sources."""
    return robot_description_dir() / "config" / "defaults.yaml"
