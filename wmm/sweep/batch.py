"""The thesis's closed loop for N scenarios at once, in closed form with numpy: :func:`simulate_batch`.

What :func:`wmm.sim.simulate` does with Pinocchio for one scenario and the
:class:`~wmm.control.LyapunovController`, done here for N scenarios as arrays of
shape (N,), on flat ground (d0 = theta1 = 0):

- the torch tip (2.8) and the arm's task Jacobian (2.12, physical columns) from
  :mod:`wmm.kinematics.arm`'s closed form, the errors (2.16), the law (2.21) and
  V (2.19), each scenario with its own gains;
- the mapping (2.25): the arm's 3x3 task solved by Cramer's rule away from the
  singularity (the damped inverse near it, scenario by scenario), wheels by (2.1),
  the optional rate limits as :class:`~wmm.control.ActuatorMapping` applies them;
- the command held over the control period and the platform moved by exact
  unicycle arcs of one integration step each (:func:`wmm.kinematics.unicycle_step`'s
  chord), all the substeps of a period at once;
- the simulator's stops (joint limits, a non-finite state or command, a singular
  arm, the seam's end), each run stopping on its own; and its summary
  (:class:`~wmm.sweep.batch_summary.StreamingSummary`).

It matches the per-run simulation to round-off (about 1e-12 m over 60 s; the tests
hold it to 1e-9) on the same time grid and the same samples. It needs the same
clocks, duration and description for all N; terrain, other controllers and the
continuous mode are the per-run simulator's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from wmm.exceptions import ParameterError, UnreachablePose
from wmm.kinematics.arm import ArmGeometry
from wmm.robot.damped import damped_pinv
from wmm.robot.model import ARM_JOINTS, load_robot
from wmm.sim.scenario import Scenario
from wmm.sim.simulator import SINGULAR_TOLERANCE
from wmm.sweep.batch_summary import StreamingSummary

#: Columns a batch records when asked (same names and units as :data:`wmm.sim.COLUMNS`).
BATCH_COLUMNS = (
    "t", "e1", "e2", "e3", "e4", "V", "v", "w", "v_xm", "v_zm", "x_c", "y_c", "phi",
    "theta2", "theta3", "theta4", "theta2_rate", "theta3_rate", "theta4_rate", "wheel_left", "wheel_right",
    "torch_x", "torch_y", "torch_z", "P_mx", "P_my", "position_error", "damping", "saturated",
)  # fmt: skip
#: Singular value of the arm's task Jacobian where damping starts, and the damping there [m]
#: (the defaults of :class:`~wmm.control.LyapunovController`).
THRESHOLD, MAX_DAMPING = 0.02, 0.01


@dataclass(frozen=True, eq=False)
class BatchResult:
    """What :func:`simulate_batch` gives for N scenarios.

    Attributes:
        summaries: per scenario, the keys of :func:`wmm.sim.summarize`, or None if it failed.
        errors: per scenario, None, or ``"<ExceptionType>: <message>"`` as the per-run
            simulator would raise it (``"SimulationError: at t = 12.340 s: ..."``).
        columns: name -> array (N, samples) for :data:`BATCH_COLUMNS` if recorded, else empty.
            A failed scenario's samples after its stop are NaN.
    """

    summaries: tuple[Mapping[str, object] | None, ...]
    errors: tuple[str | None, ...]
    columns: Mapping[str, np.ndarray]


def batch_unsupported(scenario: Scenario) -> str | None:
    """Why ``scenario`` cannot run in a batch, or None if it can."""
    if scenario.terrain is not None:
        return "the batch path is for flat ground (terrain=None)"
    if scenario.compensation == "estimated":
        return "the batch path has no tilt sensor (compensation='estimated')"
    return None


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi], as :func:`wmm.control.wrap_angle`."""
    wrapped = np.fmod(angle + math.pi, 2.0 * math.pi)
    wrapped = np.where(wrapped <= 0.0, wrapped + 2.0 * math.pi, wrapped)
    return wrapped - math.pi


def _common(scenarios: Sequence[Scenario], attribute: str) -> object:
    values = {repr(getattr(s, attribute)) for s in scenarios}
    if len(values) > 1:
        raise ParameterError(attribute, sorted(values), "one value for every scenario of a batch")
    return getattr(scenarios[0], attribute)


class _Stops:
    """Which runs are still going, and why the others stopped."""

    def __init__(self, errors: list[str | None]) -> None:
        self.errors = errors
        self.active = np.array([e is None for e in errors])

    def stop(self, mask: np.ndarray, t: float, message: str | list[str]) -> None:
        for k in np.flatnonzero(mask & self.active).tolist():
            text = message if isinstance(message, str) else message[k]
            self.errors[k] = f"SimulationError: at t = {t:.3f} s: {text}"
        self.active &= ~mask


def simulate_batch(scenarios: Sequence[Scenario], *, record: bool = False) -> BatchResult:
    """Run N flat-ground scenarios with the thesis's law in closed form (see the module's docstring).

    Args:
        scenarios: the runs; same control period, integration step, duration and
            description parameters; no terrain.
        record: keep :data:`BATCH_COLUMNS` at every control period (memory: N x samples x 29 floats).

    Raises:
        ParameterError: scenarios that differ in their clocks or description, or one
            that :func:`batch_unsupported` refuses.
    """
    scenarios = list(scenarios)
    if not scenarios:
        return BatchResult((), (), MappingProxyType({}))
    for scenario in scenarios:
        reason = batch_unsupported(scenario)
        if reason is not None:
            raise ParameterError("scenario", scenario.name, reason)
    for attribute in ("control_period", "integration_step", "control_steps", "parameters"):
        _common(scenarios, attribute)
    first = scenarios[0]
    robot = load_robot(None, **first.parameters)
    params = robot.params
    geometry = ArmGeometry.from_parameters(params)
    l1, l2, l3, l4 = geometry.l1, geometry.l2, geometry.l3, geometry.l4
    P_my = geometry.side * geometry.l5
    r, b = float(params["r"]), float(params["b"])
    N, n, m = len(scenarios), first.control_steps, first.substeps
    dt, h = first.control_period, first.integration_step

    def column(values: object) -> np.ndarray:
        return np.array(values, dtype=float)

    k1, k2, k3, k4, k5 = (
        column([getattr(s.gains, k) for s in scenarios]) for k in ("k1", "k2", "k3", "k4", "k5")
    )
    saturate = np.array([s.saturate for s in scenarios])
    wheel_limit, joint_limit = float(params["wheel_velocity_limit"]), float(params["joint_velocity_limit"])
    margin = column([s.max_joint_excursion for s in scenarios])
    bounds = []
    for name in ARM_JOINTS:
        index = robot.q_index(name)
        lower, upper = (
            float(robot.model.lowerPositionLimit[index]),
            float(robot.model.upperPositionLimit[index]),
        )
        bounds.append((name, lower, upper))
    x, y, phi = (column([s.start_pose[k] for s in scenarios]) for k in range(3))
    t2, t3, t4 = (column([s.start_joints[k] for s in scenarios]) for k in range(3))

    # The seams' references at the control instants, (n + 1, N); the per-run ReferenceTable's rule.
    refs = np.zeros((7, n + 1, N))
    ends = np.full(N, n + 1)
    for k, seam in enumerate(s.seam for s in scenarios):
        last = n if seam.duration == math.inf else min(n, int(math.floor(seam.duration / dt * (1 + 1e-12))))
        times = np.arange(last + 1) * dt
        ref = seam.reference(np.minimum(times, seam.duration))
        fields = (ref.position[:, 0], ref.position[:, 1], ref.position[:, 2], ref.heading, ref.speed,
                  ref.turn_rate, ref.vertical_rate)  # fmt: skip
        for f, values in enumerate(fields):
            refs[f, : last + 1, k] = values
            refs[f, last + 1 :, k] = np.asarray(values).reshape(-1)[-1]
        ends[k] = last + 1
    errors = _start_errors(scenarios, bounds, refs[:3, 0], geometry, x, y, phi, t2, t3, t4)
    stops = _Stops(errors)
    summary = StreamingSummary(N, dt)
    recorded: dict[str, list[np.ndarray]] = {name: [] for name in BATCH_COLUMNS} if record else {}
    odd = (2.0 * np.arange(m) + 1.0)[:, None]  # substep i turns the chord by (2 i + 1) half
    zero = np.zeros(N)
    with np.errstate(all="ignore"):
        for j in range(n + 1):
            t = j * dt
            stops.stop(j >= ends, t, [_seam_end(s) for s in scenarios])
            finite = np.isfinite(x) & np.isfinite(y) & np.isfinite(phi) & np.isfinite(t2 + t3 + t4)
            stops.stop(~finite, t, "the configuration is not finite")
            for (name, lower, upper), value in zip(bounds, (t2, t3, t4), strict=True):
                out = ~((lower - margin <= value) & (value <= upper + margin))
                if out.any():
                    stops.stop(
                        out,
                        t,
                        [
                            f"{name} = {value[k]:.4f} rad left its limits "
                            f"[{lower - margin[k]:.4f}, {upper + margin[k]:.4f}]"
                            for k in range(N)
                        ],
                    )
            x_r, y_r, z_r, heading, v_r, w_r, vz_r = refs[:, j]
            # The torch tip in the moving frame (2.8 with d0 = theta1 = 0) and the world (2.14).
            a23 = t2 + t3
            a234 = a23 + t4
            s2, c2, s23, c23, s234, c234 = (
                np.sin(t2),
                np.cos(t2),
                np.sin(a23),
                np.cos(a23),
                np.sin(a234),
                np.cos(a234),
            )
            P_mx = l2 * s2 + l3 * s23 + l4 * s234
            z_w = l1 + l2 * c2 + l3 * c23 + l4 * c234
            c, s = np.cos(phi), np.sin(phi)
            dx, dy = x_r - (x + P_mx * c - P_my * s), y_r - (y + P_mx * s + P_my * c)
            e1, e2, e3 = c * dx + s * dy, c * dy - s * dx, z_r - z_w  # (2.16)
            e4 = heading - phi
            sin4, cos4 = np.sin(e4), np.cos(e4)
            w = w_r + k4 * sin4 + k2 * v_r * e2  # (2.21)
            v_xm = k5 * w * e2
            v = v_r * cos4 + w * P_my - v_xm + k1 * e1
            v_zm = vz_r + k3 * e3
            V = 0.5 * (e1 * e1 + e2 * e2 + e3 * e3) + (1.0 - cos4) / k2 + P_mx * P_mx / (2.0 * k5)  # (2.19)
            # (2.25): J_arm rows (x, z, pitch), columns joint2..joint4, by Cramer's rule.
            X4, Z4 = l4 * c234, -l4 * s234
            X3, Z3 = X4 + l3 * c23, Z4 - l3 * s23
            X2, Z2 = X3 + l2 * c2, Z3 - l2 * s2
            c00, c01, c02 = Z3 - Z4, X4 - X3, X3 * Z4 - X4 * Z3
            c10, c11, c12 = Z4 - Z2, X2 - X4, X4 * Z2 - X2 * Z4
            c20, c21, c22 = Z2 - Z3, X3 - X2, X2 * Z3 - X3 * Z2
            det = X2 * c00 + X3 * c10 + X4 * c20
            minors2 = (c00 * c00 + c01 * c01 + c02 * c02 + c10 * c10 + c11 * c11 + c12 * c12
                       + c20 * c20 + c21 * c21 + c22 * c22)  # fmt: skip
            r2 = (c00 * v_xm + c01 * v_zm) / det
            r3 = (c10 * v_xm + c11 * v_zm) / det
            r4 = (c20 * v_xm + c21 * v_zm) / det
            damping = zero
            near = ~(det * det >= THRESHOLD * THRESHOLD * minors2) & stops.active
            if near.any():
                r2, r3, r4, damping = r2.copy(), r3.copy(), r4.copy(), zero.copy()
                for k in np.flatnonzero(near).tolist():
                    matrix = np.array([[X2[k], X3[k], X4[k]], [Z2[k], Z3[k], Z4[k]], [1.0, 1.0, 1.0]])
                    inverse, damping[k] = damped_pinv(matrix, threshold=THRESHOLD, max_damping=MAX_DAMPING)
                    r2[k], r3[k], r4[k] = (inverse @ np.array([v_xm[k], v_zm[k], 0.0])).tolist()
                    measure = float(np.linalg.svd(matrix, compute_uv=False)[-1])
                    if damping[k] > 0.0 and measure < SINGULAR_TOLERANCE:
                        stops.stop(np.arange(N) == k, t, f"the arm is singular (measure {measure:.3g} m)")
            left, right = (v - b * w) / r, (v + b * w) / r
            sat_wheels = np.zeros(N, dtype=bool)
            if saturate.any():
                biggest = np.maximum(np.abs(left), np.abs(right))
                sat_wheels = saturate & (biggest > wheel_limit)
                scale = np.where(sat_wheels, wheel_limit / biggest, 1.0)
                v, w, left, right = v * scale, w * scale, left * scale, right * scale
                biggest = np.maximum(np.maximum(np.abs(r2), np.abs(r3)), np.abs(r4))
                sat_arm = saturate & (biggest > joint_limit)
                scale = np.where(sat_arm, joint_limit / biggest, 1.0)
                r2, r3, r4 = r2 * scale, r3 * scale, r4 * scale
                sat_wheels = sat_wheels | sat_arm
            bad = ~np.isfinite(v + w + (r2 + r3 + r4) + (left + right))
            if bad.any():
                stops.stop(bad, t, [f"non-finite command v={v[k]}, w={w[k]}, arm={[r2[k], r3[k], r4[k]]}"
                                    for k in range(N)])  # fmt: skip
            position_error = np.sqrt(dx * dx + dy * dy + e3 * e3)
            e4_wrapped = _wrap(e4)
            active = stops.active
            summary.add(t, e=(e1, e2, e3, e4_wrapped), position_error=position_error, P_mx=P_mx, V=V,
                        wheels=(left, right), joint_rates=(r2, r3, r4), saturated=sat_wheels)  # fmt: skip
            if record:
                row = (np.full(N, t), e1, e2, e3, e4_wrapped, V, v, w, v_xm, v_zm, x, y, np.arctan2(s, c),
                       t2, t3, t4, r2, r3, r4, left, right, x_r - dx, y_r - dy, z_w, P_mx, np.full(N, P_my),
                       position_error, damping, sat_wheels.astype(float))  # fmt: skip
                for name, values in zip(BATCH_COLUMNS, row, strict=True):
                    recorded[name].append(np.where(active, values, np.nan))
            if j == n or not active.any():
                break
            if not active.all():
                v, w = np.where(active, v, 0.0), np.where(active, w, 0.0)
                r2, r3, r4 = np.where(active, r2, 0.0), np.where(active, r3, 0.0), np.where(active, r4, 0.0)
            # The held command over m exact unicycle steps of h (Plant.hold, one substep after another).
            half = 0.5 * w * h
            sinc = np.where(np.abs(half) < 1e-4, 1.0 - half * half / 6.0, np.sin(half) / half)
            chord = v * h * sinc
            turned = phi + odd * half
            x = x + chord * np.cos(turned).sum(axis=0)
            y = y + chord * np.sin(turned).sum(axis=0)
            phi = phi + m * (2.0 * half)
            t2, t3, t4 = t2 + m * (r2 * h), t3 + m * (r3 * h), t4 + m * (r4 * h)
    extra = {"n_control_steps": n, "n_integration_steps": n * m, "mode": "sampled", "stopped": None}
    summaries = tuple(
        None if e is not None else summary.summary(k, **extra) for k, e in enumerate(stops.errors)
    )
    columns = {name: np.array(values).T.copy() for name, values in recorded.items()}
    return BatchResult(summaries, tuple(stops.errors), MappingProxyType(columns))


def _seam_end(scenario: Scenario) -> str:
    seam = scenario.seam
    return f"the seam ends at t = {seam.duration:.6g} s (length {seam.length:.6g} m)"


def _start_errors(
    scenarios: Sequence[Scenario],
    bounds: list[tuple[str, float, float]],
    seam_start: np.ndarray,
    geometry: ArmGeometry,
    x: np.ndarray,
    y: np.ndarray,
    phi: np.ndarray,
    t2: np.ndarray,
    t3: np.ndarray,
    t4: np.ndarray,
) -> list[str | None]:
    """The per-run simulator's start checks: joint limits (ParameterError) and reach (UnreachablePose)."""
    from wmm.kinematics.arm import torch_tip_moving
    from wmm.kinematics.torch import torch_world

    tips = torch_world(x, y, phi, torch_tip_moving(geometry, 0.0, 0.0, t2, t3, t4))
    gaps = np.linalg.norm(seam_start.T - tips, axis=1)
    reach = geometry.l2 + geometry.l3
    errors: list[str | None] = []
    for k, scenario in enumerate(scenarios):
        error: Exception | None = None
        for (name, lower, upper), value in zip(bounds, scenario.start_joints, strict=True):
            if error is None and not lower <= value <= upper:
                expected = f"an angle in [{lower:.4g}, {upper:.4g}] rad"
                error = ParameterError(f"start_joints ({name})", value, expected)
        if error is None and gaps[k] > reach:
            error = UnreachablePose(
                f"the seam starts {gaps[k]:.3f} m from the torch; "
                f"the arm's links (l2 + l3) reach {reach:.3f} m"
            )
        errors.append(None if error is None else f"{type(error).__name__}: {error}")
    return errors
