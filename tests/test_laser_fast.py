"""The fast laser seam sensor records what the slow one did, to round-off (tests/laser_reference.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from laser_reference import ReferenceLaserStage, reference_at
from laser_reference import _fit as reference_fit
from laser_reference import displace as reference_displace

import wmm.sim.simulator as simulator
from wmm.control.factory import make_controller
from wmm.paths import ArcSeam, StraightSeam
from wmm.paths.displaced_point import displaced_parts, reference_from_parts
from wmm.paths.frames import arc_length_geometry
from wmm.paths.sampled import SampledSeam
from wmm.sensors.odometry import WheelOdometry
from wmm.sensors.seam_tracker import _fit as tracker_fit
from wmm.sensors.window_fit import WindowFit
from wmm.sim import preset, simulate, with_seam_deviation
from wmm.sim.stages.seam import LaserStage, SeamStage

SINE = "sine:amplitude=0.005,period=1.0"
SEAM_COLUMNS = [column.name for column in SeamStage.columns]
SEAM_KEYS = (
    "seam_error_rms_after_10s",
    "seam_error_peak_after_10s",
    "seam_lateral_peak_after_10s",
    "seam_vertical_peak_after_10s",
    "seam_coasting_samples",
    "seam_blind_max",
    "seam_lost_at",
)


def _laser_run(name: str, spec: str, duration: float, monkeypatch: pytest.MonkeyPatch, *, frozen: bool):
    """A laser run through the true pose (the wheel odometry's encoder counts would turn the
    two sensors' round-off into whole counts, and the runs apart by far more than round-off)."""
    scenario = with_seam_deviation(preset(name, duration=duration), spec).with_changes(seam_sensor="laser")
    kind = ReferenceLaserStage if frozen else LaserStage
    stage = kind(scenario.drawn_seam, scenario.laser_scanner, odometry=WheelOdometry.ideal())
    with monkeypatch.context() as patch:
        patch.setattr(simulator, "seam_stages", lambda _: (stage,))
        return simulate(scenario, make_controller("lever", scenario))


@pytest.mark.parametrize(
    ("name", "spec", "duration"),
    [("straight", SINE, 10.5), ("arc", SINE + "+gap:at=0.2,length=0.05", 4.0)],
)
def test_laser_run_records_what_the_frozen_stage_did(
    name: str, spec: str, duration: float, monkeypatch
) -> None:
    fast = _laser_run(name, spec, duration, monkeypatch, frozen=False)
    slow = _laser_run(name, spec, duration, monkeypatch, frozen=True)
    assert fast.columns["t"].size == slow.columns["t"].size == round(duration / 0.01) + 1
    for column in SEAM_COLUMNS:
        np.testing.assert_allclose(
            fast.columns[column], slow.columns[column], rtol=0, atol=1e-11, err_msg=column
        )
    for column in (
        "e1",
        "e2",
        "torch_x",
        "torch_y",
        "torch_z",
        "v",
        "w",
    ):  # the loop the believed seam closes
        np.testing.assert_allclose(
            fast.columns[column], slow.columns[column], rtol=0, atol=1e-10, err_msg=column
        )
    for key in SEAM_KEYS:
        assert fast.summary[key] == pytest.approx(slow.summary[key], abs=1e-12), key
    if name == "straight":
        assert fast.summary["seam_error_rms_after_10s"] is not None
    else:
        assert fast.summary["seam_coasting_samples"] > 20  # the gap was coasted through


def test_window_fit_slides_to_the_fit_from_scratch(rng: np.random.Generator) -> None:
    us = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 600))
    values = np.column_stack([0.005 * np.sin(us * 6.0), 0.002 * np.cos(us * 4.0)])
    values += rng.normal(0.0, 5e-5, values.shape)
    window, w = WindowFit(0.01), 0.01
    lists = (us.tolist(), values[:, 0].tolist(), values[:, 1].tolist())
    centres = np.concatenate([np.linspace(0.02, 0.5, 400), np.linspace(0.5, 0.3, 50), [0.1, 0.45]])
    for u in centres:  # forwards by about a point, backwards, and jumps
        lo, hi = int(np.searchsorted(us, u - w)), int(np.searchsorted(us, u + w, side="right"))
        fitted = window.fit(*lists, lo, hi, float(u))
        assert fitted is not None
        expected = reference_fit(us[lo:hi] - u, values[lo:hi], 2)
        for column, (a, da, dda) in enumerate(fitted):
            assert a == pytest.approx(expected[column][0], abs=1e-15)
            assert da == pytest.approx(expected[column][1], abs=1e-12)
            assert dda == pytest.approx(expected[column][2], abs=1e-9)


def test_window_fit_line_slides_to_the_gate_line_from_scratch(rng: np.random.Generator) -> None:
    """The outlier gate's line from sliding sums against the line fitted afresh (the gate's definition)."""
    us = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 400)).tolist()
    a = rng.normal(0.0, 1e-3, 400).tolist()
    b = (0.002 * np.sin(np.array(us) * 5.0) + rng.normal(0.0, 5e-5, 400)).tolist()
    window = WindowFit(0.02)
    for hi in [*range(2, 400), *range(399, 300, -1), 50, 390]:  # a reading at a time, backwards, jumps
        lo = max(hi - 16, 0)
        u = us[hi - 1] + 1e-3
        line = window.line(us, a, b, lo, hi, u)
        fresh = tracker_fit(us, a, b, lo, hi, u, 1)[1][0]
        assert line is not None
        assert line == pytest.approx(fresh, abs=1e-15)
    assert WindowFit(0.02).line([0.0, 1e-12], [0.0, 0.0], [0.0, 1.0], 0, 2, 0.5) is None  # two points as one


def test_the_gate_decides_as_its_line_fitted_afresh(monkeypatch: pytest.MonkeyPatch) -> None:
    """A run over a tack with the gate's sliding line and one with every reading's line fitted afresh."""
    spec = "tack:at=0.2,length=0.02,height=0.002+sine:amplitude=0.002,period=0.3"
    scenario = with_seam_deviation(preset("straight", duration=3.0), spec).with_changes(seam_sensor="laser")
    sliding = simulate(scenario, make_controller("lever", scenario))
    with monkeypatch.context() as patch:  # the sums "cannot say": the tracker fits every line afresh
        patch.setattr(WindowFit, "line", lambda *_: None)
        fresh = simulate(scenario, make_controller("lever", scenario))
    assert sliding.summary["seam_rejected_readings"] >= 15  # the bead was gated
    for column in (*SEAM_COLUMNS, "seam_rejected", "e1", "e2"):
        np.testing.assert_array_equal(sliding.columns[column], fresh.columns[column], err_msg=column)


@pytest.mark.parametrize("straight", [False, True])
def test_displaced_reference_is_the_generic_chain_rules(straight: bool, rng: np.random.Generator) -> None:
    timing = {"speed": 0.1, "time": 2.0, "arc_length": 0.2}
    for _ in range(50):
        frame = rng.normal(size=(12, 3))
        frame[1] /= np.linalg.norm(frame[1])  # a unit tangent
        if straight:  # a straight drawing's frame: no derivatives, the terms left out
            frame[[2, 3, 5, 6, 7, 9, 10, 11]] = 0.0
        a, b = tuple(rng.normal(0.0, 0.005, 3).tolist()), tuple(rng.normal(0.0, 0.005, 3).tolist())
        flat = frame.reshape(-1).tolist()
        parts, q = displaced_parts(flat, 0.3, a, b, straight=straight, **timing)  # type: ignore[arg-type]
        fast = reference_from_parts(parts)
        vectors = [tuple(row) for row in frame.tolist()]
        p, p1, p2, p3 = reference_displace(vectors, (*a, 0.0), (*b, 0.0))
        tangent, rate, rate2, ratio = arc_length_geometry(p1, p2, p3, xp=math)
        heading = 0.3 + (math.atan2(tangent[1], tangent[0]) - 0.3 + math.pi) % (2 * math.pi) - math.pi
        slow = reference_at(tangent, rate, rate2, position=p, heading=heading, **timing)
        assert q == ratio
        for field in ("time", "arc_length", "position", "velocity", "acceleration", "heading", "speed",
                      "turn_rate", "turn_acceleration", "vertical_rate"):  # fmt: skip
            np.testing.assert_array_equal(getattr(fast, field), getattr(slow, field), err_msg=field)


def test_sampled_seam_flat_frame_is_its_frame_and_knows_a_straight_drawing() -> None:
    straight = SampledSeam(StraightSeam([0.1, -0.2, 0.05], 0.5, 0.1, slope=0.1, length=3.0))
    arc = SampledSeam(ArcSeam([0.0, 0.0, 0.1], 0.3, 0.15, 0.1))
    assert straight.straight and not arc.straight
    for table in (straight, arc):
        for parameter in (0.0, 0.01234, 0.5, 0.9):
            index = table.index_near(parameter)
            frame, heading = table.frame_at(parameter, index)
            flat, flat_heading = table.flat_frame_at(parameter, index)
            assert flat == [x for vector in frame for x in vector]
            assert flat_heading == heading
