"""``wmm sweep``: sweeps of closed-loop runs; ``wmm sweep convergence`` maps the convergence region."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from wmm._folder import OutputFolder
from wmm.cli._numbers import finite_number as _number
from wmm.cli._numbers import worker_count
from wmm.cli.budget import add_budget_arguments, batch_memory, budget_from_args
from wmm.exceptions import ParameterError

#: Where the table and the figure go without ``--out``.
DEFAULT_OUT = Path("wmm-results") / "sweep"
STEM = "convergence"
EXIT_RUNS_FAILED = 1
#: The plant step and control period of a sweep's runs (the scenario's defaults) [s].
_INTEGRATION_STEP = 0.001
_CONTROL_PERIOD = 0.01


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` subcommand and its studies."""
    parser = subparsers.add_parser(
        "sweep",
        help="sweeps of closed-loop runs (convergence region, ...)",
        description="Sweeps of closed-loop runs, on all cores or a Dask cluster.",
    )
    studies = parser.add_subparsers(dest="study", metavar="STUDY")
    study = studies.add_parser(
        "convergence",
        help="settling time and peak error over the start's position and heading deviations",
        description="Runs a grid of starts (position offset x heading offset) and writes "
        f"{STEM}.csv (and {STEM}.parquet with pyarrow) and {STEM}.png; prints a summary.",
    )
    _add_grid_arguments(study)
    study.set_defaults(handler=run)
    lever = studies.add_parser(
        "lever",
        help="the lever-arm-aware QP against the thesis's law over a grid of starts",
        description="Runs both controllers on a grid of starts; writes lever_study.csv and "
        "lever_study.png (the excursion ratio and the settling speed-up at every start).",
    )
    _add_grid_arguments(lever)
    lever.set_defaults(handler=run_lever)
    from wmm.cli.sweep_weld import register as register_weld

    register_weld(studies)
    from wmm.cli.sweep_observer import register as register_observer

    register_observer(studies)
    parser.set_defaults(handler=_need_study(parser))


def _add_grid_arguments(study: argparse.ArgumentParser) -> None:
    """The options of a grid of starts, shared by the studies."""
    study.add_argument(
        "--positions",
        default="0:0.02:21",
        metavar="LO:HI:N",
        help="position offsets [m], N values from LO to HI (default: 0:0.02:21)",
    )
    study.add_argument(
        "--headings",
        default="0:0.3:21",
        metavar="LO:HI:N",
        help="heading offsets [rad], N values from LO to HI (default: 0:0.3:21)",
    )
    study.add_argument(
        "--direction",
        default=None,
        metavar="RAD",
        help="direction of the position offset from the seam's heading [rad] (default: the thesis's)",
    )
    study.add_argument("--seam", default="straight", metavar="SEAM", help="straight (default) or arc")
    study.add_argument(
        "--duration", default="60", metavar="S", help="simulated time per run [s] (default: 60)"
    )
    study.add_argument(
        "--engine",
        default="processes",
        metavar="ENGINE",
        help="serial, processes (default: all cores) or dask",
    )
    study.add_argument("--workers", default=None, metavar="N", help="worker processes (default: all cores)")
    study.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help="a running Dask scheduler (default: a local cluster on 127.0.0.1)",
    )
    study.add_argument("--batch", action="store_true", help="the closed-form batch path (fast; flat ground)")
    study.add_argument(
        "--out",
        metavar="DIR",
        help="folder to write (default: wmm-results/sweep, or wmm-results/lever for the lever study)",
    )
    study.add_argument("--no-progress", action="store_true", help="no progress bar (as -q)")
    add_budget_arguments(study)
    study.epilog = "Exit status 1 when some runs failed (the summary lists them), 2 when refused."


def _need_study(parser: argparse.ArgumentParser):  # noqa: ANN202 - a handler
    def handler(args: argparse.Namespace) -> int:
        parser.print_help()
        return 2

    return handler


def parse_range(option: str, text: str, unit: str) -> np.ndarray:
    """``LO:HI:N`` to N evenly spaced values from LO to HI (or one number to itself).

    Raises:
        ParameterError: naming the option, for anything else.
    """
    expected = f"LO:HI:N, finite numbers [{unit}] and an integer N >= 1, e.g. 0:0.02:21"
    parts = text.split(":")
    try:
        if len(parts) == 1:
            values = np.array([float(parts[0])])
        elif len(parts) == 3:
            count = int(parts[2])
            if count < 1:
                raise ValueError
            values = np.linspace(float(parts[0]), float(parts[1]), count)
        else:
            raise ValueError
    except ValueError:
        raise ParameterError(option, text, expected) from None
    if not np.all(np.isfinite(values)):
        raise ParameterError(option, text, expected)
    return values


def _grid_options(
    args: argparse.Namespace,
) -> tuple[np.ndarray, np.ndarray, dict[str, object], dict[str, object]]:
    """Positions [m], headings [rad], fixed sweep values and engine options from the arguments."""
    positions = parse_range("--positions", args.positions, "m")
    headings = parse_range("--headings", args.headings, "rad")
    fixed: dict[str, object] = {"seam": args.seam, "duration": _number("--duration", args.duration, "s")}
    if args.direction is not None:
        fixed["position_direction"] = _number("--direction", args.direction, "rad")
    workers = worker_count("--workers", args.workers)
    options: dict[str, object] = {
        "engine": args.engine,
        "workers": workers,
        "scheduler": args.scheduler,
        "progress": False if args.no_progress or args.quiet else None,
    }
    return positions, headings, fixed, options


def _check_budget(args: argparse.Namespace, runs: int, duration: float, what: str) -> None:
    """Refuse, before any run, a grid whose runs, steps or memory exceed the budget."""
    budget = budget_from_args(args)
    budget.check_runs(runs, what.split(" (")[0])
    if duration <= 0.0:
        raise ParameterError("--duration", args.duration, "a finite number > 0 [s]")
    budget.check_simulation(duration, _CONTROL_PERIOD, _INTEGRATION_STEP, what=f"{what}, each run")
    if args.batch:
        budget.check_memory(batch_memory(runs, duration, _CONTROL_PERIOD), f"{what} on the batch path")


def run(args: argparse.Namespace) -> int:
    """Run ``wmm sweep convergence``."""
    from wmm.plots import write_convergence_figure
    from wmm.sweep import convergence_region

    positions, headings, fixed, options = _grid_options(args)
    runs = positions.size * headings.size
    _check_budget(args, runs, float(fixed["duration"]), f"wmm sweep convergence ({runs} runs)")  # type: ignore[arg-type]
    target = Path(args.out) if args.out else DEFAULT_OUT
    with OutputFolder(target) as out:  # before the runs
        region = convergence_region(positions, headings, fixed=fixed, batch=args.batch, **options)  # type: ignore[arg-type]
        paths = region.table.write(out, stem=STEM)
        paths.append(write_convergence_figure(region, out / f"{STEM}.png"))
    print(region.describe())
    for path in paths:
        print(f"wrote {target / path.name}")
    return _status("wmm sweep convergence", len(region.table.errors), runs)


def run_lever(args: argparse.Namespace) -> int:
    """Run ``wmm sweep lever``."""
    from wmm.plots import write_lever_study_figure
    from wmm.sweep import lever_arm_study

    positions, headings, fixed, options = _grid_options(args)
    runs = 2 * positions.size * headings.size
    _check_budget(args, runs, float(fixed["duration"]), f"wmm sweep lever ({runs} runs)")  # type: ignore[arg-type]
    target = Path(args.out) if args.out else DEFAULT_OUT.parent / "lever"
    with OutputFolder(target) as out:  # before the runs
        study = lever_arm_study(positions, headings, fixed=fixed, batch=args.batch, **options)  # type: ignore[arg-type]
        paths = [
            study.to_csv(out / "lever_study.csv"),
            write_lever_study_figure(study, out / "lever_study.png"),
        ]
    print(study.describe())
    for path in paths:
        print(f"wrote {target / path.name}")
    failed = len(study.thesis.table.errors) + len(study.lever.table.errors)
    return _status("wmm sweep lever", failed, runs)


def _status(command: str, failed: int, runs: int) -> int:
    """0 when every run finished, else 1 with a line on stderr."""
    if not failed:
        return 0
    print(f"{command}: error: {failed} of {runs} runs failed (see the error column)", file=sys.stderr)
    return EXIT_RUNS_FAILED
