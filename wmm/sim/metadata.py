"""One builder of a run's summary and metadata, for every configuration of the kernel.

The simulation and the emulated experiment write the same keys, in every
compensation mode: a key that does not apply to a run is there with the value
None (``experiment`` in a simulation, ``pwm_saturation_count`` without motor
loops, the estimator's settings without an estimator), so that a script reading
``summary.json`` never meets a missing key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from wmm._version import __version__
from wmm.control.controller import Controller
from wmm.paths.seam import Seam
from wmm.robot.model import RobotModel
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Actuation, Stage
from wmm.sim.summary import summarize

#: Summary keys that only some configurations fill; None elsewhere (the batch path has no weld report;
#: the seam sensor's keys without a seam stage, the laser's and the rollers' own with the other).
OPTIONAL_SUMMARY_KEYS = (
    "pwm_saturation_count",
    "rollers_clipped_count",
    "weld",
    "seam_sensor",
    "seam_error_rms_after_10s",
    "seam_error_peak_after_10s",
    "seam_lateral_peak_after_10s",
    "seam_vertical_peak_after_10s",
    "seam_coasting_samples",
    "seam_blind_max",
    "seam_lost_at",
    "seam_rejected_readings",
    "rollers_bridging_samples",
    "rollers_dropped_samples",
)
#: Metadata keys that only some stages fill; None without them (the seam sensor's settings).
OPTIONAL_METADATA_KEYS = ("seam_sensor",)


def _plain(value: Any) -> Any:
    """``value`` in JSON types: arrays as lists, non-finite floats as None."""
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, list | tuple):
        return [_plain(item) for item in value]
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, Seam):  # a deviated seam's drawing
        return describe_seam(value)
    if value is not None and not isinstance(value, str | int | float | bool | dict):
        return repr(value)  # a deviation profile, a gap, a tack weld
    return value


def describe_seam(seam: Seam) -> dict[str, object]:
    """The seam as structured data: its type and its public parameters (SI; an unbounded length is None)."""
    fields = {name: _plain(value) for name, value in vars(seam).items() if not name.startswith("_")}
    return {"type": type(seam).__name__, **fields}


def build_summary(
    columns: Mapping[str, np.ndarray],
    parts: Sequence[Stage | Actuation],
    *,
    control_steps: int,
    integration_steps: int,
    mode: str,
    stopped: str | None,
) -> dict[str, object]:
    """The run's summary: :func:`~wmm.sim.summary.summarize`, then each stage's numbers."""
    summary = summarize(
        columns,
        n_control_steps=control_steps,
        n_integration_steps=integration_steps,
        mode=mode,
        stopped=stopped,
    )
    summary.update(dict.fromkeys(OPTIONAL_SUMMARY_KEYS))
    if len(columns["t"]):
        for part in parts:
            part.summarize(columns, summary)
    return summary


def build_metadata(
    scenario: Scenario,
    controller: Controller,
    robot: RobotModel,
    *,
    mode: str,
    stages: Sequence[Stage],
    actuation: Actuation,
    experiment: Mapping[str, object] | None = None,
) -> dict[str, object]:
    """What produced the run: scenario, controller, clocks, floor, stages, description, version."""
    sc = scenario
    metadata: dict[str, object] = {
        "scenario": sc.name,
        "seam": describe_seam(sc.seam),
        "controller": controller.name,
        "controller_parameters": dict(controller.parameters),
        "mode": mode,
        "duration": sc.duration,
        "control_period": sc.control_period,
        "integration_step": sc.integration_step,
        "start_pose": list(sc.start_pose),
        "start_joints": list(sc.start_joints),
        "terrain": None if sc.terrain is None else repr(sc.terrain),
        "pitch_model": sc.pitch_model,
        "caster_offset": sc.caster_offset,
        "compensation": sc.compensation,
    }
    metadata.update(dict.fromkeys(OPTIONAL_METADATA_KEYS))
    for stage in stages:
        metadata.update(stage.metadata())
    metadata["stages"] = [stage.name for stage in stages]
    metadata["actuation"] = {"name": actuation.name, **actuation.metadata()}
    metadata["description_parameters"] = dict(robot.params.overrides())
    if robot.arm is not None:
        metadata["arm"] = robot.arm.describe()
    metadata["experiment"] = None if experiment is None else dict(experiment)
    metadata["wmm_version"] = __version__
    return metadata
