"""Benchmark: the emulated experiment (4.2) of the straight seam, 60 s at the DSP's 5 ms and 10 ms.

Timed in CPU time (``time.process_time``): the machine is shared, and wall time
counts the other processes' turns.
"""

from __future__ import annotations

import statistics
import time

from wmm.robot import load_robot
from wmm.sim import ExperimentSettings, preset, run_experiment

DURATION = 60.0  # simulated time [s]
REPETITIONS = 5
BUDGET = 3.0  # [s] for 60 s at 5 ms


def bench(robot, period: float, settings: ExperimentSettings) -> float:
    scenario = preset("straight", robot=robot, duration=DURATION)
    times = []
    for _ in range(REPETITIONS):
        start = time.process_time()
        run_experiment(scenario, settings=settings, robot=robot)
        times.append(time.process_time() - start)
    return statistics.median(times)


def main() -> None:
    robot = load_robot()
    print(f"{'settings':34s} {'period [ms]':>11s} {'60 s run [s]':>13s} {'real-time factor':>17s}")
    for period in (0.005, 0.01):
        for label, settings in (
            ("full (noise, loops, backlash)", ExperimentSettings(period=period)),
            ("ideal (the simulator's loop)", ExperimentSettings.ideal(period=period)),
        ):
            run = bench(robot, period, settings)
            print(f"{label:34s} {period * 1e3:11.0f} {run:13.3f} {DURATION / run:17.0f}")
    print(f"(CPU time, medians of {REPETITIONS} repetitions; budget {BUDGET:g} s for the full run at 5 ms)")


if __name__ == "__main__":
    main()
