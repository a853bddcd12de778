"""What a sweep can vary: :data:`PARAMETERS`, with units and defaults, and the scenario each set gives.

Every run of a sweep is a full set of these values (the defaults, then the sweep's
fixed values, then its swept ones). :func:`build_scenario` turns a set into a
:class:`~wmm.sim.Scenario` the way :func:`wmm.sim.preset` builds the thesis's runs
(table 4-1), but with the start's deviations as parameters:

- the platform starts at the origin with heading ``phi_r(0) - heading_offset``,
  the arm at theta2 = theta3 = theta4 = 30 deg; on a floor (:mod:`wmm.sweep.floors`)
  at the start's virtual joints, with theta4 = 30 deg - theta1(0) (link 4 level),
  as :func:`wmm.sim.preset` starts on a floor;
- the seam starts ``position_offset`` away from the torch tip, horizontally, in the
  direction ``position_direction`` measured from the seam's heading (0: ahead along
  the seam, pi/2: to its left), at the tip's height; the seam's heading is 30 deg.

The defaults reproduce the thesis's start (``preset("straight")``): 5 mm in world x
and 5 mm in world y, i.e. 7.07 mm at 45 deg in the world, 15 deg from the seam's
heading; and 15 deg of heading. With ``compensation`` ``"estimated"`` the tilt sensor
has the calibration's residual bias (``tilt_bias``, by default that of ``wmm simulate``)
and its noise seeded by the run's seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from wmm.control.controller import Controller
from wmm.control.factory import CONTROLLERS, make_controller
from wmm.control.lyapunov import LyapunovGains
from wmm.exceptions import ParameterError, check_finite
from wmm.paths.arc import ArcSeam
from wmm.paths.seam import Seam
from wmm.paths.straight import StraightSeam
from wmm.robot.model import load_robot
from wmm.robot.state import RobotState
from wmm.sensors.tilt import TiltSensor
from wmm.sim.plant import Plant
from wmm.sim.scenario import Scenario
from wmm.sim.stages.terrain_observer import DEFAULT_TILT_BIAS
from wmm.sweep.floors import FLOOR_KINDS, ISO_CLASSES, build_floor
from wmm.weld.procedure import default_procedure

Value = float | str

#: The seam's heading at its start, as in the thesis's straight run [rad].
SEAM_HEADING = math.radians(30.0)
#: The arm's start, theta2 = theta3 = theta4 [rad] (table 4-1).
START_JOINTS = (math.radians(30.0),) * 3


@dataclass(frozen=True)
class SweepParameter:
    """One parameter a sweep can vary or fix.

    Attributes:
        name: its name in sweeps and tables.
        default: its value when a sweep neither varies nor fixes it.
        unit: SI unit, or ``"-"``.
        description: what it is, in words.
        choices: the allowed words for a categorical parameter; empty for a number.
        minimum: smallest allowed number (inclusive), or None.
        positive: the number must be > 0.
    """

    name: str
    default: Value
    unit: str
    description: str
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    positive: bool = False

    def check(self, value: object) -> Value:
        """``value`` as this parameter's type (a float, or one of the choices).

        Raises:
            ParameterError: a word not among the choices, or a number out of range.
        """
        if self.choices:
            if not isinstance(value, str) or value not in self.choices:
                raise ParameterError(self.name, value, "one of " + ", ".join(self.choices))
            return value
        if isinstance(value, (bool, str)):
            raise ParameterError(self.name, value, f"a number [{self.unit}]")
        number = check_finite(self.name, value)
        if self.positive and number <= 0.0:
            raise ParameterError(self.name, value, f"a finite number > 0 [{self.unit}]")
        if self.minimum is not None and number < self.minimum:
            raise ParameterError(self.name, value, f"a finite number >= {self.minimum:g} [{self.unit}]")
        return number


def _parameters(*items: SweepParameter) -> Mapping[str, SweepParameter]:
    return MappingProxyType({item.name: item for item in items})


#: The parameters, by name, in the order a run's values are stored.
PARAMETERS: Mapping[str, SweepParameter] = _parameters(
    SweepParameter("seam", "straight", "-", "the seam: a straight line or the 150 mm arc",
                   choices=("straight", "arc")),
    SweepParameter("controller", "lyapunov", "-",
                   "the thesis's law (2.21), the QP controller, or its lever-arm-aware mode",
                   choices=CONTROLLERS),
    SweepParameter("position_offset", 0.005 * math.sqrt(2.0), "m",
                   "distance from the torch tip to the seam's start at t = 0", minimum=0.0),
    SweepParameter("position_direction", math.radians(15.0), "rad",
                   "direction of that offset from the seam's heading, counter-clockwise"),
    SweepParameter("heading_offset", math.radians(15.0), "rad", "phi_r(0) - phi(0)"),
    SweepParameter("k1", 3.0, "1/s", "along-track gain (2.21)", positive=True),
    SweepParameter("k2", 100.0, "1/m^2", "lateral gain of the turn rate (2.21)", positive=True),
    SweepParameter("k3", 5.0, "1/s", "vertical gain (2.21)", positive=True),
    SweepParameter("k4", 3.0, "1/s", "heading gain (2.21)", positive=True),
    SweepParameter("k5", 1.0, "-", "arm-reach gain (2.21)", positive=True),
    SweepParameter("speed", 0.1, "m/s", "welding speed v_r", positive=True),
    SweepParameter("arc_radius", 0.15, "m", "radius of the arc seam", positive=True),
    SweepParameter("terrain", "sine", "-", "the floor's kind (wmm.sweep.floors); a sine of amplitude 0: flat",
                   choices=FLOOR_KINDS),
    SweepParameter("terrain_amplitude", 0.0, "m", "amplitude of a sinusoidal floor (0: flat)", minimum=0.0),
    SweepParameter("terrain_period", 0.5, "m", "period of the floor, in travel", positive=True),
    SweepParameter("terrain_class", "A", "-", "ISO 8608 class of an iso8608 floor", choices=ISO_CLASSES),
    SweepParameter("terrain_seed", 1.0, "-", "seed of an iso8608 floor's phases (an integer)", minimum=0.0),
    SweepParameter("terrain_height", 0.002, "m", "rise of a step floor (negative: down)"),
    SweepParameter("terrain_position", 0.5, "m", "a step's centre or a ramp's foot, in travel"),
    SweepParameter("terrain_angle", math.radians(2.0), "rad", "slope of a ramp floor's climb"),
    SweepParameter("terrain_length", 1.0, "m", "length of a ramp floor's climb, in travel", positive=True),
    SweepParameter("compensation", "true", "-", "floor the controller is given: true, estimated, none",
                   choices=("true", "estimated", "off")),
    SweepParameter("estimator", "observer", "-", "the floor's estimator with compensation estimated",
                   choices=("observer", "chord", "integrating")),
    SweepParameter("height_sensor", "none", "-", "the observer's torch height sensor",
                   choices=("none", "through-arc", "laser")),
    SweepParameter("tilt_bias", DEFAULT_TILT_BIAS, "rad",
                   "the tilt sensor's bias with compensation estimated (default: the residual)"),
    SweepParameter("saturate", "off", "-", "clip wheel and arm rates to their limits", choices=("off", "on")),
    SweepParameter("duration", 60.0, "s", "simulated time", positive=True),
    SweepParameter("control_period", 0.01, "s", "controller period (zero-order hold)", positive=True),
    SweepParameter("integration_step", 0.001, "s", "plant step; divides the control period", positive=True),
    SweepParameter("weave_pattern", "sine", "-", "the welding procedure's weave, when its amplitude is > 0",
                   choices=("sine", "triangle", "zigzag")),
    SweepParameter("weave_amplitude", 0.0, "m", "the weave's amplitude (0: no weave)", minimum=0.0),
    SweepParameter("weave_frequency", 1.0, "Hz", "the weave's frequency", positive=True),
    SweepParameter("lateral_tolerance", 0.001, "m", "the procedure's band on the lateral error, +-",
                   positive=True),
    SweepParameter("ctwd_tolerance", 0.002, "m", "the procedure's band on the CTWD error, +-", positive=True),
)  # fmt: skip


def check_name(name: str) -> SweepParameter:
    """The parameter called ``name``.

    Raises:
        ParameterError: an unknown name; the message lists the known ones.
    """
    try:
        return PARAMETERS[name]
    except (KeyError, TypeError):
        raise ParameterError("parameter", name, "one of " + ", ".join(PARAMETERS)) from None


def full_values(*layers: Mapping[str, object]) -> dict[str, Value]:
    """Every parameter's value: the defaults overlaid by ``layers`` in turn, each value checked.

    Raises:
        ParameterError: an unknown name or a bad value.
    """
    values: dict[str, Value] = {name: item.default for name, item in PARAMETERS.items()}
    for layer in layers:
        for name, value in layer.items():
            values[name] = check_name(name).check(value)
    return values


def build_scenario(values: Mapping[str, Value], *, name: str = "sweep", seed: int = 0) -> Scenario:
    """The :class:`~wmm.sim.Scenario` of a full set of values (see the module's docstring).

    Args:
        values: every parameter of :data:`PARAMETERS` (as :func:`full_values` gives).
        name: the scenario's name.
        seed: seeds the tilt sensor's noise when ``compensation`` is ``"estimated"``.

    Raises:
        ParameterError: a bad value (also those the scenario itself refuses).
    """
    v = full_values(values)
    robot = load_robot()
    pose = (0.0, 0.0, SEAM_HEADING - float(v["heading_offset"]))
    terrain = build_floor(v)
    d0, theta1 = (0.0, 0.0) if terrain is None else Plant(robot, terrain).terrain_joints(0.0)
    joints = (START_JOINTS[0], START_JOINTS[1], START_JOINTS[2] - theta1)  # link 4 level, as the presets
    q = robot.configuration(x=pose[0], y=pose[1], phi=pose[2], d0=d0, theta1=theta1, theta2=joints[0],
                            theta3=joints[1], theta4=joints[2])  # fmt: skip
    torch = RobotState(robot, q).torch_position
    offset, direction = float(v["position_offset"]), SEAM_HEADING + float(v["position_direction"])
    start = torch + (offset * math.cos(direction), offset * math.sin(direction), 0.0)
    speed = float(v["speed"])
    seam: Seam
    if v["seam"] == "straight":
        seam = StraightSeam(start, SEAM_HEADING, speed)
    else:
        side = "right" if robot.params["torch_side"] == "right" else "left"
        seam = ArcSeam(start, SEAM_HEADING, float(v["arc_radius"]), speed, turn=side)
    gains = LyapunovGains(*(float(v[k]) for k in ("k1", "k2", "k3", "k4", "k5")))
    weave: dict[str, object] = {"weave.pattern": "none", "weave.amplitude": 0.0, "weave.frequency": 0.0}
    if float(v["weave_amplitude"]) > 0.0:
        weave = {"weave.pattern": v["weave_pattern"], "weave.amplitude": float(v["weave_amplitude"]),
                 "weave.frequency": float(v["weave_frequency"])}  # fmt: skip
    procedure = default_procedure(speed).with_changes(
        **weave,
        **{"tolerance.lateral": float(v["lateral_tolerance"]), "tolerance.ctwd": float(v["ctwd_tolerance"])},
    )
    return Scenario(
        name=name,
        seam=seam,
        start_pose=pose,
        start_joints=joints,
        duration=float(v["duration"]),
        control_period=float(v["control_period"]),
        integration_step=float(v["integration_step"]),
        terrain=terrain,
        compensation=str(v["compensation"]),  # type: ignore[arg-type]  # checked against the choices
        estimator=str(v["estimator"]),  # type: ignore[arg-type]  # checked against the choices
        height_sensor=str(v["height_sensor"]),  # type: ignore[arg-type]  # checked against the choices
        tilt_sensor=TiltSensor(
            sample_period=float(v["control_period"]), bias=float(v["tilt_bias"]), seed=seed
        )
        if v["compensation"] == "estimated"
        else None,
        saturate=v["saturate"] == "on",
        gains=gains,
        procedure=procedure,
    )


def build_controller(values: Mapping[str, Value], scenario: Scenario) -> Controller:
    """The controller ``values["controller"]`` names, set up for ``scenario``.

    The QP controller is imported only when asked for.
    """
    return make_controller(str(values.get("controller", "lyapunov")), scenario)
