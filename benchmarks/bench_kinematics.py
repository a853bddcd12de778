"""Time the torch kinematics: raw Pinocchio, the RobotState wrapper, and the batch closed form.

Run: ``python benchmarks/bench_kinematics.py``. Prints medians over repeats
(time.perf_counter_ns): per call for the single-configuration paths, and
configurations per second for the vectorised closed form (torch_tip_moving +
arm_task_jacobian). Targets: the wrapper at most 3 us per call, the batch at
least 1e6 configurations/s.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import pinocchio as pin

from wmm.kinematics import ArmGeometry, arm_task_jacobian, torch_tip_moving
from wmm.robot import RobotState, load_robot

REPEATS = 20  # timed repetitions; the median is reported
CALLS = 10_000  # calls per repetition for the single-configuration paths
BATCH_SIZES = (100_000, 1_000_000)  # configurations per batch call
BATCH_REPEATS = 7
WRAPPER_TARGET_US = 3.0  # [us per call]
BATCH_TARGET = 1e6  # [configurations per second]


def per_call_us(body, calls: int = CALLS, repeats: int = REPEATS) -> float:
    """Median time of one call of ``body`` [us], over ``repeats`` runs of ``calls`` calls."""
    body()  # warm up
    samples = []
    for _ in range(repeats):
        start = time.perf_counter_ns()
        for _ in range(calls):
            body()
        samples.append((time.perf_counter_ns() - start) / calls / 1e3)
    return statistics.median(samples)


def main() -> None:
    robot = load_robot()
    model = robot.model
    data = model.createData()
    frame_id = robot.frame_id("torch_tip")
    q = robot.configuration(x=0.3, y=-0.2, phi=0.4, d0=0.01, theta1=0.05, theta2=0.3, theta3=0.9, theta4=0.2)
    state = RobotState(robot, q)
    world_aligned = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def raw() -> None:
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacement(model, data, frame_id)
        pin.getFrameJacobian(model, data, frame_id, world_aligned)

    def wrapper() -> None:
        state.update(q)
        state.placement()
        state.jacobian()

    def wrapper_unchecked() -> None:
        state.update(q, check=False)
        state.jacobian()

    rows = [
        ("raw Pinocchio (computeJointJacobians + updateFramePlacement + getFrameJacobian)", per_call_us(raw)),
        ("RobotState.update(q) + placement() + jacobian()", per_call_us(wrapper)),
        ("RobotState.update(q, check=False) + jacobian()", per_call_us(wrapper_unchecked)),
    ]
    raw_us = rows[0][1]
    print(f"{'single configuration':<84}{'median [us/call]':>18}{'x raw':>8}")
    for name, us in rows:
        print(f"{name:<84}{us:>18.3f}{us / raw_us:>8.2f}")
    verdict = "met" if rows[1][1] <= WRAPPER_TARGET_US else "MISSED"
    print(f"wrapper target: <= {WRAPPER_TARGET_US} us/call: {verdict}")

    geometry = ArmGeometry.from_parameters(robot.params)
    rng = np.random.default_rng(0)
    print(f"\n{'batch closed form (torch_tip_moving + arm_task_jacobian)':<84}{'median [config/s]':>18}")
    for n in BATCH_SIZES:
        d0, t1 = rng.uniform(-0.1, 0.1, n), rng.uniform(-0.35, 0.35, n)
        t2, t3, t4 = rng.uniform(-1.9, 1.9, n), rng.uniform(0.2, 2.9, n), rng.uniform(-1.9, 1.9, n)

        def batch(d0=d0, t1=t1, t2=t2, t3=t3, t4=t4) -> None:
            torch_tip_moving(geometry, d0, t1, t2, t3, t4)
            arm_task_jacobian(geometry, t1, t2, t3, t4)

        seconds = per_call_us(batch, calls=1, repeats=BATCH_REPEATS) / 1e6
        rate = n / seconds
        verdict = "met" if rate >= BATCH_TARGET else "MISSED"
        print(f"{f'N = {n:.0e}':<84}{rate:>18.3e}  ({verdict}: target {BATCH_TARGET:.0e})")


if __name__ == "__main__":
    main()
