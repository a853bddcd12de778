"""Running a sweep: :func:`run_sweep`, per run or in batches, on any engine, into a :class:`SweepTable`.

Per run, every :class:`~wmm.sweep.spec.RunSpec` is one task (:func:`run_spec`,
the Pinocchio simulator). With ``batch=True`` the specs are cut into one chunk per
worker and each chunk is one task (:func:`run_batch`): the closed-form batch path
(:func:`~wmm.sweep.batch.simulate_batch`) for the runs it can take (the Lyapunov
law on flat ground), the per-run simulator for the others. Either way a failed
run is a row with its error, and the table is the same on every engine.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from concurrent.futures import Executor

import numpy as np

from wmm.exceptions import ParameterError
from wmm.sim.scenario import Scenario
from wmm.sweep.batch import batch_unsupported, simulate_batch
from wmm.sweep.engine import Engine, TaskFailure
from wmm.sweep.factory import make_engine
from wmm.sweep.parameters import build_scenario
from wmm.sweep.progress import Progress
from wmm.sweep.space import Sweep
from wmm.sweep.spec import METRICS, RunRecord, RunSpec, run_spec
from wmm.sweep.table import SweepTable

logger = logging.getLogger(__name__)


def run_batch(specs: tuple[RunSpec, ...]) -> tuple[RunRecord, ...]:
    """Run a chunk of specs: the batch path for those it takes, :func:`run_spec` for the rest."""
    records: dict[int, RunRecord] = {}
    groups: dict[tuple[float, float, int], list[tuple[RunSpec, Scenario]]] = {}
    for spec in specs:
        values = spec.mapping
        try:
            scenario = build_scenario(values, name=f"run{spec.index}", seed=spec.seed)
        except Exception as error:  # noqa: BLE001 - a failed run must not stop the sweep
            records[spec.index] = RunRecord.failed(spec.index, error)
            continue
        if values["controller"] != "lyapunov" or batch_unsupported(scenario) is not None:
            records[spec.index] = run_spec(spec)
            continue
        key = (scenario.control_period, scenario.integration_step, scenario.control_steps)
        groups.setdefault(key, []).append((spec, scenario))
    for members in groups.values():
        result = simulate_batch([scenario for _, scenario in members])
        for (spec, _), summary, message in zip(members, result.summaries, result.errors, strict=True):
            if message is not None or summary is None:
                records[spec.index] = RunRecord.failed(spec.index, message or "no summary")
            else:
                records[spec.index] = RunRecord.from_summary(spec.index, summary)
    return tuple(records[spec.index] for spec in specs)


def run_sweep(
    sweep: Sweep,
    *,
    engine: str | Engine | Executor | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    batch: bool = False,
    progress: bool | None = None,
    task: Callable[[RunSpec], RunRecord] = run_spec,
    metrics: tuple[str, ...] = METRICS,
) -> SweepTable:
    """Run every point of ``sweep`` and collect the table.

    Args:
        sweep: what to run.
        engine: ``"processes"`` (None: local processes, all cores), ``"serial"``,
            ``"dask"``, an :class:`~wmm.sweep.engine.Engine` or any ``Executor``.
        workers: processes or Dask workers; all cores if None.
        scheduler: a Dask scheduler's address (with ``engine="dask"``); None starts a
            local cluster bound to 127.0.0.1.
        batch: run the Lyapunov law on flat ground in closed form, vectorised
            (:mod:`wmm.sweep.batch`); other runs still go per run.
        progress: a bar on stderr: True, False, or None for a terminal and a long sweep.
        task: what runs one spec (a picklable module-level function): :func:`run_spec`, or
            a study's own, whose records hold ``metrics`` (``wmm.sweep.observer_study``).
        metrics: the names of the task's records' metrics, in order (the table's columns).

    Returns:
        One row per run, in the sweep's order.

    Raises:
        ParameterError: a bad engine or option (the batch path with a task of one's own).
    """
    if batch and (task is not run_spec or metrics != METRICS):
        raise ParameterError("batch", batch, "False with a task or metrics other than run_spec's")
    chosen = make_engine(engine, workers=workers, scheduler=scheduler)
    specs = sweep.specs()
    records: list[RunRecord]
    with Progress(len(specs), enabled=progress, label=f"sweep ({chosen.name})") as bar:
        if batch:
            count = max(1, min(chosen.workers, len(specs)))
            chunks = [
                tuple(specs[k] for k in part.tolist())
                for part in np.array_split(np.arange(len(specs)), count)
            ]
            chunks = [chunk for chunk in chunks if chunk]
            outcomes = chosen.map(run_batch, chunks, progress=bar, weights=[len(c) for c in chunks])
            records = []
            for chunk, outcome in zip(chunks, outcomes, strict=True):
                if isinstance(outcome, TaskFailure):
                    records += [RunRecord.failed(spec.index, outcome.message) for spec in chunk]
                else:
                    records += list(outcome)
        else:
            outcomes = chosen.map(task, specs, progress=bar)
            records = [
                RunRecord.failed(spec.index, outcome.message, size=len(metrics))
                if isinstance(outcome, TaskFailure)
                else outcome
                for spec, outcome in zip(specs, outcomes, strict=True)
            ]
    failed = sum(record.error is not None for record in records)
    if failed:
        logger.info("%d of %d runs failed", failed, len(records))
    return table_of(sweep, specs, records, metrics=metrics)


def table_of(
    sweep: Sweep,
    specs: Sequence[RunSpec],
    records: Sequence[RunRecord],
    *,
    metrics: tuple[str, ...] = METRICS,
) -> SweepTable:
    """The table of a sweep's records (in spec order), whose metrics are named ``metrics``."""
    by_index = {record.index: record for record in records}
    rows = []
    for spec, point in zip(specs, sweep.points, strict=True):
        record = by_index[spec.index]
        rows.append((*point, *record.metrics, record.error))
    return SweepTable(sweep.names, metrics, tuple(rows))
