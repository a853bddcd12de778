"""Benchmark the terrain observer: one update against the chord estimator's, and a closed-loop run.

Run: ``python benchmarks/bench_observer.py [--run-seconds S]``. Prints two tables:

1. the median time of one control period's update (tilt, gyro and accelerometer
   fused, the estimate with its covariance) of :class:`~wmm.estimation.TerrainObserver`,
   and of the chord estimator with its two slope trackers (what ``--estimator chord``
   does each period), over repetitions, and their ratio (the median of the ratios
   of repetitions run one after the other, observer then chord);
2. the wall time of the same ``terrain`` run (default 60 s simulated) with true
   compensation and with the observer, and their ratio (likewise paired).

Both are measured in the same process, the peers' repetitions interleaved, so that
the machine's load moves both alike. The issue's targets: one update at most 20 us
(written on a machine where the chord peer took about 8 us: a ratio of 2.5), a run
with the observer at most 1.3 times the run with true compensation.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

from wmm.estimation import TerrainObserver
from wmm.sensors import ImuReading
from wmm.terrain import ChordEstimator, SlopeTracker

REPETITIONS = 7
STEPS = 2000  # updates per repetition
PERIOD = 0.01  # [s]
SPEED = 0.1  # [m/s]


def paired_seconds(
    first: Callable[[], object], second: Callable[[], object], repetitions: int = REPETITIONS
) -> tuple[float, float, float]:
    """Median wall times [s] of ``first()`` and ``second()`` run in turn, and the median of their ratios."""
    first()
    second()  # warm-up
    times: list[tuple[float, float]] = []
    for _ in range(repetitions):
        pair = []
        for function in (first, second):
            start = time.perf_counter()
            function()
            pair.append(time.perf_counter() - start)
        times.append((pair[0], pair[1]))
    return (
        statistics.median(a for a, _ in times),
        statistics.median(b for _, b in times),
        statistics.median(a / b for a, b in times),
    )


def observer_updates() -> None:
    """STEPS updates of the observer on a gentle floor."""
    observer = TerrainObserver()
    observer.start(0.59, (0.44, 0.59))
    for k in range(STEPS):
        pitch = 0.01 * math.sin(0.01 * k)
        observer.step(PERIOD, SPEED * PERIOD, tilt=pitch, imu=ImuReading(0.0, 0.0, 9.80665))


def chord_updates() -> None:
    """STEPS updates of the chord estimator and its two slope trackers."""
    chord = ChordEstimator(0.2, rate_bandwidth=None, window=0.02)
    trackers = (SlopeTracker(20.0), SlopeTracker(20.0))
    for k in range(STEPS):
        pitch = 0.01 * math.sin(0.01 * k)
        estimate = chord.update(pitch, SPEED * PERIOD, PERIOD)
        trackers[0].update(estimate.d0, SPEED * PERIOD)
        trackers[1].update(estimate.theta1, SPEED * PERIOD)


def closed_loop(seconds: float) -> tuple[float, float, float]:
    """Wall times [s] of the terrain preset with the observer and with true compensation, and their ratio."""
    from wmm.robot import load_robot
    from wmm.sim import preset, simulate

    robot = load_robot()
    estimated, true = (
        preset("terrain", robot=robot, duration=seconds, compensation=compensation)
        for compensation in ("estimated", "true")
    )
    return paired_seconds(
        lambda: simulate(estimated, robot=robot), lambda: simulate(true, robot=robot), repetitions=3
    )


def main() -> None:
    """Print both tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--run-seconds", type=float, default=60.0, help="simulated time of the closed-loop runs [s]"
    )
    args = parser.parse_args()
    observer, chord, ratio = paired_seconds(observer_updates, chord_updates)
    print(f"one control period's update (median of {REPETITIONS} x {STEPS})")
    print(f"  {'observer (tilt, gyro, accelerometer)':40s} {observer / STEPS * 1e6:8.1f} us")
    print(f"  {'chord estimator and its trackers':40s} {chord / STEPS * 1e6:8.1f} us")
    print(f"  {'ratio (target <= 2.5, 20 us over 8 us)':40s} {ratio:8.2f}")
    estimated, true, ratio = closed_loop(args.run_seconds)
    print(f"closed loop, terrain preset, {args.run_seconds:g} s simulated (median of 3)")
    print(f"  {'true compensation':40s} {true:8.2f} s")
    print(f"  {'estimated, the observer':40s} {estimated:8.2f} s")
    print(f"  {'ratio (target <= 1.3)':40s} {ratio:8.2f}")


if __name__ == "__main__":
    main()
