"""The emulated experiment with each seam sensor: the prototype's rollers by default, a laser, ideal, none."""

from __future__ import annotations

import numpy as np
import pytest

from wmm.control.factory import make_controller
from wmm.exceptions import ParameterError
from wmm.sim import preset
from wmm.sim.experiment import EXPERIMENT_COLUMNS, run_experiment
from wmm.sim.experiment_settings import ExperimentSettings
from wmm.sim.stages.seam import with_seam_deviation

VERTICAL = "sine:amplitude=0.003,period=1.0"


def _experiment(sensor: str, duration: float = 10.0, vertical: str | None = VERTICAL):
    scenario = preset("straight", duration=duration)
    if vertical is not None:
        scenario = with_seam_deviation(scenario, None, vertical)
    settings = ExperimentSettings(seam_sensor=sensor)  # type: ignore[arg-type]
    return run_experiment(scenario, make_controller("lever", scenario), settings=settings)


def test_the_laser_on_the_prototype_follows_the_seams_height_and_the_rollers_do_not() -> None:
    peaks = {}
    for sensor in ("laser", "rollers"):
        result = _experiment(sensor)
        late = result["t"] > 5.0
        peaks[sensor] = float(np.max(np.abs(result["seam_error_vertical"][late])))
        assert result.summary["seam_sensor"] == sensor
        assert result.metadata["experiment"]["seam_sensor"] == sensor
    assert peaks["laser"] < 1.0e-3  # the scanner measures the height the rollers cannot
    assert peaks["rollers"] > 0.8 * 3e-3  # they leave e3 the drawing's: about the deviation


def test_each_seam_sensor_has_its_own_columns_in_the_experiment() -> None:
    rollers = _experiment("rollers", 0.2, None)
    assert set(EXPERIMENT_COLUMNS) <= set(rollers.columns) and "rollers_on_gap" in rollers.columns
    laser = _experiment("laser", 0.2, None)
    assert "rollers_clipped" not in laser.columns and "seam_rejected" in laser.columns
    ideal = _experiment("ideal", 0.2, None)  # a seam drawn exactly and the true seam: no seam stage
    assert "seam_error_lateral" not in ideal.columns
    np.testing.assert_allclose(ideal["e2_measured"], ideal["e2"], atol=1e-12)  # what the controller had: true


def test_a_scenario_and_settings_naming_different_seam_sensors_are_refused() -> None:
    scenario = preset("straight", duration=0.1).with_changes(seam_sensor="laser")
    with pytest.raises(ParameterError, match="seam_sensor") as caught:
        run_experiment(scenario, settings=ExperimentSettings())
    assert "'laser'" in str(caught.value) and "rollers" in str(caught.value)
    with pytest.raises(ParameterError, match="seam_sensor"):
        ExperimentSettings(seam_sensor="sonar")  # type: ignore[arg-type]


def test_the_command_line_passes_the_seam_sensor_to_the_experiment(tmp_path) -> None:
    import json

    from wmm.cli import main

    out = tmp_path / "run"
    args = [
        "simulate",
        "straight",
        "--experiment",
        "--seam-sensor",
        "laser",
        "--duration",
        "0.2",
        "--no-html",
    ]
    assert main([*args, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())["summary"]
    assert summary["seam_sensor"] == "laser"
