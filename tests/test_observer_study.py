"""``wmm sweep observer``: the study's tiny grid, its tables, figure, judgement and refusals."""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest

from wmm.cli import main
from wmm.exceptions import ParameterError
from wmm.sim.scenario import preset
from wmm.sweep import (
    DRIFT_METRICS,
    FLOOR_METRICS,
    JUDGEMENT,
    Sweep,
    SweepTable,
    build_floor,
    build_scenario,
    drift_windows,
    floor_spec,
    full_values,
    judge,
    run_sweep,
)
from wmm.terrain.spec import parse_terrain_spec

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The ``--quick`` grid, run once: (folder, printed text)."""
    out = tmp_path_factory.mktemp("observer") / "out"
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        status = main(
            ["sweep", "observer", "--quick", "--engine", "serial", "--no-progress", "--out", str(out)]
        )
    assert status == 0, buffer.getvalue()
    return out, buffer.getvalue()


def _floors(out) -> SweepTable:
    return SweepTable.read_csv(out / "observer_floors.csv", metrics=FLOOR_METRICS + JUDGEMENT)


def _rows(table: SweepTable) -> list[dict[str, object]]:
    return [dict(zip(table.columns, row, strict=True)) for row in table.rows]


@pytest.mark.parametrize(("stem", "metrics"), [("observer_floors", FLOOR_METRICS + JUDGEMENT),
                                               ("observer_drift", DRIFT_METRICS)])  # fmt: skip
def test_the_parquet_table_reads_back_equal_to_the_csv(study, stem, metrics):
    out, _ = study
    table = SweepTable.read_csv(out / f"{stem}.csv", metrics=metrics)
    parquet = pq.read_table(out / f"{stem}.parquet").to_pydict()
    assert list(parquet) == list(table.columns)
    assert len(table) >= 2
    for k, name in enumerate(table.columns):
        assert parquet[name] == [row[k] for row in table.rows], name


def test_the_figure_is_a_png(study):
    out, text = study
    head = (out / "observer_study.png").read_bytes()[:8]
    assert head == b"\x89PNG\r\n\x1a\n"
    assert "wrote" in text and "observer_study.png" in text


def test_each_flag_follows_from_its_numbers(study):
    rows = _rows(_floors(study[0]))
    true = next(r for r in rows if r["compensation"] == "true")
    judged = [r for r in rows if r["compensation"] == "estimated"]
    assert {r["height_sensor"] for r in judged} == {"none", "through-arc"}
    for r in judged:
        metric = "peak_e3_after_2s" if r["height_sensor"] == "none" else "peak_e3_after_10s"
        floor = 3e-4 if r["height_sensor"] == "none" else 1.5e-4
        assert r["true_peak"] == true[metric]
        assert r["target_bound"] == max(floor, 3.0 * true[metric])
        assert r["meets_target"] == float(r[metric] <= r["target_bound"])
        assert r["distance_excess"] == pytest.approx(
            r["peak_distance_after_2s"] - true["peak_distance_after_2s"]
        )
    for r in rows:
        if r["compensation"] != "estimated":
            assert all(r[name] is None for name in JUDGEMENT)


def test_off_is_far_worse_than_true_on_a_floor(study):
    rows = _rows(_floors(study[0]))
    by_mode = {(r["compensation"], r["height_sensor"]): r for r in rows}
    amplitude = by_mode["true", "none"]["terrain_amplitude"]
    off, true = by_mode["off", "none"]["peak_e3_after_2s"], by_mode["true", "none"]["peak_e3_after_2s"]
    assert off > 0.5 * amplitude  # no floor at all: the torch rides the floor's waves
    assert true < 0.05 * amplitude
    assert off > 20.0 * true


def test_the_drift_rows_hold_their_ratio_windows_and_flag(study):
    table = SweepTable.read_csv(study[0] / "observer_drift.csv", metrics=DRIFT_METRICS)
    rows = _rows(table)
    assert [r["height_sensor"] for r in rows] == ["none", "through-arc"]
    for r in rows:
        (a, b), (c, d) = drift_windows(r["duration"])
        assert (r["early_start"], r["early_end"], r["late_start"], r["late_end"]) == (a, b, c, d)
        assert r["drift_ratio"] == pytest.approx(r["peak_e3_late"] / r["peak_e3_early"])
        assert math.isfinite(r["drift_rate"])
    assert rows[0]["meets_target"] is None
    assert rows[1]["meets_target"] == float(rows[1]["drift_ratio"] <= 1.5)


def test_the_summary_of_a_folder_prints_what_the_run_printed(study, capsys):
    out, text = study
    assert main(["sweep", "observer", "--summary", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.strip() == text.split("\nwrote ")[0].strip()


def test_drift_windows_are_100_s_for_600_s_and_proportionate_for_60_s():
    assert drift_windows(600.0) == ((10.0, 110.0), (500.0, 600.0))
    assert drift_windows(60.0) == ((10.0, 35.0), (35.0, 60.0))


def _table(rows: list[tuple[object, ...]]) -> SweepTable:
    """A floors table of one floor: (compensation, height sensor, peak after 2 s, after 10 s, error)."""
    cells = []
    for compensation, sensor, early, late, error in rows:
        metrics = [early, early, late, late, 1e-3, 1e-3, None, None, None, None, None]
        cells.append(("lever", 0.1, compensation, sensor, *metrics, error))
    return SweepTable(("controller", "speed", "compensation", "height_sensor"), FLOOR_METRICS + JUDGEMENT,
                      tuple(cells))  # fmt: skip


def test_judge_at_the_bound_a_stop_and_no_true_run():
    judged = judge(_table([("true", "none", 2e-4, 1e-4, None), ("estimated", "none", 6e-4, 5e-4, None),
                           ("estimated", "through-arc", 9e-4, 3.00001e-4, None)]))  # fmt: skip
    flags = [row[-2] for row in judged.rows]
    assert flags == [None, 1.0, 0.0]  # 6e-4 <= 3 x 2e-4; 3.00001e-4 > max(0.15 mm, 3 x 1e-4)
    stopped = judge(_table([("true", "none", 2e-4, 1e-4, None), ("estimated", "none", None, None, "stop")]))
    assert stopped.rows[1][-2] == 0.0
    alone = judge(_table([("estimated", "none", 1e-5, 1e-5, None)]))
    assert alone.rows[0][-2] is None


@pytest.mark.parametrize(
    "values",
    [{"terrain": "sine", "terrain_amplitude": 0.002, "terrain_period": 0.2},
     {"terrain": "iso8608", "terrain_class": "B", "terrain_seed": 3.0},
     {"terrain": "step", "terrain_height": -0.002},
     {"terrain": "ramp", "terrain_angle": 0.03}],
)  # fmt: skip
def test_a_floor_is_the_spec_it_names(values):
    floor = build_floor(full_values(values))
    again = parse_terrain_spec(floor_spec(full_values(values)))
    s = np.linspace(0.0, 3.0, 301)
    np.testing.assert_array_equal(floor.height(s), again.height(s))
    assert np.ptp(floor.height(s)) > 1e-3


def test_a_sweep_starts_on_a_floor_as_the_terrain_preset_does():
    values = full_values({"terrain_amplitude": 0.005, "terrain_period": 0.5})
    sweep, reference = build_scenario(values), preset("terrain")
    np.testing.assert_allclose(sweep.start_joints, reference.start_joints, atol=1e-12)
    np.testing.assert_allclose(sweep.seam.start, reference.seam.start, atol=1e-12)
    assert build_scenario(full_values({"compensation": "estimated"})).tilt_sensor.bias != 0.0


def test_the_batch_path_refuses_a_task_of_its_own():
    from wmm.sweep import floor_run

    sweep = Sweep.grid({"speed": [0.1]})
    with pytest.raises(ParameterError, match="batch"):
        run_sweep(sweep, engine="serial", batch=True, task=floor_run, metrics=FLOOR_METRICS + JUDGEMENT)


@pytest.mark.parametrize(
    "args",
    [["--controller", "pid"], ["--speeds", "-0.1"], ["--speeds", "fast"], ["--floors", "moon"],
     ["--modes", "guessed"], ["--drift", "abc"], ["--duration", "nan"], ["--max-runs", "3"]],
)  # fmt: skip
def test_bad_options_are_one_line_exit_2(args, tmp_path, capsys):
    assert main(["sweep", "observer", "--quick", *args, "--out", str(tmp_path / "out")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wmm sweep: error: "), lines
    assert not (tmp_path / "out").exists()


def test_the_summary_names_the_largest_distance_excess_and_counts_the_bound():
    from wmm.sweep.floors import TERRAIN_NAMES
    from wmm.sweep.observer_summary import describe_floors

    floor = full_values({"terrain": "sine", "terrain_amplitude": 0.005, "terrain_period": 0.5})
    rows = []
    for speed, true_distance, estimated_distance in ((0.1, 1e-3, 1.2e-3), (0.2, 1e-3, 1.35e-3)):
        for compensation, distance in (("true", true_distance), ("estimated", estimated_distance)):
            metrics = [2e-4, 2e-4, 1e-4, 1e-4, distance, distance, None, None, None, None, None]
            terrain = tuple(floor[name] for name in TERRAIN_NAMES)
            rows.append(("lever", *terrain, speed, compensation, "none", *metrics, None))
    parameters = ("controller", *TERRAIN_NAMES, "speed", "compensation", "height_sensor")
    table = judge(SweepTable(parameters, FLOOR_METRICS + JUDGEMENT, tuple(rows)))
    line = describe_floors(table).splitlines()[-2]
    assert "at most 0.350 mm" in line and "0.2 m/s" in line  # 1.35 - 1.0 mm, the worse of the two
    assert line.endswith("within 0.3 mm: 1 of 2 runs")
