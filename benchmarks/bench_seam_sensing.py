"""Benchmark the seam sensing stage: a 60 s run with the laser scanner against the same run without it.

Run: ``python benchmarks/bench_seam_sensing.py [--repetitions N] [--without-weld-only]``.
The ``straight`` preset with the lever-arm-aware QP on a seam deviating by
``sine:amplitude=0.005,period=1.0``, run three ways, interleaved over the repetitions:
without a seam sensing stage (the controller is given the true seam: the peer), with
the ideal stage (which only records the believed seam and the normal-plane errors) and
with the laser scanner and the believed seam. Times are CPU times
(``time.process_time``: the machine may be shared) and the ratios are medians of each
repetition's ratio to its own peer run; the stage's own time is what its ``sense`` and
``row`` took, per control period. The target is at most 1.20 for the laser.

Twice: as :func:`wmm.sim.simulate` runs it (with the weld stage, whose closest point on
the deviated seam is most of a run's time), and with the weld stage left out (the loop
without it, so the seam stage's share is not hidden by it).
"""

from __future__ import annotations

import argparse
import statistics
import time

from wmm.control.qp import QPController, QPSettings
from wmm.robot import load_robot
from wmm.sim import Kernel, Scenario, preset, with_seam_deviation
from wmm.sim.stages import IdealActuation, Stage, TerrainStage, seam_stages, weld_stage

REPETITIONS = 3
DURATION = 60.0  # [s] simulated
TARGET = 1.20
ROBOT = load_robot()


def timed(stage: Stage, totals: list[float]) -> Stage:
    """``stage`` with its ``sense`` and ``row`` adding their CPU time [s] to ``totals[0]``."""
    for name in ("sense", "row"):
        method = getattr(stage, name)

        def wrapper(*args: object, method=method) -> object:  # noqa: ANN001
            start = time.process_time()
            try:
                return method(*args)
            finally:
                totals[0] += time.process_time() - start

        setattr(stage, name, wrapper)
    return stage


def run(scenario: Scenario, *, weld: bool) -> tuple[float, float]:
    """One run's CPU time [s] and its seam stage's own CPU time [s], the stages as ``simulate`` has them."""
    totals = [0.0]
    stages = (*(timed(stage, totals) for stage in seam_stages(scenario)), TerrainStage(scenario))
    if weld:
        stages += (weld_stage(scenario),)
    controller = QPController(QPSettings.lever_arm_aware())
    kernel = Kernel(scenario, controller, ROBOT, stages=stages, actuation=IdealActuation())
    start = time.process_time()
    kernel.run()
    return time.process_time() - start, totals[0]


def table(runs: dict[str, Scenario], *, weld: bool, repetitions: int) -> None:
    """Print one table of medians and ratios."""
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in runs}
    for _ in range(repetitions):
        for name, scenario in runs.items():
            times[name].append(run(scenario, weld=weld))
    peers = [total for total, _ in times["no seam stage (peer)"]]
    periods = DURATION / next(iter(runs.values())).control_period
    print(f"\n{'with' if weld else 'without'} the weld stage")
    print(
        f"| run ({DURATION:g} s, lever, straight) | median CPU [s] | ratio to the peer | stage [us/period] |"
    )
    print("|---|---|---|---|")
    for name, values in times.items():
        ratio = statistics.median(total / peer for (total, _), peer in zip(values, peers, strict=True))
        own = statistics.median(stage for _, stage in values) / periods * 1e6
        print(f"| {name} | {statistics.median(t for t, _ in values):.2f} | {ratio:.3f} | {own:.0f} |")


def main() -> None:
    """Print the tables, with and without the weld stage."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repetitions", type=int, default=REPETITIONS, help="runs of each kind")
    parser.add_argument("--without-weld-only", action="store_true", help="skip the table with the weld stage")
    options = parser.parse_args()
    deviated = with_seam_deviation(preset("straight", duration=DURATION), "sine:amplitude=0.005,period=1.0")
    runs = {
        "no seam stage (peer)": deviated.with_changes(drawing=None),
        "ideal stage": deviated,
        "laser stage": deviated.with_changes(seam_sensor="laser"),
    }
    table(runs, weld=False, repetitions=options.repetitions)
    if not options.without_weld_only:
        table(runs, weld=True, repetitions=options.repetitions)
    print(f"target: laser stage at most {TARGET:.2f} x the peer")


if __name__ == "__main__":
    main()
