"""Seam sensing against what a real seam and platform add: tack welds, gaps under the rollers, odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.control.factory import make_controller
from wmm.paths import StraightSeam
from wmm.paths.deviation import DeviatedSeam
from wmm.paths.deviation_spec import parse_seam_deviation
from wmm.paths.features import Gap, TackWeld
from wmm.robot.model import load_robot
from wmm.sensors.laser_scanner import LaserScanner
from wmm.sensors.odometry import WheelOdometry, lead_error
from wmm.sensors.rollers import BOTH_DROPPED, BRIDGING, ONE_DROPPED, RollerSensor, roller_recess
from wmm.sensors.seam_tracker import ScanPose, SeamTracker
from wmm.sim import preset, simulate
from wmm.sim.kernel import Kernel
from wmm.sim.stages.actuation import IdealActuation
from wmm.sim.stages.floor import terrain_stage
from wmm.sim.stages.seam import LaserStage, rebase, with_seam_deviation

SPEED = 0.1
SINE = "sine:amplitude=0.005,period=1.0"
HEADING = 0.3
TORCH = (0.44, -0.25)  # the torch in the platform's frame [m], about the thesis robot's
HALF_TRACK = 0.105


def _seam(**features: object) -> DeviatedSeam:
    drawing = StraightSeam([0, 0, 0], HEADING, SPEED)
    return DeviatedSeam(drawing, horizontal=parse_seam_deviation(SINE).profile, extent=3.0, **features)  # type: ignore[arg-type]


def _drive(seam: DeviatedSeam, tracker: SeamTracker, steps: int, odometry: WheelOdometry | None = None):
    """The torch along the true seam's drawing line at the welding speed, scanning; rows per period.

    Rows: drawing arc length of the believed reference, believed b, the rebased
    reference's offset from the torch across and along the seam [m], odometry error [m].
    """
    c, s = math.cos(HEADING), math.sin(HEADING)
    xt, yt = TORCH
    centre = (-(c * xt - s * yt), -(s * xt + c * yt))
    if odometry is not None:
        odometry.reset((*centre, HEADING), radius=0.025, half_track=HALF_TRACK)
    scanner = LaserScanner(noise=0.0) if odometry is not None else LaserScanner(seed=3)
    rows = []
    for k in range(steps):
        t = k * 0.01
        torch = np.array([SPEED * t * c, SPEED * t * s, 0.0])
        true = (torch[0] - (c * xt - s * yt), torch[1] - (s * xt + c * yt), HEADING)
        believed = true if odometry is None else odometry.update(*true)
        cb, sb = math.cos(believed[2]), math.sin(believed[2])
        line = (believed[0] + cb * (xt + 0.05) - sb * yt, believed[1] + sb * (xt + 0.05) + cb * yt, 0.0)
        pose = ScanPose(line, believed[2])
        for reading in scanner.scan(t, torch, HEADING, seam, pose=pose):
            tracker.add(reading)
        reference = rebase(tracker.reference(t), believed, true)
        d = reference.position - torch
        drift = math.hypot(believed[0] - true[0], believed[1] - true[1])
        rows.append(
            (tracker.arc_length, tracker.deviation[1], -s * d[0] + c * d[1], c * d[0] + s * d[1], drift)
        )
    return np.array(rows)


# -- tack welds: the laser tracker's outlier gate ----------------------------------------


def test_a_tack_weld_is_rejected_and_without_the_gate_it_pulls_the_believed_seam_up() -> None:
    height = 0.002
    seam = _seam(tacks=(TackWeld(0.5, length=0.02, height=height),))
    near = slice(440, 560)  # the believed reference around u = 0.5
    gated = SeamTracker(seam.nominal)
    rows = _drive(seam, gated, 800)
    assert np.max(np.abs(rows[near, 1])) < 0.1e-3  # the bead does not lift the believed seam
    assert 15 <= gated.rejected <= 30  # the bead's 20 mm of readings, and a few of noise
    plain = SeamTracker(seam.nominal, gate=None)
    rows = _drive(seam, plain, 800)
    assert np.max(rows[near, 1]) > 0.8 * height  # without the gate it does
    assert plain.rejected == 0


def test_a_real_step_of_the_seam_is_taken_after_the_gate_span() -> None:
    drawing = StraightSeam([0, 0, 0], HEADING, SPEED)
    step = parse_seam_deviation("step:height=0.001,at=0.5,width=0.002").profile
    seam = DeviatedSeam(drawing, vertical=step, extent=3.0)
    tracker = SeamTracker(drawing)
    rows = _drive(seam, tracker, 800)
    late = rows[:, 0] > 0.5 + tracker.gate_span + 2 * tracker.window
    assert np.all(np.abs(rows[late, 1] - 0.001) < 0.1e-3)  # the new level, believed
    assert tracker.rejected >= 20  # after rejecting the step for the gate's span


def _run(spec: str, sensor: str, duration: float, **stage: object):
    scenario = with_seam_deviation(preset("straight", duration=duration), spec).with_changes(
        seam_sensor=sensor
    )
    controller = make_controller("lever", scenario)
    if not stage:
        return simulate(scenario, controller)
    laser = LaserStage(scenario.drawn_seam, **stage)  # type: ignore[arg-type]
    kernel = Kernel(scenario, controller, load_robot(None), stages=(laser, terrain_stage(scenario)),
                    actuation=IdealActuation())  # fmt: skip
    return kernel.run()


def test_a_tack_weld_no_longer_pulls_the_torch_and_the_record_flags_it() -> None:
    spec = "tack:at=1.2,length=0.02,height=0.002"
    result = _run(spec, "laser", 14.0)
    t, rejected = result["t"], result["seam_rejected"]
    assert result.summary["seam_vertical_peak_after_10s"] < 0.2e-3
    assert result.summary["seam_rejected_readings"] >= 15
    scan_on_tack = (t > (1.2 - 0.01 - 0.05) / SPEED) & (t < (1.2 + 0.01 - 0.05) / SPEED + 0.05)
    assert np.sum(rejected[scan_on_tack]) >= 15  # flagged where the scan line crossed the bead
    pulled = _run(spec, "laser", 14.0, gate=None).summary
    assert pulled["seam_vertical_peak_after_10s"] > 1.0e-3  # the same run without the gate


# -- the rollers over a gap in the wall ---------------------------------------------------


def test_roller_recess_bridges_a_short_gap_and_drops_into_a_long_one() -> None:
    diameter, r = 0.02, 0.01
    short, long = (Gap(1.0, 0.01),), (Gap(1.0, 0.05),)
    assert roller_recess(1.005, short, diameter) == pytest.approx(r - math.sqrt(r * r - 0.005**2), rel=1e-12)
    assert roller_recess(1.002, short, diameter) == pytest.approx(r - math.sqrt(r * r - 0.002**2), rel=1e-12)
    assert roller_recess(0.999, short, diameter) == 0.0
    assert roller_recess(1.004, long, diameter) == pytest.approx(r - math.sqrt(r * r - 0.004**2), rel=1e-12)
    assert roller_recess(1.025, long, diameter) == math.inf
    assert roller_recess(1.0495, long, diameter) < r


def test_one_roller_with_the_heading_held_measures_the_true_errors() -> None:
    sensor = RollerSensor.ideal()
    e1, e2, e4 = 0.003, -0.002, 0.01
    sensor.measure(e1, e2, e4, arc_length=0.5)
    for recess in ((math.inf, 0.0), (0.0, math.inf), (0.004, 0.0)):
        reading = sensor.measure(e1, e2, e4, arc_length=0.51, recess=recess)
        assert (reading.e1, reading.e2, reading.e4) == pytest.approx((e1, e2, e4), abs=1e-12)
    assert reading.on_gap == BRIDGING
    held = sensor.measure(e1 + 0.001, e2, e4, arc_length=0.52, recess=(math.inf, math.inf))
    assert held.on_gap == BOTH_DROPPED and (held.e1, held.e2) == pytest.approx((e1, e2), abs=1e-12)


def test_a_gap_under_the_rollers_is_flagged_finite_and_bridged() -> None:
    result = _run(SINE + "+gap:at=0.8,length=0.05", "rollers", 12.0)
    on_gap, t = result["rollers_on_gap"], result["t"]
    assert {BRIDGING, ONE_DROPPED} <= set(np.unique(on_gap).tolist())
    flagged = t[on_gap > 0]
    assert (0.8 - 0.05) / SPEED < flagged.min() and flagged.max() < (0.85 + 0.05) / SPEED
    for name in ("e1", "e2", "e3", "seam_y", "seam_error_lateral", "seam_error_vertical"):
        assert np.all(np.isfinite(result[name])), name
    around = (t > 7.0) & (t < 10.0)
    assert np.max(np.abs(result["seam_error_lateral"][around])) < 0.5e-3
    longer = _run(SINE + "+gap:at=0.8,length=0.12", "rollers", 11.0)
    both = longer["rollers_on_gap"] == BOTH_DROPPED
    assert np.any(both) and np.all(longer["seam_coasting"][both] == 1.0)  # held: flagged as coasting


# -- odometry -------------------------------------------------------------------------------


def _straight(odometry: WheelOdometry, length: float, steps: int = 200) -> tuple[float, float, float]:
    odometry.reset((0.0, 0.0, 0.0), radius=0.025, half_track=HALF_TRACK)
    for k in range(1, steps + 1):
        pose = odometry.update(length * k / steps, 0.0, 0.0)
    return pose


@pytest.mark.parametrize("difference", [0.002, -0.01])
def test_odometry_heading_drifts_with_the_wheels_scale_difference(difference: float) -> None:
    for length in (1.0, 2.0):
        odometry = WheelOdometry(scale_errors=(-difference / 2, difference / 2), track_error=0.0, slip=0.0)
        _, _, phi = _straight(odometry, length)
        assert phi == pytest.approx(difference * length / (2 * HALF_TRACK), rel=1e-3, abs=2e-5)
    assert _straight(WheelOdometry.ideal(), 1.0) == (1.0, 0.0, 0.0)


def test_odometry_slip_grows_as_the_square_root_of_the_travel() -> None:
    def spread(length: float) -> float:
        ends = [_straight(WheelOdometry(scale_std=0.0, track_std=0.0, seed=k), length, 50)[0] - length
                for k in range(300)]  # fmt: skip
        return float(np.std(ends))

    short, long = spread(0.5), spread(2.0)
    assert short == pytest.approx(math.sqrt(1e-6 * 0.5 / 2), rel=0.15)  # var = slip L / 2 along
    assert long / short == pytest.approx(2.0, rel=0.15)


@pytest.mark.parametrize("difference", [0.002, 0.004, -0.004])
def test_believed_seam_error_is_the_odometry_drift_over_the_lead_not_the_whole_drift(
    difference: float,
) -> None:
    seam = DeviatedSeam(StraightSeam([0, 0, 0], HEADING, SPEED), extent=3.0)  # the torch runs on it
    odometry = WheelOdometry(scale_errors=(-difference / 2, difference / 2), track_error=0.0, slip=0.0)
    rows = _drive(seam, SeamTracker(seam.nominal), 1500, odometry)
    errors, drifts = [], []
    for part in (rows[900:1000], rows[1400:1500]):  # 0.9 m and 1.4 m of travel
        across, along, drift = part[:, 2], part[:, 3], part[:, 4]
        predicted = -np.array([lead_error(difference, 0.05, TORCH[0], HALF_TRACK, ahead=a) for a in along])
        assert np.mean(across) == pytest.approx(np.mean(predicted), rel=0.1)
        errors.append(float(np.mean(across)))
        drifts.append(float(np.mean(drift)))
    assert errors[1] == pytest.approx(errors[0], rel=0.1)  # the same however far it has gone,
    assert drifts[1] > 2.0 * drifts[0] > 20.0 * abs(errors[0])  # while the odometry's own error grows
