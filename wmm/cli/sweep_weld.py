"""``wmm sweep weld``: the weld's fraction within bands over any sweep parameters (procedure values too)."""

from __future__ import annotations

import argparse
from pathlib import Path

from wmm._atomic import ensure_folder
from wmm.cli._numbers import finite_number as _number
from wmm.cli._numbers import worker_count
from wmm.exceptions import ParameterError

#: Where the table goes without ``--out``; its file stem.
DEFAULT_OUT = Path("wmm-results") / "weld_sweep"
STEM = "weld"


def register(studies: argparse._SubParsersAction) -> None:
    """Add the ``weld`` study to ``wmm sweep``."""
    study = studies.add_parser(
        "weld",
        help="the weld within its procedure's bands over swept values (weave, bands, controller, floor, ...)",
        description="Runs a grid over the --vary parameters (any of wmm.sweep.PARAMETERS: the weave's "
        "weave_pattern, weave_amplitude [m], weave_frequency [Hz], the bands lateral_tolerance and "
        "ctwd_tolerance [m], and the scenario's: controller, seam, terrain_amplitude, compensation, ...); "
        f"writes {STEM}.csv and prints each run's fraction of the seam within every band.",
    )
    study.add_argument("--vary", action="append", default=[], metavar="NAME=LO:HI:N",
                       help="a swept parameter: numbers LO:HI:N, or words a,b,c (repeatable)")  # fmt: skip
    study.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE",
                       help="a parameter held at a value, e.g. controller=lever (repeatable)")  # fmt: skip
    study.add_argument(
        "--duration", default="20", metavar="S", help="simulated time per run [s] (default: 20)"
    )
    study.add_argument("--engine", default="processes", metavar="ENGINE",
                       help="serial, processes (default: all cores) or dask")  # fmt: skip
    study.add_argument("--workers", default=None, metavar="N", help="worker processes (default: all cores)")
    study.add_argument("--scheduler", default=None, metavar="ADDR",
                       help="a running Dask scheduler (default: a local cluster on 127.0.0.1)")  # fmt: skip
    study.add_argument("--out", metavar="DIR", help=f"folder to write (default: {DEFAULT_OUT})")
    study.add_argument("--no-progress", action="store_true", help="no progress bar")
    study.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run ``wmm sweep weld``."""
    from wmm.sweep import PARAMETERS, Sweep, run_sweep

    axes: dict[str, object] = {}
    for text in args.vary:
        name, value = _assignment("--vary", text)
        item = PARAMETERS.get(name)
        if item is None:
            raise ParameterError("--vary", name, "one of " + ", ".join(PARAMETERS))
        axes[name] = value.split(",") if item.choices else _range(value, item.unit)
    if not axes:
        raise ParameterError("--vary", "", "at least one NAME=LO:HI:N, e.g. weave_amplitude=0:0.004:5")
    fixed: dict[str, object] = {"duration": _number("--duration", args.duration, "s")}
    for text in args.fix:
        name, value = _assignment("--fix", text)
        item = PARAMETERS.get(name)
        if item is None:
            raise ParameterError("--fix", name, "one of " + ", ".join(PARAMETERS))
        fixed[name] = value if item.choices else _number("--fix", value, item.unit)
    sweep = Sweep.grid(axes, fixed=fixed)  # type: ignore[arg-type]
    out = ensure_folder(Path(args.out) if args.out else DEFAULT_OUT)  # before the runs
    workers = worker_count("--workers", args.workers)
    table = run_sweep(sweep, engine=args.engine, workers=workers, scheduler=args.scheduler,
                      progress=False if args.no_progress else None)  # fmt: skip
    names = list(axes)
    print("  ".join(f"{name:>16}" for name in names) + "  weld in band [%]")
    within = table.column("weld_within_bands")
    columns = [table.column(name) for name in names]
    for k in range(len(table)):
        cells = [
            f"{column[k]:>16.6g}" if not isinstance(column[k], str) else f"{column[k]:>16}"
            for column in columns
        ]
        value = within[k]
        print("  ".join(cells) + ("  " + (f"{100.0 * value:16.2f}" if value == value else f"{'failed':>16}")))
    for path in table.write(out, stem=STEM):
        print(f"wrote {path}")
    return 0


def _range(text: str, unit: str) -> list[float]:
    """``LO:HI:N`` (N evenly spaced values) or one number, as ``wmm sweep convergence`` reads them."""
    parts = text.split(":")
    expected = f"LO:HI:N, finite numbers [{unit}] and an integer N >= 1, or one number"
    if len(parts) == 1:
        return [_number("--vary", parts[0], unit)]
    if len(parts) != 3 or not parts[2].strip().isdigit() or int(parts[2]) < 1:
        raise ParameterError("--vary", text, expected)
    low, high = _number("--vary", parts[0], unit), _number("--vary", parts[1], unit)
    count = int(parts[2])
    return [low + (high - low) * k / (count - 1) for k in range(count)] if count > 1 else [low]


def _assignment(option: str, text: str) -> tuple[str, str]:
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise ParameterError(option, text, "NAME=VALUE, e.g. weave_amplitude=0:0.004:5")
    return name.strip(), value.strip()
