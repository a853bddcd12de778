"""The numbers one quotes about a run, computed from its columns: :func:`summarize`."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from wmm.sim.result import arm_columns

#: Settling band on the 3-D position error [m].
SETTLING_POSITION = 0.5e-3
#: Settling band on the heading error |e4| [rad].
SETTLING_HEADING = math.radians(0.5)


def settling_time(
    t: np.ndarray,
    position_error: np.ndarray,
    e4: np.ndarray,
    *,
    position_band: float = SETTLING_POSITION,
    heading_band: float = SETTLING_HEADING,
) -> float | None:
    """The last time [s] the position error exceeds ``position_band`` or |e4| ``heading_band``.

    Returns:
        0.0 if the run never leaves the bands; None if it is outside them at its last
        sample (it never settles); else the time of the last sample outside.
    """
    outside = (position_error > position_band) | (np.abs(e4) > heading_band)
    if not outside.any():
        return 0.0
    last = int(np.flatnonzero(outside)[-1])
    return None if last == t.size - 1 else float(t[last])


def summarize(columns: Mapping[str, np.ndarray], **extra: object) -> dict[str, object]:
    """Summary of a run's columns (see :data:`wmm.sim.result.COLUMNS`).

    Keys (SI units): ``peak_position_error``, ``rms_position_error`` [m];
    ``peak_e1``, ``peak_e2``, ``peak_e3`` [m], ``peak_e4`` [rad] (peaks of the absolute
    values); ``settling_time`` [s] or None (:func:`settling_time`); ``final_e1`` ..
    ``final_e4``, ``final_position_error``, ``final_P_mx``; ``peak_wheel_rate``,
    ``peak_joint_rate`` [rad/s]; ``max_V_increase`` (the largest rise of the Lyapunov
    function (2.19) between consecutive samples, 0 if it never rises, None for a
    controller without one) and
    ``max_V_increase_relative`` (the largest rise relative to V before it, which may
    be at another sample);
    ``saturation_count`` (samples at which a rate limit bound); ``n_samples``;
    ``duration`` [s]; plus ``extra`` (the simulator adds step counts and the stop reason).
    """
    n = int(columns["t"].size)
    out: dict[str, object] = {"n_samples": n}
    if n == 0:
        out.update(extra)
        return out
    error = columns["position_error"]
    e4 = columns["e4"]
    out["duration"] = float(columns["t"][-1])
    out["peak_position_error"] = float(np.max(error))
    out["rms_position_error"] = float(np.sqrt(np.mean(error**2)))
    for name in ("e1", "e2", "e3", "e4"):
        out[f"peak_{name}"] = float(np.max(np.abs(columns[name])))
    out["settling_time"] = settling_time(columns["t"], error, e4)
    for name in ("e1", "e2", "e3", "e4", "position_error", "P_mx"):
        out[f"final_{name}"] = float(columns[name][-1])
    wheels = np.abs(np.concatenate((columns["wheel_left"], columns["wheel_right"])))
    joints = np.abs(np.concatenate([columns[name] for name in arm_columns(columns)[1]]))
    out["peak_wheel_rate"] = float(np.max(wheels))
    out["peak_joint_rate"] = float(np.max(joints))
    lyapunov = columns["V"]
    rises = np.diff(lyapunov)
    if np.isnan(lyapunov).all():  # a controller without a Lyapunov function (the QP)
        out["max_V_increase"] = None
        out["max_V_increase_relative"] = None
    elif rises.size and np.nanmax(rises) > 0.0:
        k = int(np.nanargmax(rises))
        out["max_V_increase"] = float(rises[k])
        before = np.maximum(lyapunov[:-1], np.finfo(float).tiny)
        out["max_V_increase_relative"] = float(np.nanmax(rises / before))
    else:
        out["max_V_increase"] = 0.0
        out["max_V_increase_relative"] = 0.0
    out["saturation_count"] = int(np.count_nonzero(columns["saturated"]))
    out.update(extra)
    return out
