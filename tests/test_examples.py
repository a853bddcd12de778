"""Each example runs headless, briefly, and writes its record and figures."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from wmm.plots import FIGURES

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
CASES = {"straight_seam_lyapunov": "straight", "arc_seam_lyapunov": "arc"}


def load_example(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_is_tested():
    assert {path.stem for path in EXAMPLES.glob("*.py")} == set(CASES)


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
