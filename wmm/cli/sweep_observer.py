"""``wmm sweep observer``: the terrain observer against true and no compensation, over floors; the drift.

Named after what it judges, the observer (``--compensation estimated``'s default
estimator), not after the floors it rides: ``wmm sweep terrain``-like names already
mean sweeps of a sine's period and amplitude. See :mod:`wmm.sweep.observer_study`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmm._folder import OutputFolder
from wmm.cli._numbers import finite_number as _number
from wmm.cli._numbers import worker_count
from wmm.cli.budget import add_budget_arguments, budget_from_args
from wmm.exceptions import ParameterError

DEFAULT_OUT = Path("wmm-results") / "observer"
FLOORS_STEM, DRIFT_STEM, FIGURE = "observer_floors", "observer_drift", "observer_study.png"
_INTEGRATION_STEP = 0.001  # the sweeps' plant step [s]
_FAMILIES = ("sine", "iso8608", "step", "ramp")
_MODES = ("true", "estimated", "through-arc", "off")


def register(studies: argparse._SubParsersAction) -> None:
    """Add the ``observer`` study to ``wmm sweep``."""
    study = studies.add_parser(
        "observer",
        help="torch height error with compensation true / estimated / off over floors and speeds; drift",
        description="Runs the terrain observer study (wmm.sweep.observer_study): every floor (sines of "
        "0.1 to 2 m, ISO 8608 A to C, 2 mm steps, 2 deg ramps) at 0.05, 0.1 and 0.2 m/s with compensation "
        "true, estimated, estimated with through-arc sensing and off; and 60 s and 600 s runs without and "
        f"with through-arc sensing. Writes {FLOORS_STEM}.csv/.parquet, {DRIFT_STEM}.csv/.parquet and "
        f"{FIGURE}; prints both tables in mm, each estimated run against the issue's target.",
    )
    study.add_argument("--quick", action="store_true",
                       help="a tiny grid (tests): one sine, 0.1 m/s, 4 s runs, 6 s drift runs")  # fmt: skip
    study.add_argument("--controller", default="lever", metavar="NAMES",
                       help="controllers, comma-separated: lyapunov, qp, lever (default: lever)")  # fmt: skip
    study.add_argument("--speeds", default=None, metavar="LIST", help="speeds [m/s] (default: 0.05,0.1,0.2)")
    study.add_argument("--floors", default=None, metavar="LIST",
                       help="floor families: sine, iso8608, step, ramp (default: all)")  # fmt: skip
    study.add_argument("--modes", default=None, metavar="LIST",
                       help="true, estimated, through-arc (estimated with it), off (default: all)",
                       )  # fmt: skip
    study.add_argument("--duration", default=None, metavar="S", help="floor runs' length [s] (default: 20)")
    study.add_argument("--drift", default=None, metavar="LIST",
                       help="drift runs' lengths [s], or 'none' (default: 60,600)")  # fmt: skip
    study.add_argument("--engine", default="processes", metavar="ENGINE",
                       help="serial, processes (default: all cores) or dask")  # fmt: skip
    study.add_argument("--workers", default=None, metavar="N", help="worker processes (default: all cores)")
    study.add_argument("--scheduler", default=None, metavar="ADDR",
                       help="a running Dask scheduler (default: a local cluster on 127.0.0.1)")  # fmt: skip
    study.add_argument("--out", metavar="DIR", help=f"folder to write (default: {DEFAULT_OUT})")
    study.add_argument(
        "--summary", metavar="DIR", help="print the tables of a folder this study wrote; run nothing"
    )
    study.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_budget_arguments(study)
    study.epilog = "Exit status 1 when some runs failed (the tables say which), 2 when refused."
    study.set_defaults(handler=run)


def _words(option: str, text: str, allowed: tuple[str, ...]) -> list[str]:
    words = [word.strip() for word in text.split(",") if word.strip()]
    if not words or any(word not in allowed for word in words):
        raise ParameterError(option, text, "a comma-separated list of " + ", ".join(allowed))
    return list(dict.fromkeys(words))


def _numbers(option: str, text: str, unit: str) -> list[float]:
    values = [_number(option, word, unit) for word in text.split(",") if word.strip()]
    if not values or any(value <= 0.0 for value in values):
        raise ParameterError(option, text, f"a comma-separated list of numbers > 0 [{unit}]")
    return values


def _plan(args: argparse.Namespace):  # noqa: ANN202 - (floors sweep, drift sweep or None)
    from wmm.control.factory import CONTROLLERS
    from wmm.sweep.observer_study import DRIFT_DURATIONS, FLOORS, MODES, SPEEDS, drift_points, floor_points

    controllers = _words("--controller", args.controller, tuple(CONTROLLERS))
    speeds = [0.1] if args.quick else list(SPEEDS)
    if args.speeds is not None:
        speeds = _numbers("--speeds", args.speeds, "m/s")
    floors = [FLOORS[2]] if args.quick else list(FLOORS)
    if args.floors is not None:
        families = _words("--floors", args.floors, _FAMILIES)
        floors = [floor for floor in FLOORS if floor["terrain"] in families]
    modes = list(MODES)
    if args.modes is not None:
        chosen = _words("--modes", args.modes, _MODES)
        modes = [m for m in MODES if (m[0] if m[1] == "none" else m[1]) in chosen]
    duration = 4.0 if args.quick else 20.0
    if args.duration is not None:
        duration = _numbers("--duration", args.duration, "s")[0]
    drift: list[float] = [6.0] if args.quick else list(DRIFT_DURATIONS)
    if args.drift is not None:
        drift = [] if args.drift.strip() == "none" else _numbers("--drift", args.drift, "s")
    floor_sweep = floor_points(controllers=controllers, speeds=speeds, floors=floors, modes=modes,
                               duration=duration)  # fmt: skip
    drift_sweep = drift_points(controllers=controllers, durations=drift) if drift else None
    longest = max([duration, *drift])
    budget = budget_from_args(args)
    runs = floor_sweep.size + (drift_sweep.size if drift_sweep is not None else 0)
    budget.check_runs(runs, "wmm sweep observer")
    budget.check_simulation(longest, 0.01, _INTEGRATION_STEP, what="wmm sweep observer, its longest run")
    return floor_sweep, drift_sweep


def run(args: argparse.Namespace) -> int:
    """Run ``wmm sweep observer`` (or, with ``--summary``, print a folder's tables)."""
    from wmm.sweep.observer_study import DRIFT_METRICS, FLOOR_METRICS, JUDGEMENT
    from wmm.sweep.observer_summary import describe_drift, describe_floors
    from wmm.sweep.table import SweepTable

    if args.summary is not None:
        folder = Path(args.summary)
        floors = SweepTable.read_csv(folder / f"{FLOORS_STEM}.csv", metrics=FLOOR_METRICS + JUDGEMENT)
        print(describe_floors(floors))
        if (folder / f"{DRIFT_STEM}.csv").exists():
            print(
                "\n"
                + describe_drift(SweepTable.read_csv(folder / f"{DRIFT_STEM}.csv", metrics=DRIFT_METRICS))
            )
        return 0
    floor_sweep, drift_sweep = _plan(args)
    floors, drift, paths = _run(args, floor_sweep, drift_sweep)
    print(describe_floors(floors))
    if drift is not None:
        print("\n" + describe_drift(drift))
    for path in paths:
        print(f"wrote {path}")
    failed = len(floors.errors) + (len(drift.errors) if drift is not None else 0)
    if failed:
        runs = len(floors) + (len(drift) if drift is not None else 0)
        print(
            f"wmm sweep observer: error: {failed} of {runs} runs failed (see the error column)",
            file=sys.stderr,
        )
        return 1
    return 0


def _run(args: argparse.Namespace, floor_sweep, drift_sweep):  # noqa: ANN001, ANN202 - sweeps in, tables out
    from wmm.plots.observer_figure import write_observer_study_figure
    from wmm.sweep.observer_study import DRIFT_METRICS, FLOOR_METRICS, JUDGEMENT, drift_run, floor_run, judge
    from wmm.sweep.runner import run_sweep

    workers = worker_count("--workers", args.workers)
    options = {"engine": args.engine, "workers": workers, "scheduler": args.scheduler,
               "progress": False if args.no_progress or args.quiet else None}  # fmt: skip
    target = Path(args.out) if args.out else DEFAULT_OUT
    with OutputFolder(target) as out:  # before the runs
        floors = judge(run_sweep(floor_sweep, task=floor_run, metrics=FLOOR_METRICS + JUDGEMENT, **options))
        written = floors.write(out, stem=FLOORS_STEM)
        drift = None
        if drift_sweep is not None:
            drift = run_sweep(drift_sweep, task=drift_run, metrics=DRIFT_METRICS, **options)
            written += drift.write(out, stem=DRIFT_STEM)
        written.append(write_observer_study_figure(floors, out / FIGURE, drift))
    return floors, drift, [target / path.name for path in written]
