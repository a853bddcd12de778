"""The weld stage's fast path: a run's weld columns and report are the old, slow stage's, to round-off."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from closest_reference import slow_weld_stage

from wmm.control import LyapunovController
from wmm.exceptions import SimulationError
from wmm.paths import DeviatedSeam, StraightSeam
from wmm.sim import Kernel, preset, with_seam_deviation
from wmm.sim.stages import IdealActuation, TerrainStage, weld_stage
from wmm.weld import WELD_COLUMNS

DURATION = 7.0  # [s] the default procedure's arc strikes once settled, by 5 s at the latest


def _run(robot, scenario, stage, **options):  # noqa: ANN001, ANN003, ANN202
    kernel = Kernel(
        scenario,
        LyapunovController(scenario.gains),
        robot,
        stages=(TerrainStage(scenario), stage),
        actuation=IdealActuation(),
        **options,
    )
    return kernel.run()


def _close(a: object, b: object) -> bool:
    """Equal summaries: numbers to 1e-12 (relative), everything else exactly."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b


@pytest.mark.parametrize(
    ("name", "options"),
    [
        ("straight", {}),
        ("arc", {}),
        ("corner", {}),
        ("arc", {"mode": "continuous"}),
        ("straight", {"record_every_step": True}),
    ],
)
def test_a_runs_weld_columns_and_report_are_the_slow_stages(robot, name: str, options: dict) -> None:  # noqa: ANN001
    scenario = preset(name, robot=robot, duration=DURATION)
    fast = _run(robot, scenario, weld_stage(scenario), **options)
    reference = weld_stage(scenario)
    slow_stage = slow_weld_stage(reference.procedure, planned_duration=reference.planned_duration)
    slow = _run(robot, scenario, slow_stage, **options)
    assert fast.summary["weld"]["arc_on"]["time"] is not None  # the arc struck: both paths ran
    for column in WELD_COLUMNS:
        a, b = fast.columns[column], slow.columns[column]
        assert not np.isnan(a).any(), column  # every row measured (heat input is inf at a standstill)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12, err_msg=column)
    assert _close(fast.summary["weld"], slow.summary["weld"])


def test_a_stopped_run_has_every_weld_row_measured_and_complete_changes_nothing(robot) -> None:  # noqa: ANN001
    scenario = preset("straight", robot=robot, duration=DURATION)
    stages = (TerrainStage(scenario), weld_stage(scenario))
    kernel = Kernel(
        scenario, LyapunovController(scenario.gains), robot, stages=stages, actuation=IdealActuation()
    )
    full = kernel.run()
    again = kernel.result(stopped=None)  # complete() a second time: the same columns
    for column in WELD_COLUMNS:
        np.testing.assert_array_equal(full.columns[column], again.columns[column])
    seam = scenario.seam
    short = dataclasses.replace(scenario, seam=StraightSeam(seam.start, seam.heading, seam.speed, length=0.6))
    partial = []
    for stage in (weld_stage(short), slow_weld_stage(stages[1].procedure, planned_duration=DURATION)):
        with pytest.raises(SimulationError) as stop:
            _run(robot, short, stage)
        assert stop.value.partial is not None
        partial.append(stop.value.partial.columns)
    assert partial[0]["t"][-1] > 5.5  # stopped at the seam's end, after arc on
    for column in WELD_COLUMNS:
        assert not np.isnan(partial[0][column]).any(), column
        np.testing.assert_allclose(
            partial[0][column], partial[1][column], rtol=1e-12, atol=1e-12, err_msg=column
        )


def test_a_deviated_runs_weld_columns_are_the_slow_stages_from_the_seams_closest_all(robot) -> None:  # noqa: ANN001
    scenario = with_seam_deviation(
        preset("straight", robot=robot, duration=DURATION), "sine:amplitude=0.005,period=1.0"
    )
    assert isinstance(scenario.seam, DeviatedSeam)
    fast = _run(robot, scenario, weld_stage(scenario))
    arc_on = fast.columns["t"] >= fast.summary["weld"]["arc_on"]["time"]
    tips = np.stack([fast.columns[f"torch_{axis}"][arc_on] for axis in "xyz"], axis=1)
    assert (
        scenario.seam.closest_all(tips, float(fast.columns["seam_s"][arc_on][0])) is not None
    )  # the fast path
    reference = weld_stage(scenario)
    slow_stage = slow_weld_stage(reference.procedure, planned_duration=reference.planned_duration)
    slow = _run(robot, scenario, slow_stage)
    for column in WELD_COLUMNS:  # the curvature vectors differ by 1e-9 m x |dt'/ds|: 1e-10 (relative)
        np.testing.assert_allclose(
            fast.columns[column], slow.columns[column], rtol=1e-10, atol=1e-12, err_msg=column
        )
