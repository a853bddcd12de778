"""Benchmark: what the weld stage costs a 30 s run, and the weld report computed after a run.

Each repetition runs the preset without and with the weld stage back to back and
times both in CPU time (``time.process_time``: the machine is shared), so the ratio
of a pair is taken under the same load; the table gives medians over repetitions.
"""

from __future__ import annotations

import statistics
import time

from wmm.control import LyapunovController
from wmm.robot import load_robot
from wmm.sim import Kernel, preset
from wmm.sim.stages import IdealActuation, TerrainStage, weld_stage
from wmm.weld import default_procedure, weld_report

RUN_DURATION = 30.0  # simulated time per run [s]
REPETITIONS = 7
PRESETS = ("straight", "arc", "corner")


def run_once(robot, scenario, *, weld: bool):  # noqa: ANN001, ANN201
    stages = (TerrainStage(scenario), weld_stage(scenario)) if weld else (TerrainStage(scenario),)
    kernel = Kernel(
        scenario, LyapunovController(scenario.gains), robot, stages=stages, actuation=IdealActuation()
    )
    return kernel.run()


def cpu_time(task) -> float:  # noqa: ANN001
    start = time.process_time()
    task()
    return time.process_time() - start


def main() -> None:
    robot = load_robot()
    header = f"{'preset':10s} {'without weld [s]':>17s} {'with weld [s]':>14s} {'ratio':>6s}"
    print(header + f" {'weld share of a run':>20s} {'weld_report after [s]':>22s}")
    procedure = default_procedure()
    for name in PRESETS:
        scenario = preset(name, robot=robot, duration=RUN_DURATION)
        run_once(robot, scenario, weld=True)  # warm up (imports, caches)
        pairs = [
            (
                cpu_time(lambda scenario=scenario: run_once(robot, scenario, weld=False)),
                cpu_time(lambda scenario=scenario: run_once(robot, scenario, weld=True)),
            )
            for _ in range(REPETITIONS)
        ]
        without = statistics.median(a for a, _ in pairs)
        with_weld = statistics.median(b for _, b in pairs)
        ratio = statistics.median(b / a for a, b in pairs)
        share = statistics.median(1.0 - a / b for a, b in pairs)
        result = run_once(robot, scenario, weld=False)
        after = statistics.median(
            cpu_time(
                lambda result=result, scenario=scenario: weld_report(
                    result, procedure, seam=scenario.seam, robot=robot
                )
            )
            for _ in range(REPETITIONS)
        )
        print(
            f"{name:10s} {without:17.3f} {with_weld:14.3f} {ratio:6.3f} {100.0 * share:19.1f}% {after:22.3f}"
        )
    print(
        f"(CPU time, medians of {REPETITIONS} back-to-back pairs of {RUN_DURATION:g} s runs, the thesis's"
        " law, 10 ms control; share = 1 - without / with)"
    )


if __name__ == "__main__":
    main()
