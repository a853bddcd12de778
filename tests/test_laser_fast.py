"""The fast laser seam sensor records what the slow one did, to round-off (tests/laser_reference.py)."""

from __future__ import annotations

import numpy as np
import pytest
from laser_reference import ReferenceLaserStage

import wmm.sim.simulator as simulator
from wmm.control.factory import make_controller
from wmm.sim import preset, simulate, with_seam_deviation
from wmm.sim.stages.seam import SeamStage

SINE = "sine:amplitude=0.005,period=1.0"
SEAM_COLUMNS = [column.name for column in SeamStage.columns]
SEAM_KEYS = ("seam_error_rms_after_10s", "seam_error_peak_after_10s", "seam_lateral_peak_after_10s",
             "seam_vertical_peak_after_10s", "seam_coasting_samples", "seam_blind_max", "seam_lost_at")  # fmt: skip


def _laser_run(name: str, spec: str, duration: float, monkeypatch: pytest.MonkeyPatch | None = None):
    scenario = with_seam_deviation(preset(name, duration=duration), spec).with_changes(seam_sensor="laser")
    if monkeypatch is not None:  # the frozen stage in place of the scenario's
        stage = ReferenceLaserStage(scenario.drawn_seam, SeamStage.columns, scenario.laser_scanner)
        monkeypatch.setattr(simulator, "seam_stages", lambda _: (stage,))
    return simulate(scenario, make_controller("lever", scenario))


@pytest.mark.parametrize(
    ("name", "spec", "duration"),
    [("straight", SINE, 10.5), ("arc", SINE + "+gap:at=0.2,length=0.05", 4.0)],
)
def test_laser_run_records_what_the_frozen_stage_did(name: str, spec: str, duration: float, monkeypatch) -> None:
    fast = _laser_run(name, spec, duration)
    slow = _laser_run(name, spec, duration, monkeypatch)
    assert fast.columns["t"].size == slow.columns["t"].size == round(duration / 0.01) + 1
    for column in SEAM_COLUMNS:
        np.testing.assert_allclose(fast.columns[column], slow.columns[column], rtol=0, atol=1e-11, err_msg=column)
    for column in ("e1", "e2", "torch_x", "torch_y", "torch_z", "v", "w"):  # the loop the believed seam closes
        np.testing.assert_allclose(fast.columns[column], slow.columns[column], rtol=0, atol=1e-10, err_msg=column)
    for key in SEAM_KEYS:
        assert fast.summary[key] == pytest.approx(slow.summary[key], abs=1e-12), key
    if name == "straight":
        assert fast.summary["seam_error_rms_after_10s"] is not None
    else:
        assert fast.summary["seam_coasting_samples"] > 20  # the gap was coasted through
