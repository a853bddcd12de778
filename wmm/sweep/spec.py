"""One run of a sweep: :class:`RunSpec` (what to run), :class:`RunRecord` (what came out), :func:`run_spec`.

A spec is a small frozen dataclass of plain values, so it pickles to any worker
(a process, a Dask worker, another machine) and the run it names is the same
everywhere: the simulator is deterministic, so a spec gives the same record bit
for bit on every engine. :func:`run_spec` never raises for a failed run: the
failure is the record's ``error``, and the sweep goes on.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass

from wmm.exceptions import SimulationError
from wmm.sim.simulator import simulate
from wmm.sweep.parameters import Value, build_controller, build_scenario

logger = logging.getLogger(__name__)

#: The summary numbers a sweep keeps of each run, in table order (see :func:`wmm.sim.summarize`).
METRICS = (
    "peak_position_error",  # [m]
    "rms_position_error",  # [m]
    "settling_time",  # [s]; empty when the run never settles
    "final_position_error",  # [m]
    "peak_e1",  # [m]
    "peak_e2",  # [m]
    "peak_e3",  # [m]
    "peak_e4",  # [rad]
    "final_e1",  # [m]
    "final_e2",  # [m]
    "final_e3",  # [m]
    "final_e4",  # [rad]
    "final_P_mx",  # [m]
    "peak_wheel_rate",  # [rad/s]
    "peak_joint_rate",  # [rad/s]
    "max_V_increase",  # [m^2]
    "max_V_increase_relative",  # [-]
    "saturation_count",  # [-]
    "n_samples",  # [-]
    "duration",  # [s]
    "weld_within_bands",  # [-], summary["weld"]["within_bands"]; empty from the batch path
)


@dataclass(frozen=True)
class RunSpec:
    """One run: its place in the sweep, its seed and every parameter's value.

    Attributes:
        index: position of the run in its sweep (0-based); the table's row order.
        seed: the run's own seed, drawn from the sweep's seed with numpy's
            ``SeedSequence``; handed to the stochastic parts of a run (sensor noise),
            of which the deterministic simulator has none yet.
        values: (name, value) for every parameter of :data:`~wmm.sweep.parameters.PARAMETERS`.
    """

    index: int
    seed: int
    values: tuple[tuple[str, Value], ...]

    @property
    def mapping(self) -> dict[str, Value]:
        """The values as a dictionary."""
        return dict(self.values)


@dataclass(frozen=True)
class RunRecord:
    """What a run gave: its metrics, or why it failed.

    Attributes:
        index: the spec's index.
        metrics: one value per name of :data:`METRICS`; None for a number the run
            does not have (a settling time of a run that never settles; every metric
            of a failed run).
        error: ``"<ExceptionType>: <message>"`` for a failed run, else None.
    """

    index: int
    metrics: tuple[float | None, ...]
    error: str | None = None

    @classmethod
    def from_summary(cls, index: int, summary: Mapping[str, object]) -> RunRecord:
        """The record of a run that finished, from its summary (:func:`wmm.sim.summarize`)."""
        return cls(index, tuple(_number(_metric(summary, name)) for name in METRICS))

    @classmethod
    def failed(cls, index: int, error: BaseException | str, *, size: int | None = None) -> RunRecord:
        """The record of a run that failed with ``error`` (an exception, or a message).

        ``size`` is the number of metrics (None: those of :data:`METRICS`).
        """
        message = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
        return cls(index, (None,) * (len(METRICS) if size is None else size), " ".join(message.split()))


def _metric(summary: Mapping[str, object], name: str) -> object:
    """A summary's number by metric name; ``weld_<key>`` is ``summary["weld"][key]``."""
    if name.startswith("weld_"):
        weld = summary.get("weld")
        return weld.get(name[len("weld_") :]) if isinstance(weld, Mapping) else None
    return summary.get(name)


def _number(value: object) -> float | None:
    if value is None:
        return None
    number = float(value)  # type: ignore[arg-type]  # summaries hold numbers
    return number if math.isfinite(number) else None


def run_spec(spec: RunSpec) -> RunRecord:
    """Simulate one run with the per-run (Pinocchio) simulator; a failure becomes the record's error.

    Any exception of the run (a :class:`~wmm.exceptions.SimulationError`, a bad
    parameter, a bug) is caught and recorded; KeyboardInterrupt and SystemExit are not.
    """
    values = spec.mapping
    try:
        scenario = build_scenario(values, name=f"run{spec.index}", seed=spec.seed)
        result = simulate(scenario, build_controller(values, scenario))
    except SimulationError as error:
        logger.info("run %d stopped: %s", spec.index, error)
        return RunRecord.failed(spec.index, error)
    except Exception as error:  # noqa: BLE001 - a failed run must not stop the sweep
        logger.warning("run %d failed: %s: %s", spec.index, type(error).__name__, error)
        return RunRecord.failed(spec.index, error)
    return RunRecord.from_summary(spec.index, result.summary)
