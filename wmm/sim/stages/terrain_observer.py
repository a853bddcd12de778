"""The floor as the platform's sensors estimate it: :class:`ObserverStage`, the default ``estimated`` mode.

A sensing stage around :class:`~wmm.estimation.observer.TerrainObserver`. At each
control instant it reads, from the truth, only what its sensors see: the tilt
sensor the true pitch, the IMU the pitch rate and the specific force at C (the
floor's curvature times the speed squared, and the mean acceleration of the
period), the odometry the travel, and the torch height sensor, if any, the
torch's height above the seam. The observer's estimate is what the controller
is given: ``belief.terrain_joints`` (its d0 and theta1, from which the kernel
builds the controller's state, so its e3 and the terrain's Jacobian columns),
the rates at the last period's speed and the gradient over the travel, and
their standard deviations.

The one fact given about the floor is the torch's height at t = 0 (the welder
sets the torch on the seam): the torch tip's true height then, with the arm's
joints, is the observer's :meth:`~wmm.estimation.observer.TerrainObserver.start`.
The stage stops the run (a ``WmmError``, which the kernel turns into a
``SimulationError``) when the estimate is no longer usable.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from collections.abc import Mapping

import numpy as np

from wmm.estimation.floor_estimate import SENSORS, FloorEstimate
from wmm.estimation.observer import TerrainObserver
from wmm.estimation.observer_settings import RESIDUAL_TILT_BIAS, ObserverSettings
from wmm.exceptions import WmmError
from wmm.robot.state import RobotState
from wmm.sensors.height_sensor import TorchHeightSensor
from wmm.sensors.imu import Imu
from wmm.sensors.laser_height import LaserHeightSensor
from wmm.sensors.through_arc import ThroughArcSensor
from wmm.sensors.tilt import TiltSensor
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.plant import Plant
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Stage
from wmm.sim.stages.terrain import METADATA_KEYS, SETTLE_TIME, summarize_floor
from wmm.sim.start_fact import StartFact, torch_in_platform
from wmm.sim.truth import Truth

#: The default tilt sensor's bias: the calibration's residual, 0.004 deg, its sign drawn from seed 0.
DEFAULT_TILT_BIAS = RESIDUAL_TILT_BIAS * (1.0 if np.random.default_rng(0).random() < 0.5 else -1.0)
#: Values of the sensor flag columns.
USED, MISSING, REFUSED = 1.0, 0.0, -1.0


def _floor_felt(plant: Plant, s: float) -> tuple[float, float, float, float]:
    """What the platform's sensors feel of the true floor at travel ``s`` [m].

    The same values as ``plant.terrain_joints`` and ``plant.terrain_gradient`` (the
    pitch [rad], dd0/ds [-], dtheta1/ds [rad/m]) and the floor's curvature [1/m],
    from three evaluations of the profile at the axle and the caster together
    instead of ten one by one.
    """
    floor = plant.terrain
    if floor is None:
        return 0.0, 0.0, 0.0, 0.0
    c = plant.caster_offset
    contacts = np.array([s, s - c])
    (height, height_c), (slope, slope_c) = floor.height(contacts).tolist(), floor.slope(contacts).tolist()
    curvature = float(floor.curvature(s))
    if plant.two_contact:
        u, u_s = (height - height_c) / c, (slope - slope_c) / c
    else:
        u, u_s = slope, curvature
    return -math.atan(u), slope, -u_s / (1.0 + u * u), curvature


def make_height_sensor(name: str, period: float, seed: int) -> TorchHeightSensor | None:
    """The torch height sensor named by ``--height-sensor``: none, through-arc or laser."""
    if name == "through-arc":
        return ThroughArcSensor(seed=seed)
    if name == "laser":
        return LaserHeightSensor(sample_period=max(period, 0.01), seed=seed)
    return None


class ObserverStage(Stage):
    """The terrain observer as the controller's only knowledge of the floor.

    Args:
        scenario: gives the tilt sensor, the IMU, the torch height sensor and the caster offset.
    """

    name = "terrain observer"
    columns = (
        Column("believed_e3", "m", "e3 as the controller computed it, from the believed floor"),
        Column("d0_std", "m", "the observer's standard deviation of d0"),
        Column("theta1_std", "rad", "the observer's standard deviation of theta1"),
        Column("tilt_bias_est", "rad", "the observer's estimate of the tilt sensor's bias"),
        *(Column(f"{n}_used", "-", f"{n}: 1 fused, 0 no reading this sample (a dropout; the height "
                 "between its samples), -1 refused, nan none fitted") for n in SENSORS),
    )  # fmt: skip

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        period = scenario.control_period
        tilt = scenario.tilt_sensor
        self.tilt = (
            TiltSensor(sample_period=period, bias=DEFAULT_TILT_BIAS) if tilt is None else copy.deepcopy(tilt)
        )
        imu = getattr(scenario, "imu", None)
        self.imu = Imu(sample_period=period, seed=1) if imu is None else copy.deepcopy(imu)
        self.height = make_height_sensor(getattr(scenario, "height_sensor", "none"), period, seed=2)
        prior = {} if scenario.slope_walk is None else {"slope_walk": scenario.slope_walk}
        self.settings = ObserverSettings.for_sensors(
            self.tilt, self.imu, self.height, caster_offset=scenario.caster_offset, **prior
        )
        self.observer = TerrainObserver(self.settings)
        self._belief: Belief | None = None
        self._scratch: RobotState | None = None
        self._estimate: FloorEstimate | None = None
        self._height_fed = False

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Reseed the sensors and start the observer on the torch's height at t = 0."""
        for sensor in (self.tilt, self.imu, self.height):
            if sensor is not None:
                sensor.reset()
        self.observer.reset()
        self._belief = belief
        self._scratch = RobotState(truth.state.robot)
        self._time, self._s, self._speed = truth.time, truth.s, truth.v
        fact = StartFact(float(truth.state.torch_xyz()[2]), self._torch_in_platform(truth, belief))
        self.observer.start(fact.torch_height, fact.torch_in_platform)
        self._estimate = None
        self._arm_past: deque[tuple[float, tuple[float, float]]] = deque()  # (t [s], (p_x, p_z) [m])
        self._write(belief, truth.v)

    def _torch_in_platform(self, truth: Truth, belief: Belief) -> tuple[float, float]:
        """(p_x, p_z) of the torch tip in the platform frame at C, from the (measured) arm joints [m]."""
        return torch_in_platform(truth, belief, self._scratch)

    def sense(self, truth: Truth, belief: Belief) -> None:
        """Read the sensors at a control instant, update the observer, write the belief (held between)."""
        if not truth.sample:
            self._write(belief, truth.v)
            return
        dt, ds = truth.time - self._time, truth.s - self._s
        self._time, self._s = truth.time, truth.s
        accel = 0.0 if dt <= 0.0 else (truth.v - self._speed) / dt  # the period's mean acceleration
        self._speed = truth.v
        theta1, d0_s, theta1_s, curvature = _floor_felt(truth.plant, truth.s)
        tilt = self.tilt.measure(theta1, dt)
        imu = self.imu.measure(
            pitch_rate=theta1_s * truth.v,
            pitch=theta1,
            a_forward=accel,
            a_up=curvature * truth.v**2 + d0_s * accel,
            dt=dt,
        )
        height = math.nan
        torch = (0.0, 0.0)
        self._height_fed = False
        if self.height is not None:
            above = truth.state.torch_xyz()[2] - float(truth.reference.position[2])
            reading = self.height.measure(above, dt)
            # the reading is a latency old: so is the arm that placed the torch
            self._arm_past.append((truth.time, self._torch_in_platform(truth, belief)))
            while len(self._arm_past) > 1 and self._arm_past[1][0] <= truth.time - self.height.latency:
                self._arm_past.popleft()
            if self.height.fresh and math.isfinite(reading):
                height = float(belief.reference.position[2]) + reading
                self._height_fed = True
                torch = self._arm_past[0][1]
        estimate = self.observer.step(
            dt, ds, tilt=tilt, imu=imu, torch_height=height, torch_in_platform=torch
        )
        if not (math.isfinite(estimate.d0) and math.isfinite(estimate.theta1)):
            raise WmmError("the floor estimate is not finite")
        if estimate.d0_std > self.settings.max_height_std:
            raise WmmError(self.observer.unusable_reason() or "the floor estimate is unusable")
        self._estimate = estimate
        self._write(belief, truth.v)

    def _write(self, belief: Belief, speed: float) -> None:
        estimate = self._estimate or self.observer.estimate()
        gradient = (estimate.d0_gradient, estimate.theta1_gradient)
        belief.terrain_joints = (estimate.d0, estimate.theta1)
        belief.terrain_gradient = gradient
        belief.terrain_rates = (gradient[0] * speed, gradient[1] * speed)
        belief.terrain_estimate = belief.terrain_joints
        belief.terrain_sigma = (estimate.d0_std, estimate.theta1_std)

    def row(self) -> tuple[float, ...]:
        """Believed e3, the standard deviations, the bias and the sensors' flags of this sample."""
        belief, estimate = self._belief, self._estimate or self.observer.estimate()
        believed_e3 = math.nan
        if belief is not None:
            believed_e3 = float(belief.reference.position[2]) - belief.state.torch_xyz()[2]
        flags = []
        for name in SENSORS:
            if name == "height" and self.height is None:
                flags.append(math.nan)
            elif name == "height" and not self._height_fed:  # between its samples, or out
                flags.append(REFUSED if name in estimate.rejected else MISSING)
            elif name in estimate.rejected:
                flags.append(REFUSED)
            elif name in estimate.missing:
                flags.append(MISSING)
            else:
                flags.append(USED)
        return (believed_e3, estimate.d0_std, estimate.theta1_std, estimate.tilt_bias, *flags)

    def metadata(self) -> Mapping[str, object]:
        """The sensors' part classes and figures, and the observer's settings."""
        tilt = self.tilt
        return {
            **dict.fromkeys(METADATA_KEYS),
            "estimator": "observer",
            "tilt_sensor": {
                "part_class": "MEMS inclinometer, Murata SCL3300 class",
                "noise_deg_rms": math.degrees(tilt.noise_std),
                "bias_deg": math.degrees(tilt.bias),
                "bandwidth_hz": tilt.bandwidth,
                "rate_hz": 1.0 / tilt.sample_period,
                "resolution_deg": math.degrees(tilt.resolution),
                "seed": tilt.seed,
            },
            "imu": self.imu.metadata(),
            "height_sensor": None if self.height is None else self.height.metadata(),
            "odometry": "the wheel encoders' travel, ideal",
            "observer": {
                field: getattr(self.settings, field) for field in self.settings.__dataclass_fields__
            },
        }

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The torch height error after the start, the belief's error, the sensors' dropouts and refusals."""
        summarize_floor(columns, summary)
        t = columns["t"]
        late = t >= SETTLE_TIME
        if late.any():
            error = np.abs(columns["believed_e3"][late] - columns["e3"][late])
            summary["peak_believed_e3_error_after_2s"] = float(np.nanmax(error))
            summary["final_d0_std"] = float(columns["d0_std"][-1])
        summary["observer_dropouts"] = dict(self.observer.dropouts)
        summary["observer_refusals"] = dict(self.observer.rejections)
