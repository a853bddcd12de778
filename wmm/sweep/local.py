"""Engines on this machine: :class:`SerialEngine`, :class:`ProcessEngine`, :class:`ExecutorEngine`.

:class:`ProcessEngine` runs tasks in worker processes started with ``spawn`` (or
``forkserver``): never ``fork``, which copies a parent's Pinocchio and thread
state. When a worker dies (a segfault, ``os._exit``, the OOM killer) the
standard pool breaks and every unfinished task with it; this engine keeps at
most one task per worker in flight, so only those few are suspects, re-runs
each suspect alone in a fresh process, and records a :class:`TaskFailure` for
the one that kills its worker again. The other tasks go on.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, as_completed, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from wmm.exceptions import ParameterError
from wmm.sweep.engine import Engine, TaskFailure, _weight
from wmm.sweep.progress import Progress

logger = logging.getLogger(__name__)

CONTEXTS = ("spawn", "forkserver")
_DIED = "the worker process died running this task: "


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class SerialEngine(Engine):
    """Every task in this process, one after the other."""

    name = "serial"

    @property
    def workers(self) -> int:
        """One."""
        return 1

    def map(
        self,
        function: Callable[[Any], Any],
        items: Sequence[Any],
        *,
        progress: Progress | None = None,
        weights: Sequence[int] | None = None,
    ) -> list[Any]:
        """See :meth:`Engine.map`."""
        out: list[Any] = []
        for index, item in enumerate(items):
            try:
                out.append(function(item))
            except Exception as error:  # noqa: BLE001 - one task's failure is its own
                out.append(TaskFailure.of(error))
            if progress is not None:
                progress.update(_weight(weights, index))
        return out


class ProcessEngine(Engine):
    """Tasks in local worker processes; a task that kills its worker loses only itself.

    Args:
        workers: number of processes; all the cores this process may use if None.
        context: the multiprocessing start method, ``"spawn"`` or ``"forkserver"``.
    """

    name = "processes"

    def __init__(self, workers: int | None = None, *, context: str = "spawn") -> None:
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ParameterError("workers", workers, "an integer >= 1, or None for all cores")
        if context not in CONTEXTS:
            raise ParameterError("context", context, "one of " + ", ".join(CONTEXTS))
        self._workers = workers if workers is not None else _cores()
        self.context = context

    @property
    def workers(self) -> int:
        """Number of worker processes."""
        return self._workers

    def _pool(self, workers: int) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(self.context))

    def map(
        self,
        function: Callable[[Any], Any],
        items: Sequence[Any],
        *,
        progress: Progress | None = None,
        weights: Sequence[int] | None = None,
    ) -> list[Any]:
        """See :meth:`Engine.map`."""
        outcomes: dict[int, Any] = {}
        queue = deque(range(len(items)))

        def finish(index: int, outcome: Any) -> None:
            outcomes[index] = outcome
            if progress is not None:
                progress.update(_weight(weights, index))

        while queue:
            suspects = self._run_pool(function, items, queue, finish, min(self._workers, len(queue)))
            if suspects:
                logger.warning("a worker died; re-running its %d suspect task(s) alone", len(suspects))
            for index in suspects:
                finish(index, self._run_alone(function, items[index]))
        return [outcomes[index] for index in range(len(items))]

    def _run_pool(
        self,
        function: Callable[[Any], Any],
        items: Sequence[Any],
        queue: deque[int],
        finish: Callable[[int, Any], None],
        workers: int,
    ) -> list[int]:
        """Run from ``queue`` with at most ``workers`` in flight; the tasks in flight if the pool broke."""
        in_flight: dict[Future[Any], int] = {}
        with self._pool(workers) as pool:
            while queue or in_flight:
                while queue and len(in_flight) < workers:
                    index = queue.popleft()
                    in_flight[pool.submit(function, items[index])] = index
                done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                broken = False
                for future in done:
                    error = future.exception()
                    if isinstance(error, BrokenProcessPool):
                        broken = True
                        continue
                    index = in_flight.pop(future)
                    finish(index, TaskFailure.of(error) if error is not None else future.result())
                if broken:
                    return sorted(in_flight.values())
        return []

    def _run_alone(self, function: Callable[[Any], Any], item: Any) -> Any:
        """One task in a fresh single-worker pool: its outcome, or the failure of its worker's death."""
        with self._pool(1) as pool:
            future = pool.submit(function, item)
            try:
                return future.result()
            except BrokenProcessPool as error:
                return TaskFailure.of(error, _DIED)
            except Exception as error:  # noqa: BLE001 - the task's own failure
                return TaskFailure.of(error)


class ExecutorEngine(Engine):
    """Tasks on any ``concurrent.futures.Executor`` the caller owns (and shuts down).

    A task's exception is its own failure. If a worker's death breaks the executor
    (a ``ProcessPoolExecutor``), every unfinished task fails with it: use
    :class:`ProcessEngine` to lose only the one task.

    Args:
        executor: the executor.
        workers: how many tasks it runs at once (for cutting batches); all cores if None.
    """

    name = "executor"

    def __init__(self, executor: Executor, *, workers: int | None = None) -> None:
        if not isinstance(executor, Executor):
            raise ParameterError("executor", executor, "a concurrent.futures.Executor")
        self.executor = executor
        self._workers = workers if workers is not None else int(getattr(executor, "_max_workers", _cores()))

    @property
    def workers(self) -> int:
        """Tasks at once."""
        return self._workers

    def map(
        self,
        function: Callable[[Any], Any],
        items: Sequence[Any],
        *,
        progress: Progress | None = None,
        weights: Sequence[int] | None = None,
    ) -> list[Any]:
        """See :meth:`Engine.map`."""
        futures = {self.executor.submit(function, item): index for index, item in enumerate(items)}
        outcomes: dict[int, Any] = {}
        for future in as_completed(futures):
            index = futures[future]
            error = future.exception()
            outcomes[index] = TaskFailure.of(error) if error is not None else future.result()
            if progress is not None:
                progress.update(_weight(weights, index))
        return [outcomes[index] for index in range(len(items))]
