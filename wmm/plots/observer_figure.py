"""The terrain observer study's figure: peak torch height error per floor and mode; the drift of long runs."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from wmm.plots._figure import MM, new_figure, save_png, style_axes
from wmm.sweep.floors import floor_label
from wmm.sweep.table import SweepTable

#: (compensation, height sensor, metric, label, marker) of each series of the floors panel.
SERIES = (
    ("true", "none", "peak_e3_after_2s", "true, after 2 s", "o"),
    ("estimated", "none", "peak_e3_after_2s", "estimated, after 2 s", "s"),
    ("estimated", "through-arc", "peak_e3_after_10s", "estimated + through-arc, after 10 s", "^"),
    ("off", "none", "peak_e3_after_2s", "off, after 2 s", "x"),
)
#: Where a stopped run is drawn [mm] on the log axis.
STOPPED_MM = 100.0


def observer_study_figure(floors: SweepTable, drift: SweepTable | None = None) -> Any:
    """The floors panel (peak |e3| per floor, every speed, each mode; a stopped run at 100 mm), and drift.

    Args:
        floors: the floors table (:func:`wmm.sweep.observer_study.judge` applied).
        drift: the drift table, or None (one panel).
    """
    figure, axes = new_figure(
        2 if drift is not None else 1, 1, size=(11.0, 8.5 if drift is not None else 5.0)
    )
    top = axes[0] if drift is not None else axes
    rows = [dict(zip(floors.columns, row, strict=True)) for row in floors.rows]
    labels = list(dict.fromkeys((r["controller"], floor_label(r)) for r in rows))
    speeds = list(dict.fromkeys(float(r["speed"]) for r in rows))  # type: ignore[arg-type]
    width = 0.8 / max(len(speeds), 1)
    for k, (compensation, sensor, metric, label, marker) in enumerate(SERIES):
        xs, ys = [], []
        for r in rows:
            if (r["compensation"], r["height_sensor"]) != (compensation, sensor):
                continue
            where = labels.index((r["controller"], floor_label(r)))
            xs.append(where + (speeds.index(float(r["speed"])) - 0.5 * (len(speeds) - 1)) * width)  # type: ignore[arg-type]
            value = r[metric]
            ys.append(STOPPED_MM if r["error"] is not None or value is None else max(float(value) * MM, 1e-4))
        if xs:
            top.semilogy(xs, ys, linestyle="none", marker=marker, label=label, color=f"C{k}")
    top.axhline(0.3, color="0.3", linestyle=":", label="0.3 mm")
    top.axhline(0.15, color="0.5", linestyle="--", label="0.15 mm")
    names = [name if len({c for c, _ in labels}) == 1 else f"{c}: {name}" for c, name in labels]
    top.set_xticks(np.arange(len(labels)), names, rotation=40, ha="right", fontsize="small")
    speed_text = ", ".join(f"{s:g}" for s in speeds)
    style_axes(top, xlabel=None, ylabel=f"peak true |e3| [mm] (speeds {speed_text} m/s, left to right)")
    top.set_title("torch height error over floors: compensation true / estimated / off (stopped: 100 mm)")
    if drift is not None:
        _drift_panel(axes[1], drift)
    return figure


def _drift_panel(axes: Any, drift: SweepTable) -> None:
    rows = [dict(zip(drift.columns, row, strict=True)) for row in drift.rows]
    names = [f"{r['controller']}, {float(r['duration']):g} s, {r['height_sensor']}" for r in rows]  # type: ignore[arg-type]
    x = np.arange(len(rows))
    for offset, metric, label in (
        (-0.2, "peak_e3_early", "early window"),
        (0.2, "peak_e3_late", "late window"),
    ):
        values = [np.nan if r[metric] is None else float(r[metric]) * MM for r in rows]  # type: ignore[arg-type]
        axes.bar(x + offset, values, width=0.4, label=label)
    axes.set_xticks(x, names, fontsize="small")
    style_axes(axes, xlabel=None, ylabel="peak true |e3| [mm]")
    axes.set_title(
        "drift of long runs, estimated (windows: 10 s + W and the last W, W = min(100 s, (T - 10 s)/2))"
    )


def write_observer_study_figure(
    floors: SweepTable, path: str | os.PathLike[str], drift: SweepTable | None = None
) -> Path:
    """Write :func:`observer_study_figure` as a PNG, atomically."""
    return save_png(observer_study_figure(floors, drift), path)
