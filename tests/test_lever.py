"""The lever-arm-aware QP mode against the thesis's law, on table 4-1's starts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.control.factory import make_controller
from wmm.control.qp import QPSettings
from wmm.sim import preset, simulate
from wmm.sim.compare import limit_violations

# What we call acceptable for the torch's angles (the README says why): the work
# angle (link 4 level, so the torch keeps 45 deg to the wall) within 1 deg all the
# time; the travel angle (the heading error) never beyond its start value.
WORK_ANGLE_TOLERANCE = math.radians(1.0)


@pytest.fixture(scope="module", params=["straight", "arc"])
def runs(request):
    scenario = preset(request.param)
    return {name: simulate(scenario, make_controller(name, scenario)) for name in ("lyapunov", "lever")}


def excursion(result) -> float:
    """How far the position error rises above its start value [m]."""
    error = result["position_error"]
    return float(error.max() - error[0])


def test_a_quarter_of_the_swing(runs):
    assert excursion(runs["lever"]) <= 0.25 * excursion(runs["lyapunov"])


def test_three_times_faster(runs):
    lever, thesis = runs["lever"].summary["settling_time"], runs["lyapunov"].summary["settling_time"]
    assert lever is not None and thesis is not None
    assert 3.0 * lever <= thesis


def test_no_limit_exceeded(runs, robot):
    assert limit_violations(runs["lever"], robot.params) == 0


def test_torch_angles_stay_acceptable(runs):
    result = runs["lever"]
    work = result["theta1"] + result["theta2"] + result["theta3"] + result["theta4"] - math.pi / 2
    assert np.abs(work).max() <= WORK_ANGLE_TOLERANCE
    travel = np.abs(result["e4"])
    assert travel.max() <= travel[0] + 1e-9
    settled = result["t"] > result.summary["settling_time"]  # the settling time is the last sample outside
    assert travel[settled].max() <= math.radians(0.5)


def test_final_error_is_tiny(runs):
    assert runs["lever"].summary["final_position_error"] < 1e-4


def test_mode_is_the_plain_qp_with_a_heading_dependent_reach():
    settings = QPSettings.lever_arm_aware()
    assert settings.retract_heading == pytest.approx(math.radians(3.0))
    assert QPSettings().retract_heading is None
    assert QPSettings.lever_arm_aware(position_gain=7.0).position_gain == 7.0


@pytest.mark.parametrize("seam", ["straight", "arc"])
def test_the_gain_holds_over_the_thesis_range_of_starts(seam):
    """A coarse grid of the thesis's range, 0 to 20 mm and 0 to 0.3 rad (README: the 11 x 11 study)."""
    from wmm.sweep.lever_study import lever_arm_study

    study = lever_arm_study(
        [0.0, 0.01, 0.02], [0.0, 0.15, 0.3], fixed={"seam": seam, "duration": 60.0}, progress=False
    )
    assert study.holds().all(), study.describe()
    assert np.nanmax(study.excursion_ratio) <= 0.25
