"""The simulator's bookkeeping: the seam's reference on the time grid, and the sample recorder."""

from __future__ import annotations

import math

import numpy as np

from wmm import law
from wmm.control.controller import Command
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam
from wmm.robot.state import RobotState
from wmm.sim.columns import BASE_COLUMNS, Column, arm_column_declarations
from wmm.sim.result import COLUMNS, arm_column_names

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
    """Collects one row per sample: the base columns (:data:`~wmm.sim.columns.BASE_COLUMNS`) and the stages'.

    With another arm than the thesis's, the arm's columns are ``q_<joint>`` and
    ``qdot_<joint>`` (:func:`~wmm.sim.result.arm_column_names`), in place of
    theta2..theta4 and their rates. Rows are packed into float arrays of
    :data:`CHUNK` rows as they come, so a long run's record costs 8 bytes a cell
    (an hour at 10 ms with 50 columns: about 150 MB), not a Python float object each.

    Args:
        state: a state of the robot (for its indices and arm).
        extra: the columns the stages add after the base ones, in the order of
            the ``extra`` row given to :meth:`record`.
    """

    def __init__(self, state: RobotState, extra: tuple[Column, ...] = ()) -> None:
        robot = state.robot
        self._rows: list[tuple[float, ...]] = []
        self._chunks: list[np.ndarray] = []
        self._count = 0
        self._q = [robot.q_index(n) for n in ("base_x", "base_y", "base_yaw", "terrain_z", "terrain_pitch")]
        self._arm_q = [robot.q_index(n) for n in robot.arm_joints]
        self._order: tuple[str, ...] = _ORDER
        self._names: tuple[str, ...] = COLUMNS
        declared = list(BASE_COLUMNS)
        if not robot.is_thesis_arm:
            positions, rates = arm_column_names(robot.arm_joints, thesis=False)
            start = _ORDER.index("theta2")
            self._order = _ORDER[:start] + positions + rates + _ORDER[start + 6 :]
            first = COLUMNS.index("theta2")
            self._names = COLUMNS[:first] + positions + rates + COLUMNS[first + 6 :]
            declared = (
                declared[:first] + list(arm_column_declarations(robot.arm_joints)) + declared[first + 6 :]
            )
        self.extra = extra
        self.declared: tuple[Column, ...] = tuple(declared) + extra
        self._width = len(self._order) + len(extra)

    def __len__(self) -> int:
        """Samples recorded so far."""
        return self._count

    def record(
        self,
        t: float,
        state: RobotState,
        ref: SeamReference,
        cmd: Command,
        velocity: np.ndarray,
        believed_terrain: tuple[float, float] = (0.0, 0.0),
        extra: tuple[float, ...] = (),
        *,
        torch_velocity: np.ndarray | None = None,
    ) -> None:
        """Append the sample at time t [s]: state, reference, command and the generalised velocity.

        Args:
            t: time [s].
            state: the true state, kinematics computed.
            ref: the true seam's reference at t.
            cmd: the command as applied from t.
            velocity: the generalised velocity (size nv) at t.
            believed_terrain: (d0 [m], theta1 [rad]) as the controller knows them
                (``d0_est``, ``theta1_est``).
            extra: the stages' values, in the order of the ``extra`` columns.
            torch_velocity: the torch tip's world velocity (3,) [m/s], if the caller has
                it (the tip's Jacobian times ``velocity``); computed if None.
        """
        q = state.q.tolist()
        ix, iy, iyaw, iz, ip = self._q
        x_c, y_c, c, s = q[ix], q[iy], q[iyaw], q[iyaw + 1]
        phi = math.atan2(s, c)
        x_w, y_w, z_w = state.torch_xyz()
        x_r, y_r, z_r = ref.position.tolist()
        e1, e2, e3, P_mx, P_my = law.tracking_errors(c, s, x_c, y_c, x_w, y_w, z_w, x_r, y_r, z_r)  # (2.16)
        if torch_velocity is None:
            torch_velocity = state.jacobian()[:3] @ velocity
        arm = cmd.arm_rates.tolist()
        left, right = cmd.wheel_rates.tolist()
        dx, dy = x_r - x_w, y_r - y_w
        row = (
            t, e1, e2, e3, law.wrap_angle(float(ref.heading) - phi), cmd.V,
            cmd.v, cmd.w, cmd.v_xm, cmd.v_zm, x_c, y_c, phi, q[iz], q[ip],
            *(q[k] for k in self._arm_q), *arm, left, right,
            x_w, y_w, z_w, x_r, y_r, z_r, float(ref.speed), float(ref.turn_rate),
            P_mx, P_my, float(np.linalg.norm(ref.velocity)),
            float(np.linalg.norm(torch_velocity)), math.sqrt(dx * dx + dy * dy + e3 * e3),
            cmd.damping, 1.0 if cmd.wheels_saturated or cmd.arm_saturated else 0.0,
            float(believed_terrain[0]), float(believed_terrain[1]), *extra,
        )  # fmt: skip
        rows = self._rows
        rows.append(row)
        self._count += 1
        if len(rows) == CHUNK:
            self._chunks.append(np.array(rows, dtype=float).reshape(CHUNK, self._width))
            rows.clear()

    def columns(self) -> dict[str, np.ndarray]:
        """The samples so far, column by column (base columns first, then the stages')."""
        tail = np.array(self._rows, dtype=float).reshape(len(self._rows), self._width)
        data = np.concatenate([*self._chunks, tail]) if self._chunks else tail
        names = self._order + tuple(column.name for column in self.extra)
        by_name = {name: data[:, k] for k, name in enumerate(names)}
        return {name: by_name[name] for name in self._names + tuple(c.name for c in self.extra)}


#: Rows packed into one float array at a time.
CHUNK = 4096

_ORDER = (
    "t", "e1", "e2", "e3", "e4", "V", "v", "w", "v_xm", "v_zm", "x_c", "y_c", "phi", "d0", "theta1",
    "theta2", "theta3", "theta4", "theta2_rate", "theta3_rate", "theta4_rate", "wheel_left", "wheel_right",
    "torch_x", "torch_y", "torch_z", "ref_x", "ref_y", "ref_z", "v_r", "w_r", "P_mx", "P_my",
    "ref_speed", "torch_speed", "position_error", "damping", "saturated", "d0_est", "theta1_est",
)  # fmt: skip
assert set(_ORDER) == set(COLUMNS), set(_ORDER) ^ set(COLUMNS)
