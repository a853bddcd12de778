"""The thesis's study: disturbance torques against the floor's period and the travel speed.

On a sinusoidal floor ``f(s) = A sin(2 pi s / P)`` travelled at constant speed u
with the arm held, the virtual joints move with ``d0_ddot ~ A u^2 / P^2`` and
(point-slope model) ``theta1_ddot ~ A u^2 / P^3``. So, to first order in A:

- the dynamic torque scales as ``u^2`` at a fixed period (exactly: with the arm
  held, v is proportional to u and a to u^2 at the same configurations, and the
  inverse dynamics minus gravity is homogeneous of degree 2 in them);
- its height part scales as ``P^-2`` and its pitch part as ``P^-3``, so the pitch
  dominates on short periods;
- the static torque (gravity at the tilt) does not depend on u; its change from
  flat ground is set by the tilt, ``~ 2 pi A / P``.

With the arm held, the height and pitch parts add up to the dynamic torque
exactly (see :mod:`wmm.dynamics.disturbance`), but their peaks fall at
different phases of the floor, so the peak of the sum is less than the sum of
the peaks.

With the two-contact model the pitch is the chord slope over the caster offset c,
``(f(s) - f(s - c)) / c = A k sinc(k c / 2) cos(k (s - c / 2))`` with
``k = 2 pi / P`` and ``sinc(x) = sin(x) / x``: the pitch part is the point-slope
one times ``|sinc(pi c / P)|``, which vanishes at P = c, c / 2, ... and tends to
1 for P >> c. The P^-3 law holds only for periods well above c.
"""

from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from wmm._atomic import write_text_atomic
from wmm.dynamics.disturbance import disturbance_torques
from wmm.dynamics.motion import terrain_motion
from wmm.exceptions import ParameterError, check_positive
from wmm.robot.model import ARM_JOINTS, DEFAULT_ARM_ANGLES, RobotModel, load_robot
from wmm.terrain.profile import FloatArray
from wmm.terrain.sine import SineProfile
from wmm.terrain.virtual_joints import PitchModel

#: The peak quantities of a study, each an array (periods, speeds, arm joints) [N m].
QUANTITIES = ("dynamic", "height", "pitch", "static", "static_change")
MIN_SAMPLES_PER_PERIOD = 8


def check_grid(name: str, values: ArrayLike, unit: str) -> FloatArray:
    """Return ``values`` as a non-empty 1-D array of finite numbers > 0, or raise naming the bad one.

    Raises:
        ParameterError: empty, not 1-D, or an entry not a finite number > 0.
    """
    try:
        array = np.atleast_1d(np.asarray(values, dtype=np.float64))
    except (TypeError, ValueError):
        raise ParameterError(name, values, f"a sequence of numbers > 0 [{unit}]") from None
    if array.ndim != 1 or array.size == 0:
        raise ParameterError(name, values, f"a non-empty one-dimensional sequence of numbers > 0 [{unit}]")
    for index, value in enumerate(array.tolist()):
        if not (math.isfinite(value) and value > 0.0):
            raise ParameterError(f"{name}[{index}]", value, f"a finite number > 0 [{unit}]")
    return array


def _read_only(array: FloatArray) -> FloatArray:
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class DisturbanceStudy:
    """Peak torques on the arm joints on a sinusoidal floor, over periods and speeds.

    Each peak is the largest absolute value over one period of travel. The peak
    arrays have shape (len(periods), len(speeds), 3), the last axis joint2..joint4,
    in N m; ``static`` and ``static_change`` do not depend on the speed (they are
    repeated along that axis).

    Attributes:
        periods: floor periods P [m of travel].
        speeds: travel speeds u [m/s].
        amplitude: floor amplitude A [m].
        model: the pitch model, ``"two_contact"`` or ``"point_slope"``.
        caster_offset: c [m], used by the two-contact model.
        posture: the held arm posture (theta2, theta3, theta4) [rad].
        samples_per_period: samples of travel per period.
        dynamic: peak |rnea(q, v, a) - rnea(q, 0, 0)|.
        height: peak of the part d0's motion alone causes.
        pitch: peak of the part theta1's motion alone causes.
        static: peak |rnea(q, 0, 0)|, gravity at the tilt.
        static_change: peak |gravity at the tilt - gravity on flat ground|.
    """

    periods: FloatArray
    speeds: FloatArray
    amplitude: float
    model: PitchModel
    caster_offset: float
    posture: tuple[float, float, float]
    samples_per_period: int
    dynamic: FloatArray
    height: FloatArray
    pitch: FloatArray
    static: FloatArray
    static_change: FloatArray

    #: The arm joints of the last axis.
    joints: ClassVar[tuple[str, ...]] = ARM_JOINTS

    def csv_text(self) -> str:
        """The study as CSV: one row per (period, speed), one column per quantity and joint."""
        header = ["period_m", "speed_m_s", "amplitude_m", "pitch_model"] + [
            f"{quantity}_{joint}_Nm" for quantity in QUANTITIES for joint in self.joints
        ]
        buffer = io.StringIO()
        buffer.write(",".join(header) + "\n")
        for i, period in enumerate(self.periods.tolist()):
            for j, speed in enumerate(self.speeds.tolist()):
                cells = [repr(period), repr(speed), repr(self.amplitude), self.model]
                for quantity in QUANTITIES:
                    cells += [repr(value) for value in getattr(self, quantity)[i, j].tolist()]
                buffer.write(",".join(cells) + "\n")
        return buffer.getvalue()

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`csv_text` to ``path`` atomically (floats round-trip exactly).

        Returns:
            The path written.

        Raises:
            OSError: the file cannot be written.
        """
        return write_text_atomic(path, self.csv_text())

    def table(self) -> str:
        """A text table of the peak dynamic and static torques [N m], one row per (period, speed)."""
        posture = ", ".join(f"{math.degrees(angle):g}" for angle in self.posture)
        pitch = f"{self.model} pitch" + (
            f" (caster {self.caster_offset:g} m)" if self.model == "two_contact" else ""
        )
        lines = [
            f"peak torques on a sinusoidal floor: amplitude {self.amplitude * 1e3:g} mm, {pitch},",
            f"arm held at ({posture}) deg, {self.samples_per_period} samples per period [N m]",
            f"{'':23s}{'dynamic':^33s}  {'static (gravity at the tilt)':^30s}",
            f"{'period [m]':>10s} {'speed [m/s]':>11s} "
            + " ".join(f"{joint:>10s}" for joint in self.joints)
            + "  "
            + " ".join(f"{joint:>9s}" for joint in self.joints),
        ]
        for i, period in enumerate(self.periods.tolist()):
            for j, speed in enumerate(self.speeds.tolist()):
                dynamic = " ".join(f"{value:10.3e}" for value in self.dynamic[i, j])
                static = " ".join(f"{value:9.4f}" for value in self.static[i, j])
                lines.append(f"{period:10.4g} {speed:11.4g} {dynamic}  {static}")
        return "\n".join(lines)


def disturbance_study(
    periods: ArrayLike,
    speeds: ArrayLike,
    *,
    amplitude: float = 0.005,
    robot: RobotModel | None = None,
    posture: tuple[float, float, float] = DEFAULT_ARM_ANGLES,
    model: PitchModel = "two_contact",
    caster_offset: float | None = None,
    samples_per_period: int = 64,
) -> DisturbanceStudy:
    """Peak dynamic and static torques on the arm over a grid of floor periods and speeds.

    For each period P the floor is ``A sin(2 pi s / P)``, sampled at
    ``samples_per_period`` points over one period of travel; the arm is held at
    ``posture``. Costs about five RNEA calls per sample.

    Args:
        periods: floor periods P [m of travel], each > 0.
        speeds: travel speeds u [m/s], each > 0.
        amplitude: floor amplitude A [m], > 0.
        robot: the loaded robot; the default robot if None.
        posture: the held arm posture (theta2, theta3, theta4) [rad].
        model: the pitch model, ``"two_contact"`` (default) or ``"point_slope"``.
        caster_offset: c [m] for the two-contact model; the description's if None.
        samples_per_period: samples per period, an integer >= 8.

    Raises:
        ParameterError: an empty grid, a period, speed or amplitude not finite and
            > 0 (naming it), too few samples, or an unknown pitch model.
    """
    period_grid = check_grid("periods", periods, "m")
    speed_grid = check_grid("speeds", speeds, "m/s")
    amplitude = check_positive("amplitude", amplitude)
    if model not in ("two_contact", "point_slope"):
        raise ParameterError("model", model, "'two_contact' or 'point_slope'")
    integer = isinstance(samples_per_period, (int, np.integer)) and not isinstance(samples_per_period, bool)
    if not integer or samples_per_period < MIN_SAMPLES_PER_PERIOD:
        expected = f"an integer >= {MIN_SAMPLES_PER_PERIOD}"
        raise ParameterError("samples_per_period", samples_per_period, expected)
    robot = load_robot() if robot is None else robot
    offset = (
        float(robot.params["caster_offset"])
        if caster_offset is None
        else check_positive("caster_offset", caster_offset)
    )
    held = tuple(float(angle) for angle in posture)
    if len(held) != len(ARM_JOINTS):
        raise ParameterError("posture", posture, "3 angles (theta2, theta3, theta4) [rad]")

    n, n_speeds = int(samples_per_period), speed_grid.size
    shape = (period_grid.size, n_speeds, len(ARM_JOINTS))
    peaks = {quantity: np.empty(shape) for quantity in QUANTITIES}
    flat = robot.configuration(theta2=held[0], theta3=held[1], theta4=held[2])
    flat_gravity = disturbance_torques(robot, flat, np.zeros(robot.nv), np.zeros(robot.nv))
    flat_arm = flat_gravity.on(part="static")[0]
    phase = np.arange(n) / n
    for i, period in enumerate(period_grid.tolist()):
        s = np.tile(period * phase, n_speeds)  # speed-major: sample k of speed j at j * n + k
        motion = terrain_motion(
            robot,
            SineProfile(amplitude, period),
            s,
            np.repeat(speed_grid, n),
            posture=held,
            model=model,
            caster_offset=offset,
        )
        torques = disturbance_torques(robot, motion.q, motion.v, motion.a)
        for quantity in QUANTITIES:
            if quantity == "static_change":
                values = torques.on(part="static") - flat_arm
            else:
                values = torques.on(part=quantity)  # type: ignore[arg-type]  # a Part by QUANTITIES
            peaks[quantity][i] = np.abs(values).reshape(n_speeds, n, len(ARM_JOINTS)).max(axis=1)
    return DisturbanceStudy(
        periods=_read_only(period_grid.copy()),
        speeds=_read_only(speed_grid.copy()),
        amplitude=amplitude,
        model=model,
        caster_offset=offset,
        posture=(held[0], held[1], held[2]),
        samples_per_period=n,
        **{quantity: _read_only(values) for quantity, values in peaks.items()},
    )


def power_law_exponent(x: ArrayLike, y: ArrayLike) -> float:
    """The exponent p of the least-squares fit ``y = C x^p`` in log-log coordinates.

    Raises:
        ParameterError: fewer than two points, different lengths, or values not > 0.
    """
    xs, ys = np.asarray(x, dtype=np.float64).ravel(), np.asarray(y, dtype=np.float64).ravel()
    if xs.size < 2 or xs.size != ys.size:
        raise ParameterError("x", x, f"at least two points, as many as y ({ys.size})")
    for name, values in (("x", xs), ("y", ys)):
        if not (np.isfinite(values).all() and (values > 0.0).all()):
            raise ParameterError(name, values.tolist(), "finite values > 0")
    slope, _ = np.polyfit(np.log(xs), np.log(ys), 1)
    return float(slope)
