"""Runs per second of each sweep engine, and the 21 x 21 convergence region of 60 s runs on the batch path.

Prints a table of medians over ``REPEATS`` (wall time, start-up of pools and
clusters included). Target: the 21 x 21 region in at most 10 s on 2 cores with
the batch path.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from wmm.sweep import Sweep, convergence_region, run_sweep

REPEATS = 3
WORKERS = 2
PER_RUN_POINTS = 8  # per-run sweeps: 8 runs of ...
PER_RUN_DURATION = 20.0  # ... 20 s [s]
GRID = 21  # the convergence region: GRID x GRID runs of 60 s


def _median_time(job) -> float:  # noqa: ANN001 - a callable
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        job()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    try:
        import distributed  # noqa: F401

        engines = ("serial", "processes", "dask")
    except ImportError:
        engines = ("serial", "processes")
        print("dask.distributed not installed: no dask rows (pip install 'wmm[distributed]')")
    sweep = Sweep.grid(
        {"heading_offset": np.linspace(0.0, 0.3, PER_RUN_POINTS)}, fixed={"duration": PER_RUN_DURATION}
    )
    rows = []
    for engine in engines:
        seconds = _median_time(lambda e=engine: run_sweep(sweep, engine=e, workers=WORKERS, progress=False))
        rows.append((f"per run, {engine}", sweep.size, PER_RUN_DURATION, seconds))
    big = Sweep.grid(
        {"position_offset": np.linspace(0, 0.02, GRID), "heading_offset": np.linspace(0, 0.3, GRID)},
        fixed={"duration": 60.0},
    )
    for engine in engines:
        seconds = _median_time(
            lambda e=engine: run_sweep(big, engine=e, workers=WORKERS, batch=True, progress=False)
        )
        rows.append((f"batch, {engine}", big.size, 60.0, seconds))
    region = _median_time(
        lambda: convergence_region(
            np.linspace(0, 0.02, GRID), np.linspace(0, 0.3, GRID), workers=WORKERS, progress=False
        )
    )
    print(f"{'engine':<22}{'runs':>6}{'run [s]':>9}{'wall [s]':>10}{'runs/s':>9}{'sim-s/s':>10}")
    for name, runs, duration, seconds in rows:
        rate = runs / seconds
        print(f"{name:<22}{runs:>6}{duration:>9.0f}{seconds:>10.2f}{rate:>9.1f}{rate * duration:>10.0f}")
    verdict = "ok" if region <= 10.0 else "TOO SLOW"
    print(f"convergence region {GRID}x{GRID} x 60 s, batch, {WORKERS} processes: {region:.2f} s "
          f"(target <= 10 s: {verdict})")  # fmt: skip


if __name__ == "__main__":
    main()
