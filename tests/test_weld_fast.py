"""The weld stage's fast path: a run's weld columns and report are the old, slow stage's, to round-off."""

from __future__ import annotations

import math

import numpy as np
import pytest
from closest_reference import slow_weld_stage

from wmm.control import LyapunovController
from wmm.sim import Kernel, preset
from wmm.sim.stages import IdealActuation, TerrainStage, weld_stage
from wmm.weld import WELD_COLUMNS

DURATION = 7.0  # [s] the default procedure's arc strikes once settled, by 5 s at the latest


def _run(robot, scenario, stage):  # noqa: ANN001, ANN202
    kernel = Kernel(
        scenario,
        LyapunovController(scenario.gains),
        robot,
        stages=(TerrainStage(scenario), stage),
        actuation=IdealActuation(),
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


@pytest.mark.parametrize("name", ["straight", "arc", "corner"])
def test_a_runs_weld_columns_and_report_are_the_slow_stages(robot, name: str) -> None:  # noqa: ANN001
    scenario = preset(name, robot=robot, duration=DURATION)
    fast = _run(robot, scenario, weld_stage(scenario))
    reference = weld_stage(scenario)
    slow = _run(
        robot, scenario, slow_weld_stage(reference.procedure, planned_duration=reference.planned_duration)
    )
    assert fast.summary["weld"]["arc_on"]["time"] is not None  # the arc struck: both paths ran
    for column in WELD_COLUMNS:
        a, b = fast.columns[column], slow.columns[column]
        assert not np.isnan(a).any(), column  # every row measured (heat input is inf at a standstill)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12, err_msg=column)
    assert _close(fast.summary["weld"], slow.summary["weld"])
