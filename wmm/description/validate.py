"""Validate a robot description: its URDF text first, then the Pinocchio model loaded from it.

Run :func:`validate_urdf_text` before handing a file to any URDF parser (Pinocchio,
urdfdom's ``check_urdf``, yourdfpy): it reads the text with the standard library's
XML parser only, so it cannot crash or hang on a broken file, where the parsers
can. Then run :func:`validate_model` on the loaded model for the physical checks
that need kinematics (a mass matrix that is positive definite everywhere).
"""

from __future__ import annotations

from wmm.description.validate_model import validate_model
from wmm.description.validate_xml import (
    INERTIA_RTOL,
    JOINT_TYPES,
    JointSummary,
    UrdfSummary,
    validate_urdf_text,
)

__all__ = [
    "INERTIA_RTOL",
    "JOINT_TYPES",
    "JointSummary",
    "UrdfSummary",
    "validate_model",
    "validate_urdf_text",
]
