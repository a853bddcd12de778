"""Each example runs headless, briefly, and writes its record and figures."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from wmm.plots import FIGURES

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
CASES = {"straight_seam_lyapunov": "straight", "arc_seam_lyapunov": "arc"}
# The other examples, each with what it must write into its folder.
OTHERS = {
    "terrain_compensation": ["true/timeseries.csv", "estimated/timeseries.csv", "off/timeseries.csv"],
    "arc_controllers_compare": ["comparison.png", "lever/summary.json"],
    "straight_viewer_html": ["replay.html"],
    "floor_disturbance_torques": ["disturbance.csv", "disturbance.png"],
    "straight_convergence_sweep": ["convergence.csv", "convergence.png"],
    "straight_experiment_emulation": ["dsp_10ms/timeseries.csv", "dsp_5ms/summary.json"],
    "straight_seam_sensing_study": ["seam_study.csv", "seam_study.png"],
    "straight_weld_weave": ["weld.png", "summary.json"],
    "terrain_observer_floors": ["floors.csv"],
    "terrain_observer_consistency": ["consistency.csv"],
    "terrain_observer_seeds": ["seeds.csv"],
}
# Options that keep an example short in the suite.
OPTIONS = {"terrain_observer_seeds": {"seeds": 2, "controllers": ("lever",), "workers": 1}}


def load_example(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_is_tested():
    assert {path.stem for path in EXAMPLES.glob("*.py")} == set(CASES) | set(OTHERS)


@pytest.mark.parametrize("name", CASES)
def test_example_runs_headless(name, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    module = load_example(name)
    assert module.__doc__ and len(module.__doc__.strip().splitlines()) == 1
    folder = module.main(out_dir=tmp_path / "out", duration=1.0)
    assert folder == tmp_path / "out"
    summary = json.loads((folder / "summary.json").read_text())["summary"]
    assert summary["duration"] == pytest.approx(1.0)
    assert (folder / "timeseries.csv").exists()
    for _, stem in FIGURES[CASES[name]]:
        assert (folder / f"{stem}.png").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "peak position error" in out and str(folder) in out


@pytest.mark.parametrize("name", OTHERS)
def test_other_examples_run_headless(name, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    module = load_example(name)
    assert module.__doc__ and len(module.__doc__.strip().splitlines()) == 1
    folder = module.main(out_dir=tmp_path / "out", duration=2.0, **OPTIONS.get(name, {}))
    for relative in OTHERS[name]:
        assert (folder / relative).stat().st_size > 0, relative
    assert str(folder) in capsys.readouterr().out
