"""Time the seams: building a spline seam, and evaluating references in batches."""

from __future__ import annotations

import math
import timeit

import numpy as np

from wmm.paths import ArcSeam, SplineSeam, StraightSeam, corner_seam

SPEED = 0.1  # welding speed [m/s]
BATCHES = (1, 1_000, 100_000)  # times per reference() call
SPLINE_POINTS = (10, 100, 1_000)  # points per spline seam


def _spline_points(n: int) -> np.ndarray:
    x = np.linspace(0.0, 0.01 * n, n)
    return np.column_stack([x, 0.05 * np.sin(20.0 * x / max(1.0, 0.01 * n)), 0.01 * np.cos(x)])


def _best(statement, repeat: int = 5) -> float:
    """Best time of one call [s]."""
    number = max(1, int(0.2 / max(timeit.timeit(statement, number=1), 1e-9)))
    return min(timeit.repeat(statement, number=number, repeat=repeat)) / number


def main() -> None:
    for n in SPLINE_POINTS:
        points = _spline_points(n)
        seconds = _best(lambda points=points: SplineSeam(points, SPEED))
        print(f"SplineSeam({n} points): {1e3 * seconds:8.3f} ms to build")
    seams = {
        "StraightSeam": StraightSeam([0, 0, 0], 0.3, SPEED),
        "ArcSeam": ArcSeam([0, 0, 0], 0.0, 0.15, SPEED),
        "corner_seam": corner_seam([0, 0, 0], 0.0, [0.5, 0.5], 0.02, SPEED),
        "SplineSeam(100)": SplineSeam(_spline_points(100), SPEED),
    }
    for name, seam in seams.items():
        horizon = min(seam.duration, 60.0)
        for batch in BATCHES:
            t = np.linspace(0.0, horizon, batch) if batch > 1 else 0.5 * horizon
            seconds = _best(lambda seam=seam, t=t: seam.reference(t))
            per_time = seconds / batch
            print(
                f"{name:16s} reference of {batch:6d} times: {1e6 * seconds:10.1f} us "
                f"({1e9 * per_time:8.1f} ns per time)"
            )
    assert math.isfinite(seconds)


if __name__ == "__main__":
    main()
