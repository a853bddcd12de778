"""Benchmark: one Lyapunov control step, and a 30 s closed-loop run (10 ms control, 1 ms plant).

Timed in CPU time (``time.process_time``): the machine is shared, and wall time
counts the other processes' turns.
"""

from __future__ import annotations

import statistics
import time

from wmm.control import LyapunovController, Observation
from wmm.robot import RobotState, load_robot
from wmm.sim import preset, simulate

STEP_CALLS = 20_000  # control steps per repetition
RUN_DURATION = 30.0  # simulated time per run [s]
REPETITIONS = 7


def bench_step(robot, name: str) -> float:
    scenario = preset(name, robot=robot)
    state = RobotState(robot, robot.configuration(phi=scenario.start_pose[2]))
    controller = LyapunovController(scenario.gains)
    controller.reset(state)
    observation = Observation(0.0, state, scenario.seam.reference(0.0))
    times = []
    for _ in range(REPETITIONS):
        start = time.process_time()
        for _ in range(STEP_CALLS):
            controller.step(observation)
        times.append((time.process_time() - start) / STEP_CALLS)
    return statistics.median(times)


def bench_run(robot, name: str) -> float:
    scenario = preset(name, robot=robot, duration=RUN_DURATION)
    times = []
    for _ in range(REPETITIONS):
        start = time.process_time()
        simulate(scenario, robot=robot)
        times.append(time.process_time() - start)
    return statistics.median(times)


def main() -> None:
    robot = load_robot()
    print(f"{'preset':10s} {'control step [us]':>18s} {'30 s run [s]':>13s} {'real-time factor':>17s}")
    for name in ("straight", "arc"):
        step, run = bench_step(robot, name), bench_run(robot, name)
        print(f"{name:10s} {step * 1e6:18.2f} {run:13.3f} {RUN_DURATION / run:17.0f}")
    print(
        f"(CPU time, medians of {REPETITIONS} repetitions; control step = errors (2.16), law (2.21),"
        " mapping (2.25))"
    )


if __name__ == "__main__":
    main()
