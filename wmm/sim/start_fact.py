"""The one fact about the floor given at the start: the torch tip's height, and where the arm holds it.

The welder sets the torch on the seam before the platform moves, so the
torch tip's height in the floor's frame at t = 0 is known (the seam's height
minus the initial e3; in the presets e3(0) = 0), and so is, from the measured
arm joints, where the arm holds the tip in the platform frame. Nothing else of
the floor is: every floor estimator (the observer, the chord, the integrator)
starts from :class:`StartFact` alone, and the pitch from its own first reading.
With the pitch theta1 the fact gives the platform's height,
``d0 = height + p_x sin(theta1) - p_z cos(theta1)`` (:meth:`StartFact.height_of_c`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wmm.robot.state import RobotState
from wmm.sim.belief import Belief
from wmm.sim.truth import Truth


@dataclass(frozen=True)
class StartFact:
    """The torch tip at t = 0.

    Attributes:
        torch_height: its height in the floor's frame [m].
        torch_in_platform: (p_x, p_z), the tip in the platform frame at C, from the
            measured arm joints [m].
    """

    torch_height: float
    torch_in_platform: tuple[float, float]

    def height_of_c(self, theta1: float) -> float:
        """The platform's height d0 [m] that puts the torch where it is, at pitch ``theta1`` [rad]."""
        p_x, p_z = self.torch_in_platform
        return self.torch_height + p_x * math.sin(theta1) - p_z * math.cos(theta1)


def torch_in_platform(truth: Truth, belief: Belief, scratch: RobotState | None = None) -> tuple[float, float]:
    """(p_x, p_z) of the torch tip in the platform frame at C [m], from the measured arm joints.

    Args:
        truth: gives the robot and the arm's true joints (used where none are measured).
        belief: its ``joints``, if a stage measures them.
        scratch: a state of the same robot to compute in (one is made if None).
    """
    robot = truth.state.robot
    q = truth.state.q.copy()
    if belief.joints is not None:
        q[[robot.q_index(n) for n in robot.arm_joints]] = belief.joints
    for name in ("base_x", "base_y", "terrain_z", "terrain_pitch"):
        q[robot.q_index(name)] = 0.0
    yaw = robot.q_index("base_yaw")
    q[yaw], q[yaw + 1] = 1.0, 0.0
    state = RobotState(robot) if scratch is None else scratch
    state.update(q, check=False)
    x, _, z = state.torch_xyz()
    return x, z


def start_fact(truth: Truth, belief: Belief) -> StartFact:
    """The start's fact at ``truth`` (t = 0): the torch tip's height and where the arm holds it."""
    return StartFact(float(truth.state.torch_xyz()[2]), torch_in_platform(truth, belief))
