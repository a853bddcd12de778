"""``wmm compare``: both controllers on the same scenarios, limits counted."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wmm.cli import main
from wmm.control.factory import make_controller
from wmm.sim import preset
from wmm.sim.compare import compare, format_table


@pytest.fixture(scope="module")
def arc_comparison():
    scenario = preset("arc", duration=12.0)  # the Lyapunov law passes the wheel limit near 6 s
    factories = {name: (lambda s, name=name: make_controller(name, s)) for name in ("lyapunov", "qp")}
    return compare([scenario], factories)


def test_violations_are_counted_for_the_law_that_breaks_them(arc_comparison):
    rows, results = arc_comparison
    by_controller = {row.controller: row for row in rows}
    assert by_controller["lyapunov"].violations > 0
    assert by_controller["lyapunov"].peak_wheel_rate > 22.954
    assert by_controller["qp"].violations == 0
    assert by_controller["qp"].peak_wheel_rate <= 22.954 * (1 + 1e-9)
    assert set(results) == {("arc", "lyapunov"), ("arc", "qp")}
    for row in rows:
        assert row.step_time > 0.0 and row.error is None


def test_table_lists_every_run(arc_comparison):
    rows, _ = arc_comparison
    table = format_table(rows).splitlines()
    assert len(table) == 1 + len(rows)
    assert "violations" in table[0] and "lyapunov" in table[1] and "qp" in table[2]


def test_cli_writes_table_and_figure(tmp_path, capsys):
    code = main(["compare", "--scenarios", "straight", "--duration", "1", "--out", str(tmp_path)])
    assert code == 0
    rows = json.loads((tmp_path / "comparison.json").read_text())
    assert {row["controller"] for row in rows} == {"lyapunov", "qp", "lever"}
    assert (tmp_path / "comparison.png").stat().st_size > 10_000
    assert "straight" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["--scenarios", "nosuch"],
        ["--controllers", "pid"],
        ["--duration", "-2"],
        ["--scenarios", ","],
    ],
)
def test_cli_bad_input_is_one_line(args, capsys, tmp_path):
    assert main(["compare", *args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("wmm compare: error:")


def test_the_corner_preset_breaks_the_law_but_not_the_qp(robot):
    """A 90 deg corner with a 20 mm fillet at 10 s: the thesis's law asks ~75 rad/s of the wheels."""
    scenario = preset("corner", duration=20.0)
    factories = {name: (lambda s, name=name: make_controller(name, s)) for name in ("lyapunov", "lever")}
    rows, results = compare([scenario], factories)
    by_controller = {row.controller: row for row in rows}
    assert by_controller["lyapunov"].violations > 0
    assert by_controller["lever"].violations == 0
    assert by_controller["lever"].peak_position_error < by_controller["lyapunov"].peak_position_error / 10
    heading = results["corner", "lever"]["phi"]
    turn = np.unwrap(heading)[-1] - np.unwrap(heading)[0]
    assert turn == pytest.approx(-np.pi / 2 + np.radians(15), abs=0.05)  # 15 deg off leg 1, then along leg 2
