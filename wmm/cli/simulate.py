"""``wmm simulate``: run one of the thesis's scenarios, write its record and figures, print its summary."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from wmm._folder import OutputFolder
from wmm.cli._arm import add_arm_arguments, arm_mount
from wmm.cli.budget import EXPERIMENT_COLUMNS, RECORD_COLUMNS, add_budget_arguments, budget_from_args
from wmm.cli.export_urdf import add_set_argument
from wmm.cli.progress import Progress, progress_for
from wmm.control.factory import CONTROLLER_SETTINGS, CONTROLLERS, make_controller
from wmm.exceptions import ParameterError, SimulationError
from wmm.sim.format import format_summary

if TYPE_CHECKING:
    from wmm.sim.scenario import Scenario

if TYPE_CHECKING:
    from wmm.sim.scenario import Scenario

#: Where results go without ``--out``: ``wmm-results/SCENARIO`` under the working folder.
DEFAULT_ROOT = Path("wmm-results")
EXIT_SIMULATION_FAILED = 1
_GAINS = ("k1", "k2", "k3", "k4", "k5")
#: Settings only some controllers read (the others: every controller, or the plant, uses them).
_CONTROLLER_ONLY = frozenset().union(*CONTROLLER_SETTINGS.values())
_COMPENSATIONS = ("true", "estimated", "off")
_WORDS = {
    "pitch_model": ("two_contact", "point_slope"),
    "compensation": _COMPENSATIONS,
    "estimator": ("observer", "chord", "integrating"),
    "height_sensor": ("none", "through-arc", "laser"),
    "floor_behind": ("flat", "known"),
}
_BOOLEANS = {
    "true": True,
    "yes": True,
    "on": True,
    "1": True,
    "false": False,
    "no": False,
    "off": False,
    "0": False,
}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` subcommand."""
    parser = subparsers.add_parser(
        "simulate",
        help="run a scenario (straight, arc, terrain, corner) and write its results and figures",
        description="Simulate a preset of the thesis's chapter 4; write timeseries.csv, summary.json "
        "and the six figures; print the summary.",
    )
    parser.add_argument("scenario", metavar="SCENARIO", help="preset: straight, arc, terrain or corner")
    parser.add_argument("--out", metavar="DIR", help=f"folder to write (default: {DEFAULT_ROOT}/SCENARIO)")
    parser.add_argument("--duration", metavar="S", help="simulated time [s] (default: the preset's, 60)")
    parser.add_argument("--control-period", metavar="S", help="controller period [s] (default: 0.01)")
    parser.add_argument(
        "--controller",
        default=None,
        help="controller: " + ", ".join(CONTROLLERS) + " (default: lyapunov; qp with --arm, since the "
        "Lyapunov law needs the thesis's arm)",
    )
    parser.add_argument(
        "--terrain",
        metavar="SPEC",
        help="floor, SI units, periods in metres of travel: e.g. sine:amplitude=0.005,period=0.5 "
        "(default: flat; the terrain preset's is that sine)",
    )
    parser.add_argument(
        "--compensation",
        metavar="MODE",
        help="terrain compensation: " + ", ".join(_COMPENSATIONS) + " (default: true)",
    )
    parser.add_argument(
        "--seam-deviation",
        metavar="SPEC",
        help="the true seam's horizontal deviation from its drawing, the terrain spec's grammar over the "
        "drawing's arc length [m], plus fitup:class=E|F,seed=N,length=L, gap:at=,length= and "
        "tack:at=,length=,height= (e.g. sine:amplitude=0.005,period=1.0)",
    )
    parser.add_argument(
        "--seam-deviation-vertical", metavar="SPEC", help="the true seam's vertical deviation (same grammar)"
    )
    parser.add_argument(
        "--seam-sensor",
        metavar="KIND",
        help="how the controller knows the seam: ideal (the true seam), laser (a line scanner ahead of the "
        "torch), rollers (the thesis's sensor), none (the drawing) (default: ideal; with --experiment, "
        "rollers)",
    )
    add_wps_argument(parser)
    parser.add_argument(
        "--estimator",
        metavar="NAME",
        help="the floor's estimator with --compensation estimated: observer (the Kalman filter of "
        "the tilt, IMU, odometry and torch height sensor; default), chord or integrating",
    )
    parser.add_argument(
        "--height-sensor",
        metavar="KIND",
        help="torch height sensor for the observer: none (default), through-arc or laser",
    )
    parser.add_argument("--html", metavar="FILE", help="write the replay here (default: DIR/replay.html)")
    parser.add_argument("--no-html", action="store_true", help="write no replay (it needs meshcat)")
    parser.add_argument(
        "--experiment",
        action="store_true",
        help="emulate the thesis's experiment (4.2): sensors, servo loops, noise, backlash",
    )
    parser.add_argument("--dsp-period", metavar="S", help="the experiment's DSP period [s] (default: 0.01)")
    add_set_argument(parser)
    add_arm_arguments(parser)
    add_budget_arguments(parser, runs=False)
    parser.set_defaults(handler=run)
    parser.epilog = (
        "--set also takes the gains k1..k5, saturate=true|false, integration_step [s], "
        "pitch_model, compensation, estimator (observer|chord|integrating), floor_behind (flat|known), "
        "height_sensor (none|through-arc|laser), slope_walk (the observer's prior of the floor's "
        "roughness [rad/sqrt(m)], default 0.1) "
        "and max_joint_excursion [rad or deg]. A setting the run would not use (k1 with --controller qp, "
        "estimator without --compensation estimated) is refused, and so is a name given twice. "
        "The folder is replaced only when everything is written; an interrupted run leaves it as it was."
    )


def scenario_changes(args: argparse.Namespace) -> dict[str, object]:
    """The preset's fields changed by the options, every value checked.

    Raises:
        ParameterError: a bad duration, period, controller or ``--set`` assignment.
    """
    from wmm.control.lyapunov import LyapunovGains
    from wmm.description.parameters import Parameters, parameter_specs

    if getattr(args, "controller", None) is None:
        args.controller = "lyapunov" if getattr(args, "arm", None) is None else "qp"
    if args.controller not in CONTROLLERS:
        raise ParameterError("--controller", args.controller, "one of " + ", ".join(CONTROLLERS))
    changes: dict[str, object] = {}
    mount = arm_mount(args)
    if mount is not None:
        changes["arm"] = mount
    if args.duration is not None:
        changes["duration"] = _positive("--duration", args.duration)
    if args.control_period is not None:
        changes["control_period"] = _positive("--control-period", args.control_period)
    if getattr(args, "terrain", None) is not None:
        from wmm.terrain.spec import parse_terrain_spec

        changes["terrain"] = parse_terrain_spec(args.terrain)
    if getattr(args, "wps", None) is not None:
        from wmm.weld import WeldingProcedure

        changes["procedure"] = WeldingProcedure.from_yaml(args.wps)
    if getattr(args, "compensation", None) is not None:
        if args.compensation not in _COMPENSATIONS:
            raise ParameterError("--compensation", args.compensation, "one of " + ", ".join(_COMPENSATIONS))
        changes["compensation"] = args.compensation
    for option, name in (("--estimator", "estimator"), ("--height-sensor", "height_sensor")):
        value = getattr(args, name, None)
        if value is not None:
            if value not in _WORDS[name]:
                raise ParameterError(option, value, "one of " + ", ".join(_WORDS[name]))
            changes[name] = value
    gains: dict[str, float] = {}
    description: list[str] = []
    assignments = list(_split(args.assignments))
    _check_used(args, assignments)
    for name, value in assignments:
        if name in _GAINS:
            gains[name] = _positive(name, value)
        elif name == "saturate":
            if value.lower() not in _BOOLEANS:
                raise ParameterError(name, value, "true or false")
            changes[name] = _BOOLEANS[value.lower()]
        elif name in _WORDS:
            if value not in _WORDS[name]:
                raise ParameterError(name, value, "one of " + ", ".join(_WORDS[name]))
            changes[name] = value
        elif name in ("integration_step", "slope_walk"):
            changes[name] = _positive(name, value)
        elif name == "max_joint_excursion":
            changes[name] = _angle(name, value)
        elif name in parameter_specs():
            description.append(f"{name}={value}")
        else:
            known = (
                *_GAINS,
                "saturate",
                *_WORDS,
                "integration_step",
                "slope_walk",
                "max_joint_excursion",
                *parameter_specs(),
            )
            raise ParameterError(
                "--set", name, "a gain, a scenario option or a parameter: " + ", ".join(known)
            )
    if gains:
        changes["gains"] = LyapunovGains(**gains)
    params = Parameters.from_assignments(description)
    if params.overrides():
        changes["parameters"] = params.overrides()
        if "caster_offset" in params.overrides():  # the scenario's pitch model uses it too
            changes["caster_offset"] = params["caster_offset"]
    return changes


def with_seam_options(scenario: Scenario, args: argparse.Namespace) -> Scenario:
    """``scenario`` with the seam's deviations and sensor of the options (:mod:`wmm.sim.stages.seam`).

    Raises:
        ParameterError: a bad deviation spec or an unknown seam sensor.
    """
    from wmm.sim.stages.seam import SEAM_SENSORS, with_seam_deviation

    horizontal = getattr(args, "seam_deviation", None)
    vertical = getattr(args, "seam_deviation_vertical", None)
    if horizontal is not None or vertical is not None:
        scenario = with_seam_deviation(scenario, horizontal, vertical)
    sensor = getattr(args, "seam_sensor", None)
    if sensor is not None:
        if sensor not in SEAM_SENSORS:
            raise ParameterError("--seam-sensor", sensor, "one of " + ", ".join(SEAM_SENSORS))
        scenario = scenario.with_changes(seam_sensor=sensor)
    return scenario


def _check_used(args: argparse.Namespace, assignments: list[tuple[str, str]]) -> None:
    """Refuse a setting the run would not use: another controller's, or an option of an unused mode.

    Raises:
        ParameterError: naming the setting and why it would do nothing.
    """
    used = CONTROLLER_SETTINGS[args.controller]
    experiment = bool(getattr(args, "experiment", False))
    compensation = getattr(args, "compensation", None)
    estimator = getattr(args, "estimator", None) or "observer"
    for name, value in assignments:
        if name == "compensation":
            compensation = value
        if name == "estimator":
            estimator = value
    for name, _value in assignments:
        if name in _CONTROLLER_ONLY and name not in used and not (name == "saturate" and experiment):
            readers = [key for key, names in CONTROLLER_SETTINGS.items() if name in names]
            raise ParameterError(
                "--set",
                name,
                f"a setting of --controller {args.controller} ({name} is read only by "
                f"{', '.join(readers)}; {args.controller} reads "
                f"{', '.join(sorted(used)) or 'none of the controller settings'})",
            )
        if name in ("estimator", "floor_behind", "slope_walk") and compensation != "estimated":
            raise ParameterError("--set", name, "no estimator setting unless --compensation estimated")
        if name == "slope_walk" and estimator != "observer":
            raise ParameterError("--set", name, "the observer's setting: not with --estimator " + estimator)
    if getattr(args, "dsp_period", None) is not None and not experiment:
        raise ParameterError("--dsp-period", args.dsp_period, "--experiment as well (it sets its period)")


def run(args: argparse.Namespace) -> int:
    """Run the preset, write its record and figures, print the summary."""
    from wmm.sim.scenario import PRESETS, preset

    if args.scenario not in PRESETS:
        raise ParameterError("SCENARIO", args.scenario, "one of " + ", ".join(PRESETS))
    scenario = with_seam_options(preset(args.scenario, **scenario_changes(args)), args)
    experiment = bool(getattr(args, "experiment", False))
    if experiment:
        scenario = scenario.with_changes(control_period=_positive("--dsp-period", args.dsp_period or "0.01"))
    budget_from_args(args).check_simulation(
        scenario.duration,
        scenario.control_period,
        scenario.integration_step,
        columns=EXPERIMENT_COLUMNS if experiment else RECORD_COLUMNS,
        what=f"wmm simulate {args.scenario} ({scenario.duration:g} s)",
    )
    if args.html and not args.no_html and Path(args.html).exists() and not Path(args.html).is_file():
        raise ParameterError("--html", args.html, "a file name, not a folder, a device or a pipe")
    target = Path(args.out) if args.out else DEFAULT_ROOT / args.scenario
    with progress_for(args, "wmm simulate") as progress, OutputFolder(target) as staging:  # before the run
        failure, lines = _run_into(args, scenario, target, staging, progress)
    if lines:
        print("\n".join(lines))  # once the folder is in place
    if failure is not None:
        print(f"wmm simulate: error: {failure}", file=sys.stderr)
        return EXIT_SIMULATION_FAILED
    return 0


def _run_into(
    args: argparse.Namespace, scenario: Scenario, target: Path, folder: Path, progress: Progress
) -> tuple[SimulationError | None, list[str]]:
    """The run and its writing into ``folder`` (the fresh sibling of ``target``): its failure and report."""
    from wmm.plots import FIGURES, write_thesis_figures
    from wmm.sim.result import SimulationResult
    from wmm.sim.simulator import simulate

    seam = args.scenario if args.scenario in FIGURES else "straight"
    result: SimulationResult | None
    failure: SimulationError | None = None
    progress.stage(f"simulating {scenario.duration:g} s of {args.scenario}")
    try:
        if getattr(args, "experiment", False):
            from wmm.sim.experiment import run_experiment
            from wmm.sim.experiment_settings import ExperimentSettings

            given = getattr(args, "seam_sensor", None) is not None
            sensor = scenario.seam_sensor if given else "rollers"  # the prototype's, by default
            dsp = ExperimentSettings(period=scenario.control_period, seam_sensor=sensor)
            controller = make_controller(args.controller, scenario)
            result = run_experiment(scenario, controller, settings=dsp, progress=progress.simulation)
        else:
            result = simulate(
                scenario, make_controller(args.controller, scenario), progress=progress.simulation
            )
    except SimulationError as error:
        result, failure = (error.partial if isinstance(error.partial, SimulationResult) else None), error
    lines: list[str] = []
    if result is not None and len(result) > 0:
        progress.stage(f"writing {target}: the record")
        result.save(folder)
        if len(result) > 1:
            progress.stage(f"writing {target}: the figures")
            write_thesis_figures(result, folder, seam=seam)
            if isinstance(result.summary.get("weld"), Mapping) and "seam_s" in result.columns:
                from wmm.plots.weld_figure import write_weld_figure

                write_weld_figure(result, folder)
            if "e1_measured" in result.columns:
                from wmm.plots.experiment_figures import write_experiment_figures

                write_experiment_figures(result, folder)
            if "d0_std" in result.columns:  # the observer's belief about the floor
                from wmm.plots.terrain_estimate import write_terrain_estimate_figure

                write_terrain_estimate_figure(result, folder)
        progress.stage(f"writing {target}: the replay")
        replay = _write_replay(result, folder, target, args, scenario)
        name = args.scenario + (" (stopped early: partial)" if failure else "")
        lines.append(format_summary(result.summary, scenario=name))
        first, last = FIGURES[seam][0][0], FIGURES[seam][-1][0]
        where = "" if args.out else " (the default folder; choose another with --out)"
        figures = f"Figs. {first} to {last} and weld.png"
        lines.append(f"wrote {target}{where}: timeseries.csv, summary.json, {figures}")
        if replay is not None:
            lines.append(f"wrote {replay}: the run as a self-contained replay, for any browser")
    progress.done()
    return failure, lines


def _write_replay(
    result: object, folder: Path, target: Path, args: argparse.Namespace, scenario: object
) -> Path | None:
    """The replay HTML: ``--html FILE``, else ``replay.html`` in the folder; None with ``--no-html``.

    A ``--html`` file inside the target folder is written into ``folder`` (the run's fresh
    sibling of ``target``), so it arrives with the rest; its final path is returned.
    """
    if args.no_html:
        return None
    from wmm.viz import export_html

    path = Path(args.html) if args.html else target / "replay.html"
    inside = path.parent.resolve() == target.resolve()
    export_html(result, folder / path.name if inside else path, terrain=getattr(scenario, "terrain", None))
    return path


def add_wps_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--wps FILE`` option: the welding procedure (YAML) the run welds to and is judged against."""
    parser.add_argument(
        "--wps",
        metavar="FILE",
        help="welding procedure (YAML; keys of robot_description/config/welding_procedure.yaml): its "
        "arc on, weave and bands (default: that file at the seam's speed)",
    )


def _split(assignments: Iterable[str]) -> Iterable[tuple[str, str]]:
    for text in assignments:
        name, sep, value = text.partition("=")
        if not sep or not name.strip():
            raise ParameterError("--set", text, "NAME=VALUE, for example k1=2 or torch_tilt=45deg")
        yield name.strip(), value.strip()


def _number(name: str, text: str, expected: str) -> float:
    try:
        number = float(text)
    except ValueError:
        raise ParameterError(name, text, expected) from None
    if not math.isfinite(number):
        raise ParameterError(name, text, expected)
    return number


def _positive(name: str, text: str) -> float:
    number = _number(name, text, "a finite number > 0")
    if number <= 0.0:
        raise ParameterError(name, text, "a finite number > 0")
    return number


def _angle(name: str, text: str) -> float:
    word = text.strip().lower()
    if word.endswith("deg"):
        return math.radians(_number(name, word[:-3], "an angle [rad], or degrees with a 'deg' suffix"))
    return _number(name, word.removesuffix("rad"), "an angle [rad], or degrees with a 'deg' suffix")
