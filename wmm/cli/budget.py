"""Budgets: what a command is about to do, estimated before any work, and refused past a limit.

Every command that runs simulations or builds large tables estimates, from its
options alone, the memory it will hold [bytes], the closed-loop runs it will
queue and the plant's integration steps per run, and refuses with one line
(:class:`~wmm.exceptions.BudgetExceeded`, exit status 2) naming the estimate,
the limit and the option that raises it: ``--max-memory``, ``--max-runs`` and
``--max-steps``, on every such command.

The memory model is ``base + samples x columns x bytes per cell``. Since the
recorder packs rows into float arrays and the CSV is written a block at a time,
``/usr/bin/time -f %M wmm simulate straight --duration D --no-html`` peaks at
197 MB for D = 600 s and 704 MB for D = 3600 s (one hour at 10 ms, 360 001 samples
of 47 columns, the weld's included): about 33 bytes a cell over a base of about
150 MB (Python, NumPy, Pinocchio, matplotlib), the figures of the whole run included.
40 bytes a cell leaves a margin, and puts the hour at about 830 MB, within the
default 1 GiB.
"""

from __future__ import annotations

import argparse
import math
import re
from dataclasses import dataclass

from wmm.exceptions import BudgetExceeded, ParameterError

#: Memory a command may plan to hold, without ``--max-memory`` [bytes].
DEFAULT_MAX_MEMORY = 2**30
#: Closed-loop runs a command may queue, without ``--max-runs`` (the default grid is 21 x 21).
DEFAULT_MAX_RUNS = 5000
#: Plant integration steps in one run, without ``--max-steps``: one hour at the default 1 ms is 3.6e6.
DEFAULT_MAX_STEPS = 10_000_000
#: The process before any record: the interpreter and the libraries a run imports [bytes].
BASE_MEMORY = 150 * 2**20
#: One cell of a simulation's record, in memory and on its way to the CSV [bytes] (measured, above).
BYTES_PER_CELL = 40
#: Columns of a record of ``simulate`` (``--experiment`` adds its sensors' and servos' own).
RECORD_COLUMNS = 47
EXPERIMENT_COLUMNS = 75  # with the rollers' seam stage (its 8 columns)
#: Floats the batch path keeps per run and control period (its references and running state).
BATCH_FLOATS_PER_SAMPLE = 8
#: Floats the disturbance study keeps per sample of one (period, speed) pair, its table and figure:
#: ``/usr/bin/time -f %M wmm disturbance --samples N`` (12 pairs) peaks at 140 MB for N = 64 and
#: 467 MB for N = 80 000, about 340 bytes (43 floats) a sample; 64 leaves a margin.
DISTURBANCE_FLOATS_PER_SAMPLE = 64

_UNITS = {
    "": 1,
    "b": 1,
    "k": 2**10,
    "kb": 2**10,
    "m": 2**20,
    "mb": 2**20,
    "g": 2**30,
    "gb": 2**30,
    "t": 2**40,
    "tb": 2**40,
}
_SIZE = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:e[+-]?[0-9]+)?)\s*([a-z]*)\s*$")


@dataclass(frozen=True)
class Budget:
    """The limits a command works within.

    Attributes:
        max_memory: memory it may plan to hold [bytes].
        max_runs: closed-loop runs it may queue.
        max_steps: plant integration steps in one run.
    """

    max_memory: int = DEFAULT_MAX_MEMORY
    max_runs: int = DEFAULT_MAX_RUNS
    max_steps: int = DEFAULT_MAX_STEPS

    def check_memory(self, estimate: float, what: str) -> None:
        """Refuse unless ``estimate`` [bytes] fits ``max_memory``; ``what`` says what needs it."""
        if not estimate <= self.max_memory:
            raise BudgetExceeded(
                f"{what} would need about {format_size(estimate)} of memory, over the limit of "
                f"{format_size(self.max_memory)}; raise it with --max-memory {_size_above(estimate)}",
                what="memory", estimate=estimate, limit=self.max_memory, option="--max-memory",
            )  # fmt: skip

    def check_runs(self, runs: int, what: str) -> None:
        """Refuse unless ``runs`` fits ``max_runs``."""
        if runs > self.max_runs:
            raise BudgetExceeded(
                f"{what} would queue {runs} runs, over the limit of {self.max_runs}; "
                f"raise it with --max-runs {runs}",
                what="runs", estimate=runs, limit=self.max_runs, option="--max-runs",
            )  # fmt: skip

    def check_simulation(
        self,
        duration: float,
        control_period: float,
        integration_step: float,
        *,
        runs: int = 1,
        columns: int = RECORD_COLUMNS,
        what: str,
    ) -> None:
        """Refuse a run (or ``runs`` runs held at once) whose steps or record exceed the budget.

        Args:
            duration: simulated time of a run [s].
            control_period: controller period, one record row each [s].
            integration_step: plant step [s].
            runs: runs whose records are held at the same time.
            columns: columns of a record.
            what: the work, in words, for the message.
        """
        steps = simulation_steps(duration, integration_step)
        if steps > self.max_steps:
            raise BudgetExceeded(
                f"{what} would take {steps:.3g} integration steps a run "
                f"({duration:g} s at {integration_step:g} s), "
                f"over the limit of {self.max_steps:.3g}; raise it with --max-steps {_round_up(steps):.0f}",
                what="steps", estimate=steps, limit=self.max_steps, option="--max-steps",
            )  # fmt: skip
        self.check_memory(simulation_memory(duration, control_period, runs=runs, columns=columns), what)


def simulation_steps(duration: float, integration_step: float) -> float:
    """Plant integration steps of one run."""
    return math.ceil(duration / integration_step)


def simulation_memory(
    duration: float, control_period: float, *, runs: int = 1, columns: int = RECORD_COLUMNS
) -> float:
    """Memory of ``runs`` records held at once, each ``duration / control_period + 1`` samples [bytes]."""
    samples = duration / control_period + 1.0
    return BASE_MEMORY + runs * samples * columns * BYTES_PER_CELL


def batch_memory(runs: int, duration: float, control_period: float) -> float:
    """Memory of the batch path over ``runs`` starts [bytes]."""
    samples = duration / control_period + 1.0
    return BASE_MEMORY + runs * samples * BATCH_FLOATS_PER_SAMPLE * 8


def disturbance_memory(pairs: int, samples_per_period: int) -> float:
    """Memory of the disturbance study over ``pairs`` (period, speed) pairs [bytes]."""
    return BASE_MEMORY + pairs * samples_per_period * DISTURBANCE_FLOATS_PER_SAMPLE * 8


def add_budget_arguments(parser: argparse.ArgumentParser, *, runs: bool = True, steps: bool = True) -> None:
    """Add ``--max-memory`` (and ``--max-runs``, ``--max-steps``) to a command."""
    group = parser.add_argument_group("budgets (checked before any work)")
    group.add_argument(
        "--max-memory",
        metavar="SIZE",
        help=f"memory the command may plan to use, e.g. 4GB (default: {format_size(DEFAULT_MAX_MEMORY)})",
    )
    if runs:
        group.add_argument(
            "--max-runs", metavar="N", help=f"closed-loop runs it may queue (default: {DEFAULT_MAX_RUNS})"
        )
    if steps:
        group.add_argument(
            "--max-steps",
            metavar="N",
            help=f"plant integration steps in one run (default: {DEFAULT_MAX_STEPS:.0e})",
        )


def budget_from_args(args: argparse.Namespace) -> Budget:
    """The budget the options ask for (the defaults where not given).

    Raises:
        ParameterError: a limit that is not a positive size or count.
    """
    memory = getattr(args, "max_memory", None)
    runs = getattr(args, "max_runs", None)
    steps = getattr(args, "max_steps", None)
    return Budget(
        max_memory=DEFAULT_MAX_MEMORY if memory is None else parse_size("--max-memory", memory),
        max_runs=DEFAULT_MAX_RUNS if runs is None else _count("--max-runs", runs),
        max_steps=DEFAULT_MAX_STEPS if steps is None else _count("--max-steps", steps),
    )


def parse_size(option: str, text: str) -> int:
    """``4GB``, ``512M``, ``1e9`` to bytes (powers of 1024 for the units).

    Raises:
        ParameterError: naming the option, for anything else.
    """
    match = _SIZE.match(str(text).lower())
    expected = "a size > 0 such as 4GB, 512MB or a number of bytes"
    if match is None or match.group(2) not in _UNITS:
        raise ParameterError(option, text, expected)
    size = float(match.group(1)) * _UNITS[match.group(2)]
    if not math.isfinite(size) or size < 1:
        raise ParameterError(option, text, expected)
    return int(size)


def format_size(size: float) -> str:
    """Bytes as ``1.5 GB`` (powers of 1024), for messages."""
    for unit, factor in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("kB", 2**10)):
        if size >= factor:
            return f"{size / factor:.3g} {unit}"
    return f"{size:.0f} B"


def _size_above(size: float) -> str:
    """A size to type after ``--max-memory`` that covers ``size`` [bytes]."""
    if size >= 2**30:
        return f"{math.ceil(size / 2**30)}GB"
    return f"{math.ceil(size / 2**20)}MB"


def _round_up(value: float) -> float:
    """A round number above ``value``, for the suggestion in a message."""
    scale = 10 ** math.floor(math.log10(max(value, 1.0)))
    return math.ceil(value / scale) * scale


def _count(option: str, text: str) -> int:
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(option, text, "an integer >= 1") from None
    if not math.isfinite(value) or value < 1 or value != int(value):
        raise ParameterError(option, text, "an integer >= 1")
    return int(value)
