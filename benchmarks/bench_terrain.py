"""Benchmark the terrain package: evaluation speed, and the estimators' residual errors.

Run: ``python benchmarks/bench_terrain.py``. Prints two tables: the median rate
over repetitions of each operation, and the height error of the estimators on a
5 mm amplitude, 0.5 m period floor travelled at 0.1 m/s.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable

import numpy as np

from wmm.sensors import TiltSensor
from wmm.terrain import (
    ChordEstimator,
    FourierProfile,
    IntegratingEstimator,
    RandomProfile,
    SineProfile,
    TerrainEstimator,
    terrain_joints,
)

N_POINTS = 1_000_000  # points per vectorised call
N_STEPS = 10_000  # calls for the step-wise operations
REPETITIONS = 7
SPEED = 0.1  # [m/s]
CONTROL_PERIOD = 0.01  # [s], the tilt sensor's default sample period
TRAVEL = 5.0  # [m]
SETTLE = 1.0  # [m] left out of the error statistics


def median_seconds(function: Callable[[], object]) -> float:
    """Return the median wall time of ``function()`` over the repetitions [s]."""
    function()  # warm-up
    times = []
    for _ in range(REPETITIONS):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def repeated(step: Callable[[], object], count: int) -> Callable[[], object]:
    """Return a function that calls ``step`` ``count`` times."""
    return lambda: [step() for _ in range(count)]


def speed_table() -> None:
    """Print points per second of the vectorised calls, and calls per second of the steps."""
    rng = np.random.default_rng(0)
    s = np.linspace(0.0, 10.0, N_POINTS)
    fourier = FourierProfile(2.0, 0.0, rng.normal(0, 1e-3, 10), rng.normal(0, 1e-3, 10))
    sines = SineProfile(rng.uniform(0, 1e-3, 10), rng.uniform(0.1, 2.0, 10))
    road = RandomProfile.iso8608("A", length=10.0, seed=0)
    sensor = TiltSensor(seed=0)
    chord = ChordEstimator()
    integrator = IntegratingEstimator()
    vectorised: list[tuple[str, Callable[[], object]]] = [
        ("FourierProfile(10 terms).height", lambda: fourier.height(s)),
        ("FourierProfile(10 terms).curvature", lambda: fourier.curvature(s)),
        ("SineProfile(10 terms).height", lambda: sines.height(s)),
        (f"RandomProfile A ({road.series.n_terms} terms).height", lambda: road.height(s)),
        ("terrain_joints(Fourier, two_contact)", lambda: terrain_joints(fourier, s, SPEED)),
    ]
    stepwise: list[tuple[str, Callable[[], object]]] = [
        ("TiltSensor.measure", lambda: sensor.measure(0.01, CONTROL_PERIOD)),
        ("ChordEstimator.update", lambda: chord.update(0.01, 1e-3, CONTROL_PERIOD)),
        ("IntegratingEstimator.update", lambda: integrator.update(0.01, 1e-3, CONTROL_PERIOD)),
    ]
    print(f"{'operation':44s} {'median [s]':>11s} {'rate [1/s]':>12s}")
    for name, function in vectorised:
        seconds = median_seconds(function)
        print(f"{name:44s} {seconds:11.4f} {N_POINTS / seconds:12.3g}")
    for name, step in stepwise:
        seconds = median_seconds(repeated(step, N_STEPS))
        print(f"{name:44s} {seconds:11.4f} {N_STEPS / seconds:12.3g}")


def height_errors(sensor: TiltSensor, estimator: TerrainEstimator) -> np.ndarray:
    """Return the estimate minus the true axle height after the settling distance [m]."""
    floor = SineProfile(0.005, 0.5)
    t = np.arange(0.0, TRAVEL / SPEED + CONTROL_PERIOD / 2, CONTROL_PERIOD)
    joints = terrain_joints(floor, SPEED * t, SPEED)
    tilt = sensor.measure_series(t, joints.theta1)
    estimates = [estimator.update(tilt[0], 0.0, 0.0).d0]
    for pitch in tilt[1:]:
        estimates.append(estimator.update(pitch, SPEED * CONTROL_PERIOD, CONTROL_PERIOD).d0)
    errors = np.asarray(estimates) - np.asarray(joints.d0)
    return errors[SPEED * t >= SETTLE]


def residual_table() -> None:
    """Print the estimators' height errors with an ideal and the default sensor."""
    floor = SineProfile(0.005, 0.5)
    cases = [
        ("integrating (2.4)", lambda: IntegratingEstimator()),
        ("chord, flat behind start", lambda: ChordEstimator()),
        ("chord, floor behind start known", lambda: ChordEstimator(behind=floor)),
    ]
    print(f"\nheight error on 5 mm / 0.5 m floor, {SPEED} m/s, {CONTROL_PERIOD} s steps [mm]")
    print(f"{'sensor':8s} {'estimator':32s} {'rms':>7s} {'max':>7s} {'mean':>7s} {'std':>7s}")
    for sensor_name, make_sensor in (("ideal", TiltSensor.ideal), ("default", TiltSensor)):
        for name, make_estimator in cases:
            e = 1e3 * height_errors(make_sensor(), make_estimator())
            rms = math.sqrt(float(np.mean(e**2)))
            print(
                f"{sensor_name:8s} {name:32s} {rms:7.3f} {np.abs(e).max():7.3f}"
                f" {e.mean():7.3f} {e.std():7.3f}"
            )


if __name__ == "__main__":
    speed_table()
    residual_table()
