"""The terrain observer's consistency: its normalised estimation error squared over 50 seeds and floors."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from wmm.estimation import run_open_loop
from wmm.sensors import Imu, TiltSensor
from wmm.sim import preset
from wmm.terrain import parse_terrain_spec

DURATION = 20.0  # simulated time [s]
SEEDS = 50
SETTLED = 2.0  # samples before this time [s] are left out (the start's prior)
TILT_BIAS_DEG = 0.004  # the calibration's residual tilt bias [deg], sign alternating with the seed
#: The two-sided 95 % band of chi-square with 2 degrees of freedom: (d0, theta1).
CHI2_2_BAND = (0.0506, 7.378)
FLOORS = {  # name: (floor, start [m of the floor's travel])
    "terrain preset": (preset("terrain").terrain, 0.0),
    "ISO 8608 class B": (parse_terrain_spec("iso8608:class=B,seed=3,length=8"), 0.5),
    # beyond the two: a floor the prior's slope walk does not admit (see the first 2 s)
    "sine 0.1 m, 5 mm": (parse_terrain_spec("sine:amplitude=0.005,period=0.1"), 0.0),
}
OUT_DIR = Path("wmm-results") / "terrain_observer_consistency"


def main(out_dir: str | Path | None = None, duration: float = DURATION, seeds: int = SEEDS) -> Path:
    """Pool each floor's NEES of (d0, theta1) over the seeds after 2 s (and before); print and write them."""
    folder = Path(out_dir) if out_dir is not None else OUT_DIR
    rows = []
    print(f"{'floor':18s} {'seeds':>5s} {'samples':>8s} {'in the 95 % band':>17s} {'mean NEES':>10s}"
          f" {'mean NEES before':>17s}")  # fmt: skip
    for name, (floor, start) in FLOORS.items():
        pooled, early = [], []
        for seed in range(seeds):
            sign = 1.0 if seed % 2 else -1.0
            tilt = TiltSensor(bias=sign * math.radians(TILT_BIAS_DEG), seed=seed)
            run = run_open_loop(floor, duration=duration, start=start, tilt=tilt, imu=Imu(seed=1000 + seed))
            settled = run.t >= min(SETTLED, 0.5 * duration)
            pooled.append(run.nees[settled])
            early.append(run.nees[~settled])
        nees, before = np.concatenate(pooled), float(np.mean(np.concatenate(early)))
        inside = float(np.mean((nees > CHI2_2_BAND[0]) & (nees < CHI2_2_BAND[1])))
        mean = float(np.mean(nees))
        rows.append({"floor": name, "seeds": seeds, "samples": nees.size, "inside_band": inside,
                     "mean_nees": mean, "mean_nees_before": before})  # fmt: skip
        print(f"{name:18s} {seeds:5d} {nees.size:8d} {inside * 100:16.1f}% {mean:10.2f} {before:17.1f}")
    print("target: at least 90 % of the samples after 2 s inside the band (chi-square(2) has mean 2), on the")
    print("terrain preset and ISO 8608 class B; 'before': the first 2 s, the start's prior in the estimate")
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "consistency.csv"  # (no field holds a comma)
    lines = [",".join(rows[0]), *(",".join(str(value) for value in row.values()) for row in rows)]
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")
    return folder


if __name__ == "__main__":
    main(*sys.argv[1:2])
