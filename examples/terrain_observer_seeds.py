"""How much of the terrain preset's torch height error is the sensors' draw: the closed loop over seeds."""

# Run: python examples/terrain_observer_seeds.py [OUT_DIR]
#
# `wmm simulate terrain --compensation estimated` draws one tilt noise, one IMU noise and
# one sign of the tilt's residual bias (0.004 deg). Without a torch height sensor the
# floor's level and the tilt bias are seen by nothing but the start's one fact, so what
# the filter makes of them, and the torch's height error after the start, moves with
# those draws. This runs the preset (20 s, the floor unknown, default sensors) for each
# controller over ten seeds (seed k: the tilt's and the IMU's noise from seed k, the
# bias's sign alternating with k) and prints, per controller, the peak true |e3| after
# 2 s: its median, its largest value and how many runs stay within 0.3 mm (the issue's
# target); seeds.csv holds every run.

from __future__ import annotations

import csv
import math
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from wmm.control import make_controller
from wmm.sensors import Imu, TiltSensor
from wmm.sim import preset, simulate

TILT_BIAS_DEG = 0.004  # the calibration's residual [deg]
TARGET = 0.3e-3  # [m]
SETTLED = 2.0  # [s]
DURATION = 20.0  # simulated time [s]
SEEDS = 10
CONTROLLERS = ("lyapunov", "qp", "lever")
OUT_DIR = Path("wmm-results") / "terrain_observer_seeds"


def tilt_bias_deg(seed: int) -> float:
    """The tilt's residual bias of ``seed`` [deg]: + for even seeds, - for odd ones."""
    return TILT_BIAS_DEG if seed % 2 == 0 else -TILT_BIAS_DEG


def peak_after_start(controller: str, seed: int, duration: float = DURATION) -> float:
    """Peak true |e3| [m] after 2 s of the preset with the sensors of ``seed``."""
    tilt = TiltSensor(sample_period=0.01, bias=math.radians(tilt_bias_deg(seed)), seed=seed)
    scenario = preset("terrain", duration=duration).with_changes(
        compensation="estimated", tilt_sensor=tilt, imu=Imu(sample_period=0.01, seed=seed)
    )
    result = simulate(scenario, make_controller(controller, scenario))
    t, e3 = np.asarray(result.columns["t"]), np.asarray(result.columns["e3"])
    return float(np.abs(e3[t >= SETTLED]).max())


def main(
    out_dir: str | Path | None = None,
    duration: float = DURATION,
    seeds: int = SEEDS,
    controllers: tuple[str, ...] = CONTROLLERS,
    workers: int = 2,
) -> Path:
    """Run every controller over the seeds; print the table and write seeds.csv."""
    folder = Path(out_dir) if out_dir is not None else OUT_DIR
    jobs = [(name, seed, duration) for name in controllers for seed in range(seeds)]
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            peaks = list(pool.map(peak_after_start, *zip(*jobs, strict=True)))
    else:
        peaks = [peak_after_start(*job) for job in jobs]
    print(f"{'controller':<10} {'seeds':>5} {'median':>10} {'largest':>10} {'within 0.3 mm':>14}")
    for name in controllers:
        values = [peak for (job, _, _), peak in zip(jobs, peaks, strict=True) if job == name]
        within = sum(value <= TARGET for value in values)
        print(f"{name:<10} {len(values):>5} {statistics.median(values) * 1e3:>7.3f} mm "
              f"{max(values) * 1e3:>7.3f} mm {within:>8} of {len(values)}")  # fmt: skip
    print(f"peak true |e3| after 2 s of the terrain preset, {duration:g} s, --compensation estimated;")
    print("seed k: tilt and IMU noise from seed k, tilt bias +0.004 deg for even k, -0.004 deg for odd k")
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "seeds.csv"
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["controller", "seed", "tilt_bias_deg", "peak_e3_after_2s_m"])
        for (name, seed, _), peak in zip(jobs, peaks, strict=True):
            writer.writerow([name, seed, tilt_bias_deg(seed), f"{peak:.6e}"])
    print(f"wrote {path}")
    return folder


if __name__ == "__main__":
    main(*sys.argv[1:2])
