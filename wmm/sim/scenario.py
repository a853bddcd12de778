"""What to simulate: :class:`Scenario`, checked before anything runs, and the thesis's presets.

:func:`preset` builds the two runs of the thesis's chapter 4 (table 4-1, MODEL.md
section 8): ``"straight"``, a straight seam with phi_r(0) = 30 deg, and ``"arc"``,
a circle of radius 150 mm turning towards the torch side (right), both at
v_r = 0.1 m/s. The platform starts 15 deg off the seam's heading, the arm at
theta2 = theta3 = theta4 = 30 deg, and the seam starts 5 mm ahead in world x and 5
mm in world y of the torch, at its height.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Literal

from wmm.control.lyapunov import LyapunovGains
from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths.arc import ArcSeam
from wmm.paths.seam import Seam
from wmm.paths.straight import StraightSeam

Compensation = Literal["true", "estimated", "off"]
PRESETS = ("arc", "straight")


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run: the seam, the start, the clocks, the floor and the controller's options.

    Attributes:
        name: a short name for the record.
        seam: the seam to weld.
        start_pose: platform (x_c [m], y_c [m], phi [rad]) at t = 0.
        start_joints: (theta2, theta3, theta4) [rad] at t = 0.
        duration: simulated time [s].
        control_period: time between controller calls, the zero-order hold [s].
        integration_step: plant step [s]; must divide the control period.
        terrain: the floor, any object with ``height(s)``, ``slope(s)`` and
            ``curvature(s)`` over the distance travelled s [m]; None for flat ground.
        caster_offset: axle to caster contact distance [m], for the two-contact pitch.
        pitch_model: ``"two_contact"`` or ``"point_slope"`` (MODEL.md section 4).
        compensation: the terrain rates the controller is given: ``"true"`` (exact),
            ``"estimated"`` (from a tilt sensor; not implemented yet) or ``"off"``.
        saturate: clip wheel and arm rates to the description's velocity limits.
        gains: the Lyapunov gains (used when the simulator builds the controller).
        parameters: description parameters that differ from the defaults.
        max_joint_excursion: stop when an arm joint leaves its limits [rad] by more.
    """

    name: str
    seam: Seam
    start_pose: tuple[float, float, float]
    start_joints: tuple[float, float, float] = (math.radians(30.0),) * 3
    duration: float = 60.0
    control_period: float = 0.01
    integration_step: float = 0.001
    terrain: Any = None
    caster_offset: float = 0.20
    pitch_model: Literal["two_contact", "point_slope"] = "two_contact"
    compensation: Compensation = "true"
    saturate: bool = False
    gains: LyapunovGains = field(default_factory=LyapunovGains)
    parameters: Mapping[str, object] = field(default_factory=dict)
    max_joint_excursion: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", self.name, "a non-empty string")
        if not isinstance(self.seam, Seam):
            raise ParameterError("seam", self.seam, "a wmm.paths Seam")
        for name in ("start_pose", "start_joints"):
            values = _triple(name, getattr(self, name))
            checked = tuple(check_finite(f"{name}[{k}]", x) for k, x in enumerate(values))
            object.__setattr__(self, name, checked)
        for name in ("duration", "control_period", "integration_step", "caster_offset"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        ratio = self.control_period / self.integration_step
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ParameterError(
                "integration_step", self.integration_step,
                f"a step that divides the control period {self.control_period} s",
            )  # fmt: skip
        if self.terrain is not None and not all(
            callable(getattr(self.terrain, method, None)) for method in ("height", "slope", "curvature")
        ):
            expected = "None or an object with height(s), slope(s) and curvature(s)"
            raise ParameterError("terrain", self.terrain, expected)
        if self.pitch_model not in ("two_contact", "point_slope"):
            raise ParameterError("pitch_model", self.pitch_model, "'two_contact' or 'point_slope'")
        if self.compensation not in ("true", "off"):
            expected = "'true' or 'off' ('estimated' needs the tilt-sensor estimator, not yet in wmm)"
            raise ParameterError("compensation", self.compensation, expected)
        if not isinstance(self.gains, LyapunovGains):
            raise ParameterError("gains", self.gains, "a LyapunovGains")
        object.__setattr__(self, "saturate", bool(self.saturate))
        object.__setattr__(self, "parameters", dict(self.parameters))
        excursion = check_finite("max_joint_excursion", self.max_joint_excursion)
        if excursion < 0.0:
            raise ParameterError("max_joint_excursion", excursion, "an angle >= 0 [rad]")

    @property
    def substeps(self) -> int:
        """Integration steps per control period."""
        return round(self.control_period / self.integration_step)

    @property
    def control_steps(self) -> int:
        """Control periods in the run (the duration rounded to whole periods)."""
        return max(1, round(self.duration / self.control_period))

    def with_changes(self, **changes: object) -> Scenario:
        """A copy with some fields changed, checked again."""
        return replace(self, **changes)  # type: ignore[arg-type]


def _triple(name: str, value: Any) -> tuple[float, float, float]:
    try:
        items = tuple(value)
    except TypeError:
        raise ParameterError(name, value, "three numbers") from None
    if len(items) != 3:
        raise ParameterError(name, value, "three numbers")
    return items


def _as_any(value: object) -> Any:
    return value


def preset(name: str, *, robot: Any = None, **changes: object) -> Scenario:
    """The thesis's chapter 4 scenarios (table 4-1): ``"straight"`` or ``"arc"``.

    Args:
        name: ``"straight"`` (phi_r(0) = 30 deg) or ``"arc"`` (radius 0.15 m, turning right).
        robot: the :class:`~wmm.robot.model.RobotModel` whose torch sets the seam's
            start; loaded with ``changes["parameters"]`` (or the defaults) if None.
        **changes: Scenario fields to change (``duration=30.0``, ``saturate=True``, ...).

    Raises:
        ParameterError: an unknown preset name or a bad field.
    """
    from wmm.robot.model import load_robot
    from wmm.robot.state import RobotState

    if name not in PRESETS:
        raise ParameterError("name", name, "one of " + ", ".join(PRESETS))
    parameters = dict(_as_any(changes.get("parameters", {}) or {}))
    model = robot if robot is not None else load_robot(**parameters)
    seam_heading = math.radians(30.0)
    pose = (0.0, 0.0, seam_heading - math.radians(15.0))
    joints: tuple[float, ...] = tuple(_as_any(changes.get("start_joints", (math.radians(30.0),) * 3)))
    q = model.configuration(x=pose[0], y=pose[1], phi=pose[2],
                            theta2=joints[0], theta3=joints[1], theta4=joints[2])
    torch = RobotState(model, q).torch_position
    start = torch + (0.005, 0.005, 0.0)
    speed = 0.1
    seam: Seam
    if name == "straight":
        seam = StraightSeam(start, seam_heading, speed)
    else:
        side = "right" if model.params["torch_side"] == "right" else "left"
        seam = ArcSeam(start, seam_heading, 0.15, speed, turn=side)
    fields: dict[str, Any] = {"name": name, "seam": seam, "start_pose": pose, "start_joints": joints}
    fields.update(changes)
    return Scenario(**fields)
