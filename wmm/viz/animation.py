"""Simulation results on meshcat's timeline: sampled, with the robot, seam, trace and error, overlaid.

A :class:`~wmm.sim.result.SimulationResult` is sampled at ``fps`` frames per second
of simulated time (not every control period: 25 to 30 frames/s look smooth and
keep the file small), and becomes one meshcat animation clip per moving node:
each visual geometry of the robot (from Pinocchio's geometry placements), the
reference point, the error vector (torch tip to reference point) and the pieces
of the torch's trace, which appear as the torch passes. Several results share
one timeline (:class:`Replay` gives each a name and an opacity, for a ghost).
Play, pause and scrub from meshcat's "Animations" controls.

Key frames are packed as float32 typed arrays (three.js reads ``times`` and
``values`` directly), about 30 bytes per geometry and frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from wmm.exceptions import ParameterError, check_positive
from wmm.sim.result import SimulationResult, arm_columns
from wmm.viz import scene
from wmm.viz._backend import import_meshcat
from wmm.viz.viewer import ROOT, Viewer

_FLOAT32 = 0x17  # msgpack ext code of a Float32Array in meshcat's viewer
_CAMERA_HEIGHT = 0.3  # [m] above C: the camera aims at the arm, not the wheels
_COORDINATES = ("x_c", "y_c", "phi", "d0", "theta1", "theta2", "theta3", "theta4")
_PLATFORM = _COORDINATES[:5]  # the coordinates of any robot; the arm's columns follow its arm


@dataclass(frozen=True, eq=False)
class Replay:
    """One result to animate, under a name, solid or as a translucent ghost.

    Attributes:
        result: the run.
        name: its node name in the scene.
        opacity: 1 for solid, e.g. 0.35 for a ghost, in (0, 1].
    """

    result: SimulationResult
    name: str = "robot"
    opacity: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.result, SimulationResult):
            raise ParameterError("result", type(self.result).__name__, "a SimulationResult")
        if not 0.0 < float(self.opacity) <= 1.0:
            raise ParameterError("opacity", self.opacity, "a number in (0, 1]")
        columns = self.result.columns
        arm = arm_columns(columns)[0] or _COORDINATES[5:]
        missing = [c for c in (*_PLATFORM, *arm, "t", "torch_x", "ref_x") if c not in columns]
        if missing or len(self.result) < 1:
            raise ParameterError(
                "result", f"columns missing: {missing}", "a result with samples of " + ", ".join(_COORDINATES)
            )


def as_replays(results: SimulationResult | Replay | Sequence[SimulationResult | Replay]) -> list[Replay]:
    """Results (or replays) as replays; bare results are named robot, robot_2, robot_3, ..."""
    items = [results] if isinstance(results, (SimulationResult, Replay)) else list(results)
    if not items:
        raise ParameterError("results", results, "at least one SimulationResult")
    replays = [
        item if isinstance(item, Replay) else Replay(item, "robot" if k == 0 else f"robot_{k + 1}")
        for k, item in enumerate(items)
    ]
    names = [replay.name for replay in replays]
    if len(set(names)) != len(names):
        raise ParameterError("names", names, "a different name for each replay")
    return replays


def sample(result: SimulationResult, times: np.ndarray) -> dict[str, np.ndarray]:
    """The result's coordinates, torch and reference at ``times`` [s], linearly interpolated.

    The arm's joints are its columns (:func:`~wmm.sim.result.arm_columns`): theta2..theta4
    for the thesis's arm, ``q_<joint>`` for another.

    Angles are unwrapped before interpolation; the wheel angles [rad] are integrated
    from the recorded wheel rates (zero if absent).
    """
    t = result.t
    out: dict[str, np.ndarray] = {}
    arm = arm_columns(result.columns)[0]
    for name in (*_PLATFORM, *arm, "torch_x", "torch_y", "torch_z", "ref_x", "ref_y", "ref_z"):
        values = np.unwrap(result[name]) if name == "phi" else result[name]
        out[name] = np.interp(times, t, values)
    for wheel in ("wheel_left", "wheel_right"):
        rates = result.columns.get(wheel, np.zeros_like(t))
        angle = np.concatenate(([0.0], np.cumsum(np.diff(t) * (rates[1:] + rates[:-1]) / 2)))
        out[wheel] = np.interp(times, t, angle)
    return out


class _Track:
    """A three.js keyframe track with float32 times [frames] and values, or boolean keys."""

    def __init__(self, prop: str, jstype: str, frames: np.ndarray, values: Any) -> None:
        self.prop, self.jstype, self.frames, self.values = prop, jstype, frames, values

    def lower(self) -> dict[str, Any]:
        import umsgpack

        if self.jstype == "boolean":
            keys = [
                {"time": float(f), "value": bool(v)} for f, v in zip(self.frames, self.values, strict=True)
            ]
            return {"name": "." + self.prop, "type": "boolean", "keys": keys}
        times = np.asarray(self.frames, dtype=np.float32)
        values = np.ascontiguousarray(self.values, dtype=np.float32).reshape(-1)
        return {
            "name": "." + self.prop,
            "type": self.jstype,
            "times": umsgpack.Ext(_FLOAT32, times.tobytes()),
            "values": umsgpack.Ext(_FLOAT32, values.tobytes()),
        }


def _pose_tracks(
    frames: np.ndarray, positions: np.ndarray, quaternions: np.ndarray | None
) -> dict[str, _Track]:
    tracks = {"position": _Track("position", "vector3", frames, positions)}
    if quaternions is not None:
        tracks["quaternion"] = _Track("quaternion", "quaternion", frames, quaternions)
    return tracks


def _x_to(direction: np.ndarray) -> np.ndarray:
    """Quaternions (x, y, z, w) turning the x axis onto each unit row of ``direction``."""
    quaternion = np.column_stack(
        (np.zeros(len(direction)), -direction[:, 2], direction[:, 1], 1.0 + direction[:, 0])
    )
    opposite = quaternion[:, 3] < 1e-9
    quaternion[opposite] = (0.0, 0.0, 1.0, 0.0)  # half a turn about z
    return quaternion / np.linalg.norm(quaternion, axis=1, keepdims=True)


def show_replays(
    viewer: Viewer,
    results: SimulationResult | Replay | Sequence[SimulationResult | Replay],
    *,
    fps: float = 30.0,
    terrain: object = None,
    follow: bool = True,
    play: bool = True,
    trace_step: float = 0.25,
    error_scale: float = 1.0,
) -> int:
    """Draw results in ``viewer`` and put them on meshcat's timeline; returns the frame count.

    Args:
        viewer: the scene to draw in.
        results: one result, several, or :class:`Replay` objects (names, ghost opacity).
        fps: animation frames per second of simulated time [1/s].
        terrain: the floor: None (flat), a callable f(s) [m] or a terrain profile, laid
            along the first run's platform path.
        follow: move the scene so that the camera follows the first run's platform.
        play: start playing when the page opens.
        trace_step: the trace appears in pieces of this much simulated time [s].
        error_scale: length factor of the drawn error vector (1: true length).
    """
    meshcat = import_meshcat().animation
    fps = check_positive("fps", fps)
    trace_step = check_positive("trace_step", trace_step)
    error_scale = check_positive("error_scale", error_scale)
    replays = as_replays(results)
    start = min(float(r.result.t[0]) for r in replays)
    end = max(float(r.result.t[-1]) for r in replays)
    count = int(math.floor((end - start) * fps + 1e-9)) + 1
    all_times = start + np.arange(count) / fps
    animation = meshcat.Animation(default_framerate=fps)
    model, visual_model = viewer.robot.model, viewer.robot.visual_model
    data, visual_data = model.createData(), visual_model.createData()
    first: dict[str, np.ndarray] = {}
    for replay in replays:
        t = replay.result.t
        inside = (all_times >= t[0] - 1e-9) & (all_times <= t[-1] + 1e-9)
        frames = np.flatnonzero(inside).astype(float)
        samples = sample(replay.result, all_times[inside])
        first = first or samples
        viewer.add_robot(replay.name, opacity=replay.opacity)
        paths = viewer.geometry_paths(replay.name)
        positions = np.empty((len(visual_model.geometryObjects), len(frames), 3))
        quaternions = np.empty((len(visual_model.geometryObjects), len(frames), 4))
        arm = arm_columns(replay.result.columns)[0]
        for k in range(len(frames)):
            q = viewer.robot.configuration(
                x=samples["x_c"][k], y=samples["y_c"][k], phi=samples["phi"][k], d0=samples["d0"][k],
                theta1=samples["theta1"][k], arm=[samples[name][k] for name in arm],
                wheel_left=samples["wheel_left"][k], wheel_right=samples["wheel_right"][k],
            )  # fmt: skip
            if k == 0:
                viewer.display(q, replay.name)
            pin.forwardKinematics(model, data, q)
            pin.updateGeometryPlacements(model, data, visual_model, visual_data)
            for g, placement in enumerate(visual_data.oMg):
                positions[g, k] = placement.translation
                quaternions[g, k] = pin.Quaternion(placement.rotation).coeffs()
        for g, geometry in enumerate(visual_model.geometryObjects):
            node = viewer.meshcat[paths[geometry.name]].path
            animation.clips[node] = meshcat.AnimationClip(
                _pose_tracks(frames, positions[g], quaternions[g]), fps
            )
        _add_scene(viewer, animation, replay, frames, samples, fps, trace_step, error_scale)
    path_xy = np.column_stack((first["x_c"], first["y_c"]))
    viewer.set_object(f"{ROOT}/terrain", scene.terrain_surface(terrain, path_xy=path_xy))
    # The camera aims between the platform centre C and the torch tip, above C.
    target = np.column_stack(
        (
            (first["x_c"] + first["torch_x"]) / 2,
            (first["y_c"] + first["torch_y"]) / 2,
            first["d0"] + _CAMERA_HEIGHT,
        )
    )
    if follow:
        viewer.look_at(target[0])
        frames = np.arange(len(target), dtype=float)
        animation.clips[viewer.meshcat[ROOT].path] = meshcat.AnimationClip(
            _pose_tracks(frames, -target, None), fps
        )
    else:
        low, high = target.min(axis=0), target.max(axis=0)
        viewer.look_at((low + high) / 2, distance=max(1.3, 0.9 * float(np.linalg.norm(high - low))))
    viewer.meshcat.set_animation(animation, play=play, repetitions=1)
    return count


def _add_scene(
    viewer: Viewer,
    animation: Any,
    replay: Replay,
    frames: np.ndarray,
    samples: dict[str, np.ndarray],
    fps: float,
    trace_step: float,
    error_scale: float,
) -> None:
    """The run's seam, reference point, error vector and trace, with their clips."""
    clip = import_meshcat().animation.AnimationClip
    base = f"{ROOT}/{replay.name}"
    full = replay.result
    seam = np.column_stack((full["ref_x"], full["ref_y"], full["ref_z"]))
    viewer.set_object(f"{base}/seam", scene.seam_line(seam[:: max(1, len(seam) // 2000)]))
    torch = np.column_stack((samples["torch_x"], samples["torch_y"], samples["torch_z"]))
    reference = np.column_stack((samples["ref_x"], samples["ref_y"], samples["ref_z"]))
    viewer.set_object(f"{base}/reference", scene.reference_marker())
    animation.clips[viewer.meshcat[f"{base}/reference"].path] = clip(
        _pose_tracks(frames, reference, None), fps
    )
    error = reference - torch
    length = np.linalg.norm(error, axis=1)
    direction = np.where(length[:, None] > 1e-12, error / np.maximum(length, 1e-12)[:, None], (1.0, 0.0, 0.0))
    scale = np.column_stack(
        (np.maximum(length * error_scale, 1e-9), np.ones(len(length)), np.ones(len(length)))
    )
    viewer.set_object(f"{base}/error", scene.error_segment())
    tracks = _pose_tracks(frames, torch, _x_to(direction))
    tracks["scale"] = _Track("scale", "vector3", frames, scale)
    animation.clips[viewer.meshcat[f"{base}/error"].path] = clip(tracks, fps)
    chunk = max(1, round(trace_step * fps))
    for k, (last, line) in enumerate(scene.trace_chunks(torch, chunk=chunk)):
        path = f"{base}/trace/{k:04d}"
        viewer.set_object(path, line)
        keys = [frames[0], frames[last]] if last > 0 else [frames[0]]
        visible = [False, True] if last > 0 else [True]
        track = _Track("visible", "boolean", np.array(keys), visible)
        animation.clips[viewer.meshcat[path].path] = clip({"visible": track}, fps)
