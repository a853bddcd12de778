"""The terrain observer's study: the torch height error over floors and speeds, and the drift of long runs.

Two sweeps of closed-loop runs from each scenario's own start (the sweep's defaults,
the presets' start), the floor unknown to the controller except with ``true``:

1. **Floors** (:func:`floor_points`): every floor of :data:`FLOORS` (sines of periods 0.1 to
   2 m, the caster offset's 0.2 m and 0.1 m among them, ISO 8608 classes A to C, 2 mm
   steps up and down, 2 deg ramps up and down) at every speed, each with compensation
   ``true``, ``estimated`` (the observer, default sensors), ``estimated`` with
   through-arc torch height sensing, and ``off``, for each controller. A run keeps
   (:data:`FLOOR_METRICS`) the peak and RMS of the true |e3| after the first 2 s and after
   10 s, and the peak and RMS of the torch's distance to the seam after 2 s. An
   ``estimated`` row is judged against the ``true`` row of the same floor, speed and
   controller (:func:`judge`): without a torch height sensor its peak after 2 s must be
   within ``max(0.3 mm, 3 x true's)``, with through-arc sensing its peak after 10 s within
   ``max(0.15 mm, 3 x true's)`` (the issue's targets; ``meets_target`` 1 or 0, a run that
   stopped 0; empty for ``true`` and ``off`` rows, which have no target).
2. **Drift** (:func:`drift_points`): the terrain preset's floor at 0.1 m/s, ``estimated``,
   without and with through-arc sensing, over long runs (60 s and 600 s). Its own table
   (:data:`DRIFT_METRICS`), because its windows differ: the peak of |e3| over the early
   window ``[10 s, 10 s + W]`` and the late one ``[T - W, T]``, ``W = min(100 s, (T - 10 s)
   / 2)`` (100 s for a 600 s run, 25 s for a 60 s one), their ratio, and the drift rate, the
   slope of a least-squares line through e3 after 10 s [m/s]. With through-arc sensing the
   target is a ratio of at most 1.5; without, there is none (the drift is reported).

A window that starts after half the run (a short test grid) starts at half the run.
Failed runs are rows with their error. :mod:`wmm.cli.sweep_observer` runs both sweeps
and writes the tables and :func:`wmm.plots.observer_study_figure`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from wmm.exceptions import SimulationError
from wmm.sim.simulator import simulate
from wmm.sweep.floors import TERRAIN_NAMES
from wmm.sweep.parameters import PARAMETERS, Value, build_controller, build_scenario
from wmm.sweep.space import Sweep
from wmm.sweep.spec import RunRecord, RunSpec
from wmm.sweep.table import SweepTable

#: Welding speeds of the study [m/s].
SPEEDS = (0.05, 0.1, 0.2)
#: The floors: the values of the floor parameters of each (:mod:`wmm.sweep.floors`).
_SINES: list[dict[str, Value]] = [{"terrain": "sine", "terrain_period": p, "terrain_amplitude": a}
                                  for p in (0.1, 0.2, 0.5, 1.0, 2.0) for a in (0.002, 0.005)]  # fmt: skip
_ISO: list[dict[str, Value]] = [
    {"terrain": "iso8608", "terrain_class": c, "terrain_seed": 1.0} for c in "ABC"
]
_STEPS: list[dict[str, Value]] = [{"terrain": "step", "terrain_height": h} for h in (0.002, -0.002)]
_RAMPS: list[dict[str, Value]] = [{"terrain": "ramp", "terrain_angle": math.radians(a)} for a in (2.0, -2.0)]
FLOORS: tuple[dict[str, Value], ...] = (*_SINES, *_ISO, *_STEPS, *_RAMPS)
#: (compensation, height sensor) of each run of a floor.
MODES = (("true", "none"), ("estimated", "none"), ("estimated", "through-arc"), ("off", "none"))
#: The terrain preset's floor, the drift runs' (5 mm, 0.5 m).
DRIFT_FLOOR: dict[str, Value] = {"terrain": "sine", "terrain_period": 0.5, "terrain_amplitude": 0.005}
DRIFT_DURATIONS = (60.0, 600.0)  # [s]
#: The targets: (floor [m], multiple of true's error [-]) without and with a torch height sensor.
TARGET = (3e-4, 3.0)
TARGET_HEIGHT_SENSED = (1.5e-4, 3.0)
#: The drift target: the late window's peak at most this multiple of the early one's.
DRIFT_RATIO = 1.5
#: What a floor run keeps [m], then the judgement (the matched ``true`` run's peak, the bound, 1/0).
FLOOR_METRICS = (
    "peak_e3_after_2s", "rms_e3_after_2s", "peak_e3_after_10s", "rms_e3_after_10s",
    "peak_distance_after_2s", "rms_distance_after_2s", "stopped_at",
)  # fmt: skip
JUDGEMENT = ("true_peak", "target_bound", "distance_excess", "meets_target")
#: What a drift run keeps: peaks [m], their ratio [-], the drift rate [m/s], the windows [s], 1/0.
DRIFT_METRICS = (
    "peak_e3_early", "peak_e3_late", "drift_ratio", "drift_rate",
    "early_start", "early_end", "late_start", "late_end", "stopped_at", "meets_target",
)  # fmt: skip
#: The swept columns of both tables (floors are lists of points, not a product).
AXES = ("controller", "speed", *TERRAIN_NAMES, "duration", "compensation", "height_sensor")


def floor_points(
    *,
    controllers: Sequence[str] = ("lever",),
    speeds: Sequence[float] = SPEEDS,
    floors: Sequence[Mapping[str, Value]] = FLOORS,
    modes: Sequence[tuple[str, str]] = MODES,
    duration: float = 20.0,
    seed: int = 0,
) -> Sweep:
    """The floors sweep: every controller x speed x floor x mode, ``duration`` [s] each."""
    points = [
        _point(controller, speed, floor, duration, compensation, sensor)
        for controller in controllers
        for speed in speeds
        for floor in floors
        for compensation, sensor in modes
    ]
    return Sweep(AXES, tuple(points), seed=seed)


def drift_points(
    *,
    controllers: Sequence[str] = ("lever",),
    durations: Sequence[float] = DRIFT_DURATIONS,
    sensors: Sequence[str] = ("none", "through-arc"),
    floor: Mapping[str, Value] = DRIFT_FLOOR,
    speed: float = 0.1,
    seed: int = 0,
) -> Sweep:
    """The drift sweep: every controller x duration x height sensor, ``estimated``, one floor."""
    points = [
        _point(c, speed, floor, d, "estimated", s) for c in controllers for d in durations for s in sensors
    ]
    return Sweep(AXES, tuple(points), seed=seed)


def _point(controller: str, speed: float, floor: Mapping[str, Value], duration: float,
           compensation: str, sensor: str) -> tuple[Value, ...]:  # fmt: skip
    terrain = [floor.get(name, PARAMETERS[name].default) for name in TERRAIN_NAMES]
    return (controller, float(speed), *terrain, float(duration), compensation, sensor)


def _simulate(spec: RunSpec) -> tuple[dict[str, np.ndarray] | None, float, str | None]:
    """(columns, stop time or nan, error) of one run; columns None when the run stopped or failed."""
    values = spec.mapping
    try:
        scenario = build_scenario(values, name=f"run{spec.index}", seed=spec.seed)
        result = simulate(scenario, build_controller(values, scenario))
    except SimulationError as error:
        return None, float(error.time), f"SimulationError: {' '.join(str(error).split())}"
    except Exception as error:  # noqa: BLE001 - a failed run must not stop the sweep
        return None, math.nan, f"{type(error).__name__}: {' '.join(str(error).split())}"
    return {name: np.asarray(result.columns[name]) for name in ("t", "e3", "position_error")}, math.nan, None


def _after(columns: Mapping[str, np.ndarray], name: str, start: float) -> tuple[float, float]:
    """(peak |x|, RMS) of a column from ``min(start, half the run)`` on."""
    t = columns["t"]
    values = np.abs(columns[name][t >= min(start, 0.5 * float(t[-1]))])
    return float(values.max()), float(np.sqrt(np.mean(values**2)))


def floor_run(spec: RunSpec) -> RunRecord:
    """One run of the floors sweep: :data:`FLOOR_METRICS` (the judgement is :func:`judge`'s)."""
    columns, stopped, error = _simulate(spec)
    size = len(FLOOR_METRICS) + len(JUDGEMENT)
    if columns is None:
        metrics: tuple[float | None, ...] = (None,) * (len(FLOOR_METRICS) - 1) + (_number(stopped),)
        return RunRecord(spec.index, metrics + (None,) * len(JUDGEMENT), error)
    numbers = (
        *_after(columns, "e3", 2.0),
        *_after(columns, "e3", 10.0),
        *_after(columns, "position_error", 2.0),
    )
    record = RunRecord(spec.index, (*numbers, None, *(None,) * len(JUDGEMENT)))
    assert len(record.metrics) == size
    return record


def drift_windows(duration: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The early and late windows of a run of ``duration`` [s] (the module's docstring)."""
    lead = min(10.0, 0.5 * duration)
    width = min(100.0, 0.5 * (duration - lead))
    return (lead, lead + width), (duration - width, duration)


def drift_run(spec: RunSpec) -> RunRecord:
    """One run of the drift sweep: :data:`DRIFT_METRICS`."""
    columns, stopped, error = _simulate(spec)
    values = spec.mapping
    (a, b), (c, d) = drift_windows(float(values["duration"]))
    if columns is None:
        metrics: tuple[float | None, ...] = (None,) * 4 + (a, b, c, d, _number(stopped))
        flag = 0.0 if values["height_sensor"] != "none" else None
        return RunRecord(spec.index, (*metrics, flag), error)
    t, e3 = columns["t"], columns["e3"]
    early = float(np.abs(e3[(t >= a) & (t <= b)]).max())
    late = float(np.abs(e3[(t >= c) & (t <= d)]).max())
    ratio = late / early if early > 0.0 else math.inf
    fit = t >= a
    rate = float(np.polyfit(t[fit], e3[fit], 1)[0]) if np.count_nonzero(fit) > 1 else math.nan
    flag = None if values["height_sensor"] == "none" else float(ratio <= DRIFT_RATIO)
    return RunRecord(spec.index, (early, late, _number(ratio), _number(rate), a, b, c, d, None, flag))


def _number(value: float) -> float | None:
    return value if math.isfinite(value) else None


def judge(table: SweepTable) -> SweepTable:
    """The floors table with :data:`JUDGEMENT` filled in, each ``estimated`` row against its ``true`` row.

    ``true_peak`` is the matched true run's peak (after 2 s; after 10 s with a torch height
    sensor), ``target_bound`` the bound, ``distance_excess`` the peak distance to the seam
    after 2 s less the true run's [m], ``meets_target`` 1 or 0 (0 for a run that stopped;
    empty when there is no target or no finished true run to compare with).
    """
    columns = table.columns
    at = {name: columns.index(name) for name in columns}
    key_names = [n for n in table.parameters if n not in ("compensation", "height_sensor")]
    truth = {}
    for row in table.rows:
        if row[at["compensation"]] == "true" and row[-1] is None:
            truth[tuple(row[at[n]] for n in key_names)] = row
    rows = []
    for row in table.rows:
        cells = list(row)
        reference = truth.get(tuple(row[at[n]] for n in key_names))
        if row[at["compensation"]] == "estimated" and reference is not None:
            sensed = row[at["height_sensor"]] != "none"
            metric = "peak_e3_after_10s" if sensed else "peak_e3_after_2s"
            floor, multiple = TARGET_HEIGHT_SENSED if sensed else TARGET
            true_peak = float(reference[at[metric]])  # type: ignore[arg-type]
            bound = max(floor, multiple * true_peak)
            peak = row[at[metric]]
            cells[at["true_peak"]], cells[at["target_bound"]] = true_peak, bound
            cells[at["meets_target"]] = 0.0 if peak is None else float(float(peak) <= bound)
            distance = row[at["peak_distance_after_2s"]]
            if distance is not None:
                true_distance = float(reference[at["peak_distance_after_2s"]])  # type: ignore[arg-type]
                cells[at["distance_excess"]] = float(distance) - true_distance
        rows.append(tuple(cells))
    return SweepTable(table.parameters, table.metrics, tuple(rows))
