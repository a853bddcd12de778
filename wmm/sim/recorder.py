"""The simulator's bookkeeping: the seam's reference on the time grid, and the sample recorder."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from wmm.control.controller import Command
from wmm.control.errors import wrap_angle
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam
from wmm.robot.model import TORCH_TIP
from wmm.robot.state import RobotState
from wmm.sim.result import COLUMNS, arm_column_names

_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_SCALAR_FIELDS = ("time", "arc_length", "heading", "speed", "turn_rate", "turn_acceleration", "vertical_rate")


class ReferenceTable:
    """The seam's reference at times ``j * dt``, j = 0..n, evaluated once (vectorised).

    Times past the seam's end are left out: :attr:`size` says how many there are.
    """

    def __init__(self, seam: Seam, dt: float, n: int) -> None:
        last = n if seam.duration == math.inf else min(n, int(math.floor(seam.duration / dt * (1 + 1e-12))))
        self.size = last + 1
        self.times = np.arange(self.size) * dt
        ref = seam.reference(np.minimum(self.times, seam.duration))
        self._ref = ref
        self._scalars = [np.asarray(getattr(ref, name), dtype=float).tolist() for name in _SCALAR_FIELDS]

    def __getitem__(self, j: int) -> SeamReference:
        """The reference at time ``j * dt`` (float fields, (3,) vectors)."""
        t, s, heading, speed, turn, turn_acc, vertical = (column[j] for column in self._scalars)
        ref = self._ref
        return SeamReference(t, s, ref.position[j], ref.velocity[j], ref.acceleration[j],
                             heading, speed, turn, turn_acc, vertical)  # fmt: skip


class Recorder:
    """Collects one row of :data:`~wmm.sim.result.COLUMNS` per sample.

    With another arm than the thesis's, the arm's columns are ``q_<joint>`` and
    ``qdot_<joint>`` (:func:`~wmm.sim.result.arm_column_names`), in place of
    theta2..theta4 and their rates.
    """

    def __init__(self, state: RobotState) -> None:
        robot = state.robot
        self.rows: list[tuple[float, ...]] = []
        self._tip = robot.frame_id(TORCH_TIP)
        self._q = [robot.q_index(n) for n in ("base_x", "base_y", "base_yaw", "terrain_z", "terrain_pitch")]
        self._arm_q = [robot.q_index(n) for n in robot.arm_joints]
        self._order: tuple[str, ...] = _ORDER
        self._names: tuple[str, ...] = COLUMNS
        if not robot.is_thesis_arm:
            positions, rates = arm_column_names(robot.arm_joints, thesis=False)
            start = _ORDER.index("theta2")
            self._order = _ORDER[:start] + positions + rates + _ORDER[start + 6 :]
            first = COLUMNS.index("theta2")
            self._names = COLUMNS[:first] + positions + rates + COLUMNS[first + 6 :]

    def record(
        self,
        t: float,
        state: RobotState,
        ref: SeamReference,
        cmd: Command,
        velocity: np.ndarray,
        believed_terrain: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        """Append the sample at time t [s]: state, reference, command and the generalised velocity.

        Args:
            t: time [s].
            state: the state, kinematics computed.
            ref: the seam's reference at t.
            cmd: the command held from t.
            velocity: the generalised velocity (size nv) at t.
            believed_terrain: (d0 [m], theta1 [rad]) as the controller knows them
                (``d0_est``, ``theta1_est``).
        """
        q = state.q.tolist()
        ix, iy, iyaw, iz, ip = self._q
        x_c, y_c, c, s = q[ix], q[iy], q[iyaw], q[iyaw + 1]
        phi = math.atan2(s, c)
        x_w, y_w, z_w = state.data.oMf[self._tip].translation.tolist()
        x_r, y_r, z_r = ref.position.tolist()
        dx, dy, dz = x_r - x_w, y_r - y_w, z_r - z_w
        px, py = x_w - x_c, y_w - y_c
        jacobian = pin.getFrameJacobian(state.model, state.data, self._tip, _WORLD_ALIGNED)
        torch_velocity = jacobian[:3] @ velocity
        arm = cmd.arm_rates.tolist()
        left, right = cmd.wheel_rates.tolist()
        row = (
            t, c * dx + s * dy, c * dy - s * dx, dz, wrap_angle(float(ref.heading) - phi), cmd.V,
            cmd.v, cmd.w, cmd.v_xm, cmd.v_zm, x_c, y_c, phi, q[iz], q[ip],
            *(q[k] for k in self._arm_q), *arm, left, right,
            x_w, y_w, z_w, x_r, y_r, z_r, float(ref.speed), float(ref.turn_rate),
            c * px + s * py, c * py - s * px, float(np.linalg.norm(ref.velocity)),
            float(np.linalg.norm(torch_velocity)), math.sqrt(dx * dx + dy * dy + dz * dz),
            cmd.damping, 1.0 if cmd.wheels_saturated or cmd.arm_saturated else 0.0,
            float(believed_terrain[0]), float(believed_terrain[1]),
        )  # fmt: skip
        self.rows.append(row)

    def columns(self) -> dict[str, np.ndarray]:
        """The samples so far, column by column."""
        data = np.array(self.rows, dtype=float).reshape(len(self.rows), len(self._order))
        by_name = {name: data[:, k] for k, name in enumerate(self._order)}
        return {name: by_name[name] for name in self._names}


_ORDER = (
    "t", "e1", "e2", "e3", "e4", "V", "v", "w", "v_xm", "v_zm", "x_c", "y_c", "phi", "d0", "theta1",
    "theta2", "theta3", "theta4", "theta2_rate", "theta3_rate", "theta4_rate", "wheel_left", "wheel_right",
    "torch_x", "torch_y", "torch_z", "ref_x", "ref_y", "ref_z", "v_r", "w_r", "P_mx", "P_my",
    "ref_speed", "torch_speed", "position_error", "damping", "saturated", "d0_est", "theta1_est",
)  # fmt: skip
assert set(_ORDER) == set(COLUMNS), set(_ORDER) ^ set(COLUMNS)
