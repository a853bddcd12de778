"""The thesis's experiment (4.2), emulated: sensors, controller, servo loops and plant at the DSP's rate.

A configuration of the closed-loop kernel (:mod:`wmm.sim.kernel`): its sensing
stages are the floor (:class:`~wmm.sim.stages.terrain.TerrainStage`) and the
prototype's sensors, its actuation the prototype's motors
(:mod:`wmm.sim.stages.prototype`). Every DSP period T (10 ms, or 5 ms)
:func:`run_experiment` does what the prototype did:

1. **Sensors** read the true state: the seam sensor of ``settings.seam_sensor``, a
   seam stage as in :func:`~wmm.sim.simulate` (:mod:`wmm.sim.stages.seam`): by default
   the thesis's two-roller sensor, which gives e1, e2 and e4 against the seam's wall
   (:class:`~wmm.sensors.RollerSensor`, the settings' figures), or a laser line scanner
   on the prototype, or the ideal sensor, or none (the drawing); the joint potentiometers
   theta2..theta4 (:class:`~wmm.sensors.Potentiometer`), the tilt sensor the pitch
   theta1 (:class:`~wmm.sensors.TiltSensor`); d0 is taken as true (estimating it
   from the tilt is the terrain compensation's business).
2. **A measured state**: the controller keeps its protocol and sees a
   :class:`~wmm.robot.RobotState` built from the readings alone. Its heading is
   ``phi_r - e4``; its joints are the measured ones; the torch tip is put where the
   measured errors say, ``W = R - R(phi) [e1, e2]`` (2.16 inverted), and the
   platform centre where the measured joints then put it. Any controller on the
   :class:`~wmm.control.Controller` protocol (Lyapunov, QP) runs on it unchanged.
   e3 is not measured by the rollers: the controller gets it from the measured
   joints, as the prototype would.
3. **The controller** returns wheel and joint rates; five **servo loops**
   (:class:`~wmm.actuators.Servo`: encoder, the law (3.8), PWM, motor, backlash)
   turn them into the actual rates over the period.
4. **The plant** (:class:`~wmm.sim.plant.Plant`) integrates the actual rates at the
   scenario's integration step; the platform's (v, w) follow from the actual wheel
   rates (2.1).

With :meth:`ExperimentSettings.ideal` (no noise, quantisation, backlash or loops)
the loop is the simulator's, step for step, and gives its numbers to round-off.
The result is a :class:`~wmm.sim.result.SimulationResult` with the simulator's
columns (errors, rates and angles **true**; rates as applied) and more:
``e1_measured`` .. ``e4_measured``, ``theta1_measured`` .. ``theta4_measured``,
``<motor>_command`` and ``<motor>_measured`` (the encoder's estimate) for the five
motors (``wheel_left``, ``wheel_right``, ``theta2_rate`` .. ``theta4_rate``),
``duty_<motor>``, ``pwm_saturated`` and, with the rollers, ``rollers_clipped`` (a roller
left its stroke: the arc preset's 0.26 m transient does, with the default 0.1 m
stroke), with the seam stage's columns (``seam_error_lateral``, ...). ``e1_measured``
.. ``e4_measured`` are the errors as the controller had them: the rollers' readings,
or, with another seam sensor, its state's against the reference it was given.

Every seam sensor of :func:`~wmm.sim.simulate` is meaningful on the prototype (the
laser's odometry is its wheel encoders'), so none is refused; a scenario that names
another sensor than the settings' (and than the default ``"ideal"``) is refused, so
that the two cannot silently disagree.
"""

from __future__ import annotations

from wmm.control.controller import Controller
from wmm.control.lyapunov import LyapunovController
from wmm.exceptions import ArmNotSupported, ParameterError
from wmm.robot.model import RobotModel, load_robot
from wmm.sim.experiment_settings import ExperimentSettings
from wmm.sim.kernel import Kernel, Progress
from wmm.sim.result import SimulationResult
from wmm.sim.scenario import Scenario
from wmm.sim.stages.floor import terrain_stage
from wmm.sim.stages.prototype import MOTORS, PrototypeSensing, ServoActuation, prototype_rollers
from wmm.sim.stages.seam import seam_stages
from wmm.sim.stages.weld import weld_stage
from wmm.sim.start import check_run_arguments

#: Columns the emulation adds to :data:`~wmm.sim.result.COLUMNS`, in the record's order.
EXPERIMENT_COLUMNS: tuple[str, ...] = (
    *(f"e{k}_measured" for k in (1, 2, 3, 4)),
    *(f"theta{k}_measured" for k in (1, 2, 3, 4)),
    *(f"{m}_command" for m in MOTORS),
    *(f"{m}_measured" for m in MOTORS),
    *(f"duty_{m}" for m in MOTORS),
    "pwm_saturated",
    "rollers_clipped",
)
#: Of :data:`EXPERIMENT_COLUMNS`, those of the rollers: absent with another seam sensor.
ROLLER_COLUMNS = ("rollers_clipped",)

__all__ = ["EXPERIMENT_COLUMNS", "MOTORS", "run_experiment"]


def run_experiment(
    scenario: Scenario,
    controller: Controller | None = None,
    *,
    settings: ExperimentSettings | None = None,
    robot: RobotModel | None = None,
    progress: Progress | None = None,
) -> SimulationResult:
    """Emulate the experiment of 4.2 on ``scenario``; return its record.

    Args:
        scenario: what to run; its control period is replaced by ``settings.period``.
        controller: any controller; the scenario's Lyapunov law if None.
        settings: the prototype's imperfections; :class:`ExperimentSettings` () if None.
        robot: the robot; loaded from ``scenario.parameters`` if None.
        progress: called with (simulated time [s], duration [s]) about every 1 % of the run.

    Raises:
        TypeError: a ``scenario``, ``controller`` or ``robot`` of the wrong type.
        ParameterError: a period the integration step does not divide, a start outside
            the joint limits, (with ``scenario.saturate``) rate limits the supply cannot
            reach, or a scenario whose ``seam_sensor`` is neither ``"ideal"`` nor the settings'.
        UnreachablePose: a seam that starts out of the arm's reach.
        SimulationError: the run diverged or reached the seam's end (``partial`` holds the record).
        ArmNotSupported: a scenario or robot with another arm than the thesis's (the
            emulation models its three potentiometers and motors).
    """
    check_run_arguments(scenario, controller, robot)
    if scenario.arm is not None or (robot is not None and not robot.is_thesis_arm):
        raise ArmNotSupported(
            "the experiment's emulation (4.2) models the thesis arm's three potentiometers and motors: "
            "simulate another arm without --experiment",
            arm=str(getattr(scenario.arm, "arm", None) or getattr(robot, "arm_name", "")),
        )
    settings = settings if settings is not None else ExperimentSettings()
    if scenario.seam_sensor not in ("ideal", settings.seam_sensor):
        raise ParameterError(
            "seam_sensor", scenario.seam_sensor,
            f"the experiment's, {settings.seam_sensor!r} (ExperimentSettings.seam_sensor sets it)",
        )  # fmt: skip
    scenario = scenario.with_changes(control_period=settings.period)
    robot = robot if robot is not None else load_robot(None, **scenario.parameters)
    if scenario.saturate:
        settings.wheel_motor.check_reachable(float(robot.params["wheel_velocity_limit"]),
                                             name="wheel_velocity_limit")  # fmt: skip
        settings.arm_motor.check_reachable(float(robot.params["joint_velocity_limit"]),
                                           name="joint_velocity_limit")  # fmt: skip
    controller = controller if controller is not None else LyapunovController(
        scenario.gains, saturate=scenario.saturate
    )  # fmt: skip
    period = scenario.control_period
    kind = settings.seam_sensor
    seam = seam_stages(scenario, kind=kind, rollers=prototype_rollers(settings, robot))
    order = tuple(c for c in EXPERIMENT_COLUMNS if kind == "rollers" or c not in ROLLER_COLUMNS)
    kernel = Kernel(
        scenario, controller, robot,
        stages=(*seam, terrain_stage(scenario), PrototypeSensing(settings, robot, period),
                weld_stage(scenario)),
        actuation=ServoActuation(settings, robot, period),
        label="experiment", experiment=settings.as_dict(), column_order=order, progress=progress,
    )  # fmt: skip
    return kernel.run()
