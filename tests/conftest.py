"""Shared factories: the robot, seeded random numbers, random configurations."""

from __future__ import annotations

import numpy as np
import pytest

from wmm.robot import RobotModel, load_robot


@pytest.fixture(scope="session")
def robot() -> RobotModel:
    """The default wmm robot."""
    return load_robot()


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every test's randomness is reproducible."""
    return np.random.default_rng(20261212)


def random_coordinates(robot: RobotModel, rng: np.random.Generator) -> dict[str, float]:
    """Thesis coordinates drawn uniformly within the model's limits (base pose within 2 m)."""
    model = robot.model
    out = {
        "x": rng.uniform(-2.0, 2.0),
        "y": rng.uniform(-2.0, 2.0),
        "phi": rng.uniform(-np.pi, np.pi),
        "wheel_left": rng.uniform(-np.pi, np.pi),
        "wheel_right": rng.uniform(-np.pi, np.pi),
    }
    for key, joint in (
        ("d0", "terrain_z"),
        ("theta1", "terrain_pitch"),
        ("theta2", "joint2"),
        ("theta3", "joint3"),
        ("theta4", "joint4"),
    ):
        index = robot.q_index(joint)
        out[key] = rng.uniform(model.lowerPositionLimit[index], model.upperPositionLimit[index])
    return out
