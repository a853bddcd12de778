"""What to simulate: :class:`Scenario`, checked before anything runs, and the thesis's presets.

:func:`preset` builds the two runs of the thesis's chapter 4 (table 4-1, MODEL.md
section 8): ``"straight"``, a straight seam with phi_r(0) = 30 deg, and ``"arc"``,
a circle of radius 150 mm turning towards the torch side (right), both at
v_r = 0.1 m/s. The platform starts 15 deg off the seam's heading, the arm at
theta2 = theta3 = theta4 = 30 deg, and the seam starts 5 mm ahead in world x and 5
mm in world y of the torch, at its height. ``"terrain"`` is ``"straight"`` over a
sinusoidal floor of 5 mm amplitude and 0.5 m period (:data:`TERRAIN_PRESET_SPEC`).
On a floor (any preset given a ``terrain``) the torch is taken at the start's
virtual joints, and, unless ``start_joints`` is given, theta4 is set to keep link 4
level over the start's pitch (``theta4 = 30 deg - theta1(0)``).

With another arm mounted (``arm="ur5"``, or an
:class:`~wmm.description.compose.ArmMount`), the arm starts at the robot's start
posture (:attr:`~wmm.robot.model.RobotModel.start_posture`: the torch beside the
platform on the torch side, pointing down towards the wall), over any floor.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal

from wmm.control.lyapunov import LyapunovGains
from wmm.exceptions import ParameterError, check_finite, check_positive
from wmm.paths.arc import ArcSeam
from wmm.paths.polyline import corner_seam
from wmm.paths.seam import Seam
from wmm.paths.straight import StraightSeam
from wmm.sensors.laser_scanner import LaserScanner
from wmm.sensors.tilt import TiltSensor
from wmm.terrain.profile import TerrainProfile
from wmm.weld.procedure import WeldingProcedure

if TYPE_CHECKING:
    from wmm.description.compose import ArmMount

Compensation = Literal["true", "estimated", "off"]
Estimator = Literal["observer", "chord", "integrating"]
HeightSensor = Literal["none", "through-arc", "laser"]
FloorBehind = Literal["flat", "known"]
SeamSensor = Literal["ideal", "laser", "none", "rollers"]
PRESETS = ("arc", "corner", "straight", "terrain")
#: The ``corner`` preset: 1 m, a 90 deg turn towards the torch side with this fillet
#: radius [m], then 6 m (a 60 s run stays on the seam).
CORNER_LEGS = (1.0, 6.0)
CORNER_RADIUS = 0.02
#: Default wavenumber of the trackers of the estimated d0 and theta1 over the travel
#: [rad/m]: a 52 mm wavelength, 1.9 Hz at 0.1 m/s (MODEL.md section 4's floor is 12.6 rad/m).
DEFAULT_TRACKING_WAVENUMBER = 120.0
#: Default width of the centred mean through which the chord estimator reads its past [m].
DEFAULT_CHORD_WINDOW = 0.02
#: The ``terrain`` preset's floor: a sinusoid of 5 mm amplitude and 0.5 m period (of travel).
TERRAIN_PRESET_SPEC = "sine:amplitude=0.005,period=0.5"


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run: the seam, the start, the clocks, the floor and the controller's options.

    Attributes:
        name: a short name for the record.
        seam: the seam to weld.
        start_pose: platform (x_c [m], y_c [m], phi [rad]) at t = 0.
        start_joints: (theta2, theta3, theta4) [rad] at t = 0; with another arm, its
            joints in the order of the robot's ``arm_joints``.
        duration: simulated time [s].
        control_period: time between controller calls, the zero-order hold [s].
        integration_step: plant step [s]; must divide the control period.
        terrain: the floor, any object with ``height(s)``, ``slope(s)`` and
            ``curvature(s)`` over the distance travelled s [m]; None for flat ground.
        caster_offset: axle to caster contact distance [m], for the two-contact pitch.
        pitch_model: ``"two_contact"`` or ``"point_slope"`` (MODEL.md section 4).
        compensation: the terrain rates the controller is given (see
            :mod:`wmm.sim.terrain_feed`): ``"true"`` (the true floor's, at the speed
            being commanded), ``"estimated"`` (a tilt sensor and an estimator) or
            ``"off"`` (zero).
        estimator: with ``"estimated"``: ``"observer"`` (the Kalman filter of
            :mod:`wmm.estimation.observer`, fusing the tilt, an IMU, the odometry and
            the torch height sensor; the default), ``"chord"`` (inverts the
            two-contact pitch) or ``"integrating"`` (the thesis's 2.4).
        floor_behind: what the chord estimator assumes of the floor under the
            platform at the start, on [-c, 0]: ``"flat"`` (no relief: straight
            along the first tilt reading, through the height the torch gives) or
            ``"known"`` (an oracle: the scenario's terrain, which must then be a
            TerrainProfile).
        tilt_sensor: the pitch sensor of ``"estimated"``, read every control period
            (copied and reset for each run); None for a default
            :class:`~wmm.sensors.tilt.TiltSensor` sampling at the control period.
        height_sensor: the observer's torch height sensor: ``"none"`` (the default),
            ``"through-arc"`` (:class:`~wmm.sensors.through_arc.ThroughArcSensor`) or
            ``"laser"`` (:class:`~wmm.sensors.laser_height.LaserHeightSensor`); accepted in
            every compensation mode, used by the observer.
        imu: the observer's :class:`~wmm.sensors.imu.Imu` (copied and reset for
            each run); None for the default ADIS16470-class unit at the control period.
        slope_walk: the observer's prior of the floor's roughness, the intensity of its
            slope's random walk [rad/sqrt(m)], > 0; None for the observer's default
            (:class:`~wmm.estimation.ObserverSettings`, 0.1). A floor known to be rough
            (waves of a few mm over 0.1 m) wants more (0.3 to 1), a smooth one less.
        tracking_wavenumber: double pole of the trackers that turn the estimated
            d0 and theta1 into their gradient over s [rad/m] (:mod:`wmm.terrain.tracker`).
        chord_window: width of the centred mean through which the chord estimator
            reads the height a chord back [m], in (0, c); None to interpolate (its
            noise then grows as a random walk).
        saturate: clip wheel and arm rates to the description's velocity limits.
        gains: the Lyapunov gains (used when the simulator builds the controller).
        parameters: description parameters that differ from the defaults.
        arm: None for the thesis's arm, or the arm mounted instead (an
            :class:`~wmm.description.compose.ArmMount`; a name or file is wrapped in one).
        max_joint_excursion: stop when an arm joint leaves its limits [rad] by more.
        drawing: the seam as drawn, what the controller plans with, when ``seam`` (the
            true seam, which the plant welds and the record's ``ref_*`` columns hold)
            departs from it (a :class:`~wmm.paths.DeviatedSeam`); None: drawn exactly.
        seam_sensor: how the controller knows the seam (:mod:`wmm.sim.stages.seam`):
            ``"ideal"`` (the true seam), ``"none"`` (the drawing), ``"rollers"`` (the
            thesis's sensor) or ``"laser"`` (a line scanner ahead of the torch).
        laser_scanner: the ``"laser"`` sensor's scanner (copied and reset for each run);
            None for a default :class:`~wmm.sensors.LaserScanner`.
        procedure: the welding procedure the run welds to (its arc on and weave) and is
            judged against (``summary["weld"]``); None for
            :func:`wmm.weld.default_procedure` at the seam's speed.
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
    estimator: Estimator = "observer"
    floor_behind: FloorBehind = "flat"
    tilt_sensor: TiltSensor | None = None
    height_sensor: HeightSensor = "none"
    imu: Any = None
    slope_walk: float | None = None
    tracking_wavenumber: float = DEFAULT_TRACKING_WAVENUMBER
    chord_window: float | None = DEFAULT_CHORD_WINDOW
    saturate: bool = False
    gains: LyapunovGains = field(default_factory=LyapunovGains)
    parameters: Mapping[str, object] = field(default_factory=dict)
    max_joint_excursion: float = 0.0
    arm: ArmMount | str | None = None
    drawing: Seam | None = None
    seam_sensor: SeamSensor = "ideal"
    laser_scanner: LaserScanner | None = None
    procedure: WeldingProcedure | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", self.name, "a non-empty string")
        if not isinstance(self.seam, Seam):
            raise ParameterError("seam", self.seam, "a wmm.paths Seam")
        if self.drawing is not None and not isinstance(self.drawing, Seam):
            raise ParameterError("drawing", self.drawing, "None or a wmm.paths Seam (the seam as drawn)")
        if self.seam_sensor not in ("ideal", "laser", "none", "rollers"):
            raise ParameterError("seam_sensor", self.seam_sensor, "one of ideal, laser, none, rollers")
        if self.laser_scanner is not None and not isinstance(self.laser_scanner, LaserScanner):
            raise ParameterError("laser_scanner", self.laser_scanner, "None or a wmm.sensors LaserScanner")
        if self.arm is not None:
            from wmm.description.compose import ArmMount

            if not isinstance(self.arm, ArmMount):
                object.__setattr__(self, "arm", ArmMount(str(self.arm)))
        for name in ("start_pose", "start_joints"):
            thesis = name == "start_pose" or self.arm is None
            values = _triple(name, getattr(self, name)) if thesis else _numbers(name, getattr(self, name))
            checked = tuple(check_finite(f"{name}[{k}]", x) for k, x in enumerate(values))
            object.__setattr__(self, name, checked)
        for name in ("duration", "control_period", "integration_step", "caster_offset"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.control_period > self.duration:
            raise ParameterError(
                "control_period", self.control_period, f"at most the duration, {self.duration} s"
            )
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
        if self.compensation not in ("true", "estimated", "off"):
            raise ParameterError("compensation", self.compensation, "'true', 'estimated' or 'off'")
        if self.estimator not in ("observer", "chord", "integrating"):
            raise ParameterError("estimator", self.estimator, "'observer', 'chord' or 'integrating'")
        if self.height_sensor not in ("none", "through-arc", "laser"):
            raise ParameterError("height_sensor", self.height_sensor, "'none', 'through-arc' or 'laser'")
        if self.slope_walk is not None:
            object.__setattr__(self, "slope_walk", check_positive("slope_walk", self.slope_walk))
        from wmm.sensors.imu import Imu

        if self.imu is not None and not isinstance(self.imu, Imu):
            raise ParameterError("imu", self.imu, "a wmm.sensors Imu or None")
        if self.floor_behind not in ("flat", "known"):
            raise ParameterError("floor_behind", self.floor_behind, "'flat' or 'known'")
        if self.floor_behind == "known" and not isinstance(self.terrain, TerrainProfile | None):
            raise ParameterError("terrain", self.terrain, "a TerrainProfile when floor_behind='known'")
        if self.tilt_sensor is not None and not isinstance(self.tilt_sensor, TiltSensor):
            raise ParameterError("tilt_sensor", self.tilt_sensor, "a wmm.sensors TiltSensor or None")
        object.__setattr__(
            self, "tracking_wavenumber", check_positive("tracking_wavenumber", self.tracking_wavenumber)
        )
        if self.chord_window is not None:
            window = check_positive("chord_window", self.chord_window)
            if window >= self.caster_offset:
                expected = f"a width below the caster offset {self.caster_offset} m"
                raise ParameterError("chord_window", window, expected)
            object.__setattr__(self, "chord_window", window)
        if not isinstance(self.gains, LyapunovGains):
            raise ParameterError("gains", self.gains, "a LyapunovGains")
        object.__setattr__(self, "saturate", bool(self.saturate))
        object.__setattr__(self, "parameters", dict(self.parameters))
        if self.procedure is not None and not isinstance(self.procedure, WeldingProcedure):
            raise ParameterError("procedure", self.procedure, "a wmm.weld WeldingProcedure or None")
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

    @property
    def drawn_seam(self) -> Seam:
        """The seam as drawn: ``drawing``, or ``seam`` when it is drawn exactly."""
        return self.drawing if self.drawing is not None else self.seam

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


def _numbers(name: str, value: Any) -> tuple[Any, ...]:
    try:
        items = tuple(value)
    except TypeError:
        raise ParameterError(name, value, "one number per arm joint") from None
    if not items:
        raise ParameterError(name, value, "one number per arm joint")
    return items


def _as_any(value: object) -> Any:
    return value


def preset(name: str, *, robot: Any = None, **changes: object) -> Scenario:
    """The thesis's chapter 4 scenarios (table 4-1): ``"straight"``, ``"arc"``; ``"terrain"``, ``"corner"``.

    Args:
        name: ``"straight"`` (phi_r(0) = 30 deg), ``"arc"`` (radius 0.15 m, turning
            right), ``"corner"`` (:data:`CORNER_LEGS` with a 90 deg turn of
            :data:`CORNER_RADIUS` towards the torch side) or ``"terrain"``
            (``"straight"`` over :data:`TERRAIN_PRESET_SPEC`,
            unless ``terrain`` is given).
        robot: the :class:`~wmm.robot.model.RobotModel` whose torch sets the seam's
            start; loaded with ``changes["parameters"]`` (or the defaults) and
            ``changes["arm"]`` if None.
        **changes: Scenario fields to change (``duration=30.0``, ``saturate=True``,
            ``arm="ur5"``, ...).

    Raises:
        ParameterError: an unknown preset name or a bad field.
    """
    from wmm.robot.model import load_robot
    from wmm.robot.state import RobotState
    from wmm.sim.plant import Plant
    from wmm.terrain.spec import parse_terrain_spec

    if name not in PRESETS:
        raise ParameterError("name", name, "one of " + ", ".join(PRESETS))
    changes = dict(changes)
    if name == "terrain" and changes.get("terrain") is None:
        changes["terrain"] = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    parameters = dict(_as_any(changes.get("parameters", {}) or {}))
    if robot is not None and changes.get("arm") is None:
        changes["arm"] = robot.arm
    model = robot if robot is not None else load_robot(arm=_as_any(changes.get("arm")), **parameters)
    changes["arm"] = model.arm
    seam_heading = math.radians(30.0)
    pose = (0.0, 0.0, seam_heading - math.radians(15.0))
    d0, theta1 = 0.0, 0.0
    if all(callable(getattr(changes.get("terrain"), m, None)) for m in ("height", "slope", "curvature")):
        # the start's virtual joints, as simulate() sets them
        floor = Plant(
            model,
            changes["terrain"],
            caster_offset=float(_as_any(changes.get("caster_offset", 0.20))),
            pitch_model=str(changes.get("pitch_model", "two_contact")),
        )
        d0, theta1 = floor.terrain_joints(0.0)
    level: tuple[float, ...] = (math.radians(30.0), math.radians(30.0), math.radians(30.0) - theta1)
    if not model.is_thesis_arm:
        level = model.start_posture
    joints: tuple[float, ...] = tuple(_as_any(changes.get("start_joints", level)))
    changes["start_joints"] = joints
    if model.is_thesis_arm:
        q = model.configuration(
            x=pose[0],
            y=pose[1],
            phi=pose[2],
            d0=d0,
            theta1=theta1,
            theta2=joints[0],
            theta3=joints[1],
            theta4=joints[2],
        )
    else:
        q = model.configuration(x=pose[0], y=pose[1], phi=pose[2], d0=d0, theta1=theta1, arm=joints)
    torch = RobotState(model, q).torch_position
    start = torch + (0.005, 0.005, 0.0)
    speed = 0.1
    seam: Seam
    if name in ("straight", "terrain"):
        seam = StraightSeam(start, seam_heading, speed)
    elif name == "corner":
        side = "right" if model.params["torch_side"] == "right" else "left"
        seam = corner_seam(start, seam_heading, CORNER_LEGS, CORNER_RADIUS, speed, turn=side)
    else:
        side = "right" if model.params["torch_side"] == "right" else "left"
        seam = ArcSeam(start, seam_heading, 0.15, speed, turn=side)
    fields: dict[str, Any] = {"name": name, "seam": seam, "start_pose": pose, "start_joints": joints}
    fields.update(changes)
    return Scenario(**fields)
