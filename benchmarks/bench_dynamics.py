"""Benchmark the dynamics package: the disturbance study against raw Pinocchio RNEA calls.

Run: ``python benchmarks/bench_dynamics.py``. Prints the median wall time over
repetitions of raw ``pinocchio.rnea`` and ``computeGeneralizedGravity`` calls (the
peer: what the study cannot beat), of :func:`wmm.dynamics.disturbance_torques` per
sample, and of the 20 x 20 study at 64 samples per period (25 600 samples), whose
target is at most 5 s.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from wmm.dynamics import disturbance_study, disturbance_torques, terrain_motion
from wmm.robot import load_robot
from wmm.terrain import SineProfile

REPETITIONS = 5
N_CALLS = 25_600  # raw calls and samples: as many as the 20 x 20 x 64 study
GRID = 20  # periods and speeds
SAMPLES_PER_PERIOD = 64
TARGET = 5.0  # [s] for the 20 x 20 study


def median_seconds(function: Callable[[], object]) -> float:
    """Return the median wall time of ``function()`` over the repetitions [s]."""
    function()  # warm-up
    times = []
    for _ in range(REPETITIONS):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    """Print the table of medians."""
    robot = load_robot()
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(0)
    q, v, a = robot.configuration(), rng.normal(size=robot.nv), rng.normal(size=robot.nv)
    zero = np.zeros(robot.nv)
    motion = terrain_motion(
        robot, SineProfile(0.005, 0.5), np.linspace(0.0, 0.5, N_CALLS, endpoint=False), 0.1
    )
    periods, speeds = np.geomspace(0.1, 5.0, GRID), np.geomspace(0.02, 0.5, GRID)

    def raw_rnea() -> None:
        for _ in range(N_CALLS):
            pin.rnea(model, data, q, v, a)

    def raw_gravity() -> None:
        for _ in range(N_CALLS):
            pin.computeGeneralizedGravity(model, data, q)

    def study() -> object:
        return disturbance_study(periods, speeds, robot=robot, samples_per_period=SAMPLES_PER_PERIOD)

    cases: list[tuple[str, Callable[[], object], int]] = [
        ("pinocchio.rnea (peer)", raw_rnea, N_CALLS),
        (
            "pinocchio.rnea(q, 0, 0)",
            lambda: [pin.rnea(model, data, q, zero, zero) for _ in range(N_CALLS)],
            N_CALLS,
        ),
        ("pinocchio.computeGeneralizedGravity", raw_gravity, N_CALLS),
        (
            "terrain_motion (vectorised)",
            lambda: terrain_motion(robot, SineProfile(0.005, 0.5), motion.s, 0.1),
            N_CALLS,
        ),
        ("disturbance_torques", lambda: disturbance_torques(robot, motion.q, motion.v, motion.a), N_CALLS),
        (
            f"disturbance_study {GRID} x {GRID} x {SAMPLES_PER_PERIOD}",
            study,
            GRID * GRID * SAMPLES_PER_PERIOD,
        ),
    ]
    print(f"median of {REPETITIONS} repetitions")
    print(f"{'operation':44s} {'calls':>7s} {'median [s]':>11s} {'per call [us]':>14s}")
    results = {}
    for name, function, count in cases:
        seconds = median_seconds(function)
        results[name] = seconds
        print(f"{name:44s} {count:7d} {seconds:11.4f} {1e6 * seconds / count:14.2f}")
    study_seconds = results[cases[-1][0]]
    peer = results[cases[0][0]]
    verdict = "within" if study_seconds <= TARGET else "OVER"
    print(
        f"\nstudy: {study_seconds:.2f} s for {GRID * GRID * SAMPLES_PER_PERIOD} samples,"
        f" {verdict} the {TARGET:g} s target; {study_seconds / peer:.1f} x the raw rnea loop"
        " (5 RNEA per sample, plus the floor)"
    )


if __name__ == "__main__":
    main()
