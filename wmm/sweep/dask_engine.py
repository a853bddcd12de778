"""Tasks on Dask distributed: :class:`DaskEngine` (``pip install 'wmm[distributed]'``).

With a scheduler address the tasks go to that cluster; without one the engine
starts a :class:`distributed.LocalCluster` of worker processes bound to 127.0.0.1
(no dashboard), and closes it afterwards. Dask re-runs a task whose worker died
on another worker and, after ``distributed.scheduler.allowed-failures`` deaths,
fails only that task (``KilledWorker``): it becomes the task's
:class:`~wmm.sweep.engine.TaskFailure`.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Callable, Sequence
from typing import Any

from wmm.exceptions import ParameterError, WmmError
from wmm.sweep.engine import Engine, TaskFailure, _weight
from wmm.sweep.local import _cores
from wmm.sweep.progress import Progress

#: The only address a local cluster listens on.
LOCAL_HOST = "127.0.0.1"


class DaskEngine(Engine):
    """Tasks on a Dask cluster: a running one, or a local one bound to 127.0.0.1.

    Args:
        scheduler: the scheduler's address (``"tcp://10.0.0.5:8786"``); None for a local cluster.
        workers: worker processes of the local cluster; all cores if None. With a
            scheduler, how many chunks a batch is cut into (all cores if None).
    """

    name = "dask"

    def __init__(self, scheduler: str | None = None, *, workers: int | None = None) -> None:
        if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
            raise ParameterError("scheduler", scheduler, "a scheduler address such as tcp://host:8786")
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ParameterError("workers", workers, "an integer >= 1, or None for all cores")
        self.scheduler = scheduler
        self._workers = workers if workers is not None else _cores()

    @property
    def workers(self) -> int:
        """Workers of the local cluster (or chunks of a batch on a remote one)."""
        return self._workers

    @staticmethod
    def _distributed() -> Any:
        try:
            import distributed
        except ImportError:
            raise WmmError("the Dask engine needs dask.distributed: pip install 'wmm[distributed]'") from None
        return distributed

    def map(
        self,
        function: Callable[[Any], Any],
        items: Sequence[Any],
        *,
        progress: Progress | None = None,
        weights: Sequence[int] | None = None,
    ) -> list[Any]:
        """See :meth:`Engine.map`."""
        distributed = self._distributed()
        outcomes: dict[int, Any] = {}
        with contextlib.ExitStack() as stack:
            if self.scheduler is None:
                cluster = stack.enter_context(
                    distributed.LocalCluster(
                        n_workers=self._workers,
                        threads_per_worker=1,
                        processes=True,
                        host=LOCAL_HOST,
                        dashboard_address=None,
                        silence_logs=logging.ERROR,
                    )
                )
                client = stack.enter_context(distributed.Client(cluster))
            else:
                try:
                    client = stack.enter_context(distributed.Client(self.scheduler, timeout="10s"))
                except OSError as error:
                    raise ParameterError(
                        "scheduler", self.scheduler, f"a reachable Dask scheduler ({error})"
                    ) from None
            futures = client.map(function, list(items), pure=False)
            index_of = {future.key: index for index, future in enumerate(futures)}
            for future in distributed.as_completed(futures):
                index = index_of[future.key]
                try:
                    outcomes[index] = future.result()
                except Exception as error:  # noqa: BLE001 - the task's failure (KilledWorker, ...)
                    outcomes[index] = TaskFailure.of(error)
                if progress is not None:
                    progress.update(_weight(weights, index))
        return [outcomes[index] for index in range(len(items))]
