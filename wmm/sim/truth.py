"""What the plant knows at one instant: :class:`Truth`, read by the sensing stages, never by a controller.

The plant is the only owner of the truth. The kernel fills one :class:`Truth` in
place at every control instant (and at the Runge-Kutta stages of the continuous
mode) and hands it to the sensing stages, which read from it only what their
sensor could see. A controller never sees it: it gets an
:class:`~wmm.control.controller.Observation` built from the
:class:`~wmm.sim.belief.Belief` alone, so a test can assert that no true floor or
seam reaches it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from wmm.paths.reference import SeamReference
    from wmm.paths.seam import Seam
    from wmm.robot.state import RobotState
    from wmm.sim.plant import Plant


class Truth:
    """The true state of one instant. Stages read it during their call; they must not keep it.

    Attributes:
        time: simulated time t [s].
        sample: True at a control instant; False at an intermediate Runge-Kutta
            stage (continuous mode) or an integration step recorded between
            control instants, where sensors are not read.
        state: the true robot state, kinematics computed at the true q.
        s: distance travelled by C along its heading, signed [m].
        reference: the true seam's reference at ``time``.
        seam: the true seam.
        plant: the plant, whose ``terrain_joints(s)`` and ``terrain_gradient(s)`` are the true floor.
        v: the platform's speed over the last period [m/s], as applied (0 at the start).
        w: the platform's yaw rate over the last period [rad/s], as applied.
        period: the control period [s].

    Set by the kernel just before it takes the stages' rows (for a metrics stage,
    such as the weld's, whose row needs the motion the record holds):

    Attributes:
        record_time: the time of the sample being recorded [s].
        velocity: the generalised velocity (size nv) held from that sample, the floor's
            rates included.
        tip_velocity: the torch tip's world velocity (3,) [m/s] at that sample (its
            LOCAL_WORLD_ALIGNED Jacobian times ``velocity``, as the record's ``torch_speed``).
    """

    __slots__ = (
        "time", "sample", "state", "s", "reference", "seam", "plant", "v", "w", "period",
        "record_time", "velocity", "tip_velocity",
    )  # fmt: skip

    def __init__(
        self, state: RobotState, seam: Seam, plant: Plant, reference: SeamReference, period: float
    ) -> None:
        self.time = 0.0
        self.sample = True
        self.state = state
        self.s = 0.0
        self.reference = reference
        self.seam = seam
        self.plant = plant
        self.v = 0.0
        self.w = 0.0
        self.period = period
        self.record_time = 0.0
        self.velocity: np.ndarray | None = None
        self.tip_velocity: np.ndarray | None = None
