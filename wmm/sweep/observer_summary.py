"""The terrain observer study's tables in words: Markdown for a person, millimetres and seconds.

:func:`describe_floors` gives one line per controller and floor, the speeds side by
side in each cell (``a / b / c``, in the order of the study's speeds); :func:`describe_drift`
one line per long run. Both read a :class:`~wmm.sweep.table.SweepTable` of
:mod:`wmm.sweep.observer_study` (written, or read back from its CSV).
"""

from __future__ import annotations

import math

import numpy as np

from wmm.sweep.floors import TERRAIN_NAMES, floor_label
from wmm.sweep.table import SweepTable

MM = 1e3
#: The issue's bound on the torch's peak distance to the seam, estimated over true [m].
DISTANCE_TARGET = 3e-4


def _rows(table: SweepTable) -> list[dict[str, object]]:
    return [dict(zip(table.columns, row, strict=True)) for row in table.rows]


def _mm(value: object, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{float(value) * MM:.{digits}f}"  # type: ignore[arg-type]


def _flag(value: object) -> str:
    return "-" if value is None else ("yes" if float(value) > 0.5 else "no")  # type: ignore[arg-type]


def _cell(row: dict[str, object] | None, metric: str) -> str:
    if row is None:
        return "-"
    if row["error"] is not None:
        return "stop"
    return _mm(row[metric])


def describe_floors(table: SweepTable) -> str:
    """The floors table as a Markdown table and a count of the targets met."""
    rows = _rows(table)
    speeds = list(dict.fromkeys(float(r["speed"]) for r in rows))  # type: ignore[arg-type]
    by_key: dict[tuple[object, ...], dict[str, object]] = {}
    floors: dict[tuple[object, ...], None] = {}
    for r in rows:
        floor = (r["controller"], *(r[n] for n in TERRAIN_NAMES))
        floors[floor] = None
        by_key[floor + (r["speed"], r["compensation"], r["height_sensor"])] = r
    speed_text = " / ".join(f"{s:g}" for s in speeds)
    lines = [
        f"peak true |e3| [mm] at {speed_text} m/s; 'met': the issue's target "
        "(estimated within max(0.3 mm, 3x true) after 2 s; through-arc within max(0.15 mm, 3x true) "
        "after 10 s); 'stop': the run stopped (see the table's error column)",
        "",
        "| controller | floor | true, after 2 s | estimated, after 2 s | met | true, after 10 s "
        "| through-arc, after 10 s | met | off, after 2 s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for floor in floors:
        values = dict(zip(("controller", *TERRAIN_NAMES), floor, strict=True))

        def cells(compensation: str, sensor: str, metric: str, *, floor: tuple[object, ...] = floor) -> str:
            return " / ".join(_cell(by_key.get((*floor, s, compensation, sensor)), metric) for s in speeds)

        def met(sensor: str, *, floor: tuple[object, ...] = floor) -> str:
            return " ".join(_flag((by_key.get((*floor, s, "estimated", sensor)) or {}).get("meets_target"))
                            for s in speeds)  # fmt: skip

        lines.append(
            f"| {values['controller']} | {floor_label(values)} | {cells('true', 'none', 'peak_e3_after_2s')} "
            f"| {cells('estimated', 'none', 'peak_e3_after_2s')} | {met('none')} "
            f"| {cells('true', 'none', 'peak_e3_after_10s')} "
            f"| {cells('estimated', 'through-arc', 'peak_e3_after_10s')} | {met('through-arc')} "
            f"| {cells('off', 'none', 'peak_e3_after_2s')} |"
        )
    lines += ["", _count(rows, "none", "estimated (default sensors)"),
              _count(rows, "through-arc", "estimated with through-arc sensing"), _distance(rows)]  # fmt: skip
    stopped = sum(r["error"] is not None for r in rows)
    lines.append(f"runs stopped: {stopped} of {len(rows)}")
    return "\n".join(lines)


def _count(rows: list[dict[str, object]], sensor: str, what: str) -> str:
    judged = [r for r in rows if r["compensation"] == "estimated" and r["height_sensor"] == sensor]
    flags = np.array([np.nan if r["meets_target"] is None else float(r["meets_target"]) for r in judged])  # type: ignore[arg-type]
    known = flags[np.isfinite(flags)]
    missing = len(judged) - known.size
    extra = f" ({missing} without a finished true run to compare with)" if missing else ""
    return f"target met, {what}: {int(known.sum())} of {known.size} runs{extra}"


def _distance(rows: list[dict[str, object]]) -> str:
    """The peak distance to the seam after 2 s, estimated (default sensors) less true: largest, count."""
    excess = [(float(r["distance_excess"]), r) for r in rows  # type: ignore[arg-type]
              if r["compensation"] == "estimated" and r["height_sensor"] == "none"
              and r["distance_excess"] is not None]  # fmt: skip
    if not excess:
        return "distance to the seam, estimated over true: no matched runs"
    worst, row = max(excess, key=lambda pair: pair[0])
    within = sum(value <= DISTANCE_TARGET for value, _ in excess)
    where = f"{row['controller']}, {floor_label(row)}, {float(row['speed']):g} m/s"  # type: ignore[arg-type]
    return (
        f"peak distance to the seam after 2 s, estimated (default sensors) less true: at most "
        f"{_mm(worst)} mm ({where}); within {DISTANCE_TARGET * MM:g} mm: {within} of {len(excess)} runs"
    )


def describe_drift(table: SweepTable) -> str:
    """The drift table as a Markdown table: windows, peaks, ratio, drift rate and the target."""
    lines = [
        "| controller | duration [s] | height sensor | early window [s] | peak early [mm] | late window [s] "
        "| peak late [mm] | late / early | drift rate [mm/min] | ratio <= 1.5 |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in _rows(table):
        rate = r["drift_rate"]
        rate_text = "-" if rate is None else f"{float(rate) * MM * 60.0:+.3f}"  # type: ignore[arg-type]
        ratio = "-" if r["drift_ratio"] is None else f"{float(r['drift_ratio']):.2f}"  # type: ignore[arg-type]
        early = f"{float(r['early_start']):g}-{float(r['early_end']):g}"  # type: ignore[arg-type]
        late = f"{float(r['late_start']):g}-{float(r['late_end']):g}"  # type: ignore[arg-type]
        stop = "" if r["error"] is None else " (stopped)"
        lines.append(
            f"| {r['controller']} | {float(r['duration']):g} | {r['height_sensor']} | {early} "  # type: ignore[arg-type]
            f"| {_mm(r['peak_e3_early'])} | {late} | {_mm(r['peak_e3_late'])} | {ratio} | {rate_text} "
            f"| {_flag(r['meets_target'])}{stop} |"
        )
    return "\n".join(lines)
