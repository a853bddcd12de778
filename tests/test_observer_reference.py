"""The fast terrain observer against the straightforward dense form of the same filter.

:class:`~wmm.estimation.TerrainObserver` updates ``[P | x]`` in one product over
the readings' sparse rows and slides its window by slicing;
``tests/observer_reference.py`` is the dense form it replaced (every product over
the whole state, ``A P A^T`` to slide). On the same readings, with every sensor,
dropouts, refused readings, a torch height sensor and a reversal that slides the
window back, both must give the same state, covariance and estimate to round-off.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from observer_reference import ReferenceObserver

from wmm.estimation import ObserverSettings, TerrainObserver
from wmm.sensors import ImuReading
from wmm.sensors.imu import GRAVITY
from wmm.sim.scenario import TERRAIN_PRESET_SPEC
from wmm.terrain import parse_terrain_spec, terrain_joints

PERIOD = 0.01  # [s]
TORCH = (0.44, 0.30)  # (p_x, p_z) of the tip in the platform frame [m]


def travel(steps: int) -> np.ndarray:
    """Forward at 0.2 m/s from rest, back 0.1 m, a pause, forward again [m]."""
    speed = np.r_[np.linspace(0.0, 0.2, 30), np.full(steps // 2, 0.2), np.full(50, -0.2), np.zeros(10)]
    speed = np.r_[speed, np.full(steps - speed.size, 0.15)]
    return np.cumsum(speed * PERIOD) - speed[0] * PERIOD


def readings(steps: int, seed: int):
    """What the sensors give at each step: (dt, ds, tilt, imu, torch height) with faults."""
    rng = np.random.default_rng(seed)
    floor = parse_terrain_spec(TERRAIN_PRESET_SPEC)
    s = travel(steps)
    joints = terrain_joints(floor, s, 1.0, 0.0, caster_offset=0.2)
    d0, theta1 = np.asarray(joints.d0), np.asarray(joints.theta1)
    torch = d0 - TORCH[0] * np.sin(theta1) + TORCH[1] * np.cos(theta1)
    speed = np.diff(s, prepend=0.0) / PERIOD
    acceleration = np.diff(speed, prepend=0.0) / PERIOD
    curvature = np.asarray(floor.curvature(s))
    for k in range(steps):
        tilt: float | None = float(theta1[k] + 7e-5 + 2e-4 * rng.standard_normal())
        up = curvature[k] * speed[k] ** 2 + float(np.asarray(joints.d0_dot)[k]) * acceleration[k]
        imu: ImuReading | None = ImuReading(
            float(np.asarray(joints.theta1_dot)[k] * speed[k] + 1e-3 * rng.standard_normal()),
            0.0,
            float((up + GRAVITY) * math.cos(theta1[k]) + 5e-3 * rng.standard_normal()),
        )
        height = float(torch[k] + 3e-4 * rng.standard_normal()) if k % 10 == 5 else None
        if 100 <= k < 130:
            tilt = math.nan  # a tilt dropout
        if 150 <= k < 160:
            imu = None  # the IMU out
        if 170 <= k < 180 and imu is not None:
            imu = ImuReading(math.nan, imu.force_x, imu.force_z)  # the gyro out
        if k == 200:
            tilt = 0.3  # a gross fault: refused by the gate
        if k == 210 and imu is not None:
            imu = ImuReading(imu.pitch_rate, 0.0, 1e3)  # beyond the accelerometer's range
        if k == 220:
            height = float(torch[k] + 0.5)  # refused by the gate
        yield (0.0 if k == 0 else PERIOD), float(s[k] - s[k - 1]) if k else 0.0, tilt, imu, height


def start_height() -> float:
    """The torch tip's true height at s = 0 [m], the start's one fact."""
    joints = terrain_joints(parse_terrain_spec(TERRAIN_PRESET_SPEC), np.zeros(1), 1.0, 0.0, caster_offset=0.2)
    d0, theta1 = float(np.asarray(joints.d0)[0]), float(np.asarray(joints.theta1)[0])
    return d0 - TORCH[0] * math.sin(theta1) + TORCH[1] * math.cos(theta1)


def same_state(fast: TerrainObserver, dense: ReferenceObserver) -> None:
    """Put the dense filter's state, symmetrised, into both."""
    dense.P = 0.5 * (dense.P + dense.P.T)
    fast.P[:] = dense.P
    fast.x[:] = dense.x
    fast.window.first = dense.window.first
    fast.s, fast.time, fast.speed, fast._last_height = dense.s, dense.time, dense.speed, dense._last_height
    fast._past = copy.copy(dense._past)


@pytest.mark.parametrize("seed", [0, 1])
def test_each_fast_update_is_the_dense_one_to_round_off(seed):
    settings = ObserverSettings(height_noise_std=3e-4)
    fast, dense = TerrainObserver(settings), ReferenceObserver(settings)
    for observer in (fast, dense):
        observer.start(start_height(), TORCH)
    slid_back = False
    flags: dict[str, set[str]] = {"missing": set(), "rejected": set()}
    for dt, ds, tilt, imu, height in readings(400, seed):
        # from the same state (P symmetric: the dense form's P drifts from symmetry by
        # 1e-10 of itself in the first steps, and P or P^T then differ by that much)
        same_state(fast, dense)
        first, P_scale, x_scale = dense.window.first, np.abs(dense.P).max(), np.abs(dense.x).max()
        ours = fast.step(dt, ds, tilt=tilt, imu=imu, torch_height=height, torch_in_platform=TORCH)
        theirs = dense.step(dt, ds, tilt=tilt, imu=imu, torch_height=height, torch_in_platform=TORCH)
        slid_back |= dense.window.first < first
        assert fast.window.first == dense.window.first
        assert np.abs(fast.P - dense.P).max() <= 1e-12 * P_scale
        assert np.abs(fast.x - dense.x).max() <= 1e-12 * (x_scale + math.sqrt(P_scale))
        assert (ours.missing, ours.rejected) == (theirs.missing, theirs.rejected)
        for name in ("d0", "theta1", "d0_gradient", "theta1_gradient", "d0_dot", "theta1_dot"):
            assert getattr(ours, name) == pytest.approx(getattr(theirs, name), rel=1e-12, abs=1e-15)
        for name in ("d0_std", "theta1_std"):
            assert getattr(ours, name) == pytest.approx(getattr(theirs, name), rel=1e-10)
        flags["missing"].update(ours.missing)
        flags["rejected"].update(ours.rejected)
    # every path was taken: dropouts of each platform sensor, refusals, the back slide
    assert {"tilt", "gyro", "accel"} <= flags["missing"]
    assert {"tilt", "accel", "height"} <= flags["rejected"]
    assert slid_back


def test_a_whole_run_follows_the_dense_form_within_its_own_round_off():
    settings = ObserverSettings(height_noise_std=3e-4)
    fast, dense, nudged = TerrainObserver(settings), ReferenceObserver(settings), ReferenceObserver(settings)
    # the dense form against itself, its prior nudged by 1e-16: how far round-off carries
    noise = np.random.default_rng(0).standard_normal(nudged.P.shape) * 1e-16
    nudged.P = nudged.P * (1.0 + noise + noise.T)
    for observer in (fast, dense, nudged):
        observer.start(start_height(), TORCH)
    ours_worst = round_off = 0.0
    for dt, ds, tilt, imu, height in readings(400, 0):
        estimates = [
            observer.step(dt, ds, tilt=tilt, imu=imu, torch_height=height, torch_in_platform=TORCH)
            for observer in (fast, dense, nudged)
        ]
        ours, theirs, nudged_estimate = (
            np.array([e.d0, e.theta1, e.d0_std, e.theta1_std]) for e in estimates
        )
        scale = np.abs(theirs) + 1e-6
        ours_worst = max(ours_worst, float(np.max(np.abs(ours - theirs) / scale)))
        round_off = max(round_off, float(np.max(np.abs(nudged_estimate - theirs) / scale)))
    assert fast.dropouts == dense.dropouts and fast.rejections == dense.rejections
    assert round_off > 0.0
    assert ours_worst < max(10.0 * round_off, 1e-12)
    assert ours_worst < 1e-6
