"""The configuration figure (thesis Figs. 4-1 and 4-7): the run seen from above.

Two panels in plan view, at equal scale: the whole run, and a close-up of the
start where the transient lives. Each shows the seam, the torch tip's trace,
the platform centre's trace and a few poses of the robot: the platform body with
its two wheels, and the arm as it projects on the floor (along the heading to
``P_mx``, then sideways by ``P_my`` to the torch tip).
"""

from __future__ import annotations

import math

import numpy as np

from wmm.plots._figure import ResultLike, column, new_figure, parameter, style_axes

#: Platform body in the moving frame, ahead of and behind the axle [m] (drawing only).
BODY_AHEAD = 0.06
#: Margin of a panel around what it shows, as a fraction of its span.
MARGIN = 0.08
#: Width of one panel [in].
PANEL_WIDTH = 5.5


def configuration_figure(
    result: ResultLike,
    *,
    title: str = "Configuration along the seam",
    poses: int = 5,
    close_up: float = 10.0,
    close_up_poses: int = 5,
):
    """Plan view of the seam, the traces and a few robot poses.

    Args:
        result: a simulation result (:class:`wmm.sim.SimulationResult`).
        title: the figure's title.
        poses: about how many robot poses to draw in the whole run, at round times.
        close_up: length of the start shown in the right panel [s]; 0 for no close-up.
        close_up_poses: about how many robot poses to draw in the close-up.

    Returns:
        The matplotlib ``Figure``.
    """
    t = column(result, "t")
    duration = float(t[-1]) if t.size else 0.0
    windows = [(0.0, duration, "whole run")]
    if 0.0 < close_up < duration:
        windows.append((0.0, close_up, f"first {close_up:g} s"))
    limits = [_limits(result, (t >= start) & (t <= stop)) for start, stop, _ in windows]
    aspect = max((y1 - y0) / (x1 - x0) for (x0, x1), (y0, y1) in limits)
    width = PANEL_WIDTH * len(windows)
    figure, axes = new_figure(
        1, len(windows), size=(width, min(max((PANEL_WIDTH - 1.0) * aspect + 1.2, 3.8), 6.5))
    )
    panels = list(axes) if len(windows) > 1 else [axes]
    for ax, (start, stop, label), count, (xlim, ylim) in zip(
        panels, windows, (poses, close_up_poses), limits, strict=False
    ):
        _draw_panel(ax, result, start, stop, count)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"{label} (0 to {stop:g} s)", fontsize="medium")
    panels[0].legend(loc="best", fontsize="small", framealpha=0.9)
    figure.suptitle(title)
    return figure


def _draw_panel(ax, result: ResultLike, start: float, stop: float, poses: int) -> None:
    """One plan-view panel over the samples with start <= t <= stop [s]."""
    t = column(result, "t")
    keep = (t >= start) & (t <= stop)
    ax.plot(
        column(result, "ref_x")[keep],
        column(result, "ref_y")[keep],
        color="0.15",
        linewidth=3.0,
        alpha=0.35,
        label="seam (reference)",
        solid_capstyle="round",
    )
    ax.plot(
        column(result, "torch_x")[keep],
        column(result, "torch_y")[keep],
        color="tab:red",
        linewidth=1.2,
        label="torch tip",
    )
    ax.plot(
        column(result, "x_c")[keep],
        column(result, "y_c")[keep],
        color="tab:blue",
        linewidth=1.2,
        label="platform centre C",
    )
    if keep.any():
        chosen = np.unique(np.searchsorted(t, pose_times(start, stop, poses)).clip(0, t.size - 1))
        for number, k in enumerate(chosen):
            shade = 0.25 + 0.55 * number / max(len(chosen) - 1, 1)
            _draw_pose(ax, result, int(k), color=(0.0, 0.0, 0.0, shade), first=number == 0)
    style_axes(ax, xlabel="world x [m]", ylabel="world y [m]", legend=False)


def pose_times(start: float, stop: float, count: int) -> np.ndarray:
    """About ``count`` round times from ``start`` to ``stop`` [s], a step of 1, 1.5, 2, 2.5, 3 or 5 x 10^k."""
    if count < 2 or stop <= start:
        return np.array([start])
    wanted = (stop - start) / (count - 1)
    decade = 10.0 ** math.floor(math.log10(wanted))
    step = next(m * decade for m in (1.0, 1.5, 2.0, 2.5, 3.0, 5.0, 10.0) if m * decade >= wanted * (1 - 1e-9))
    return start + step * np.arange(math.floor((stop - start) / step * (1 + 1e-9)) + 1)


def _draw_pose(ax, result: ResultLike, k: int, *, color: tuple[float, ...], first: bool) -> None:
    """The platform body, wheels, arm and torch tip at sample ``k``, seen from above."""
    b = parameter(result, "b")
    r = parameter(result, "r")
    behind = parameter(result, "caster_offset")
    x, y, phi = (float(column(result, name)[k]) for name in ("x_c", "y_c", "phi"))
    p_mx, p_my = float(column(result, "P_mx")[k]), float(column(result, "P_my")[k])
    rotation = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    centre = np.array([x, y])

    def world(points: list[tuple[float, float]]) -> np.ndarray:
        return centre + np.asarray(points, dtype=float) @ rotation.T

    body = world([(BODY_AHEAD, b), (-behind, b), (-behind, -b), (BODY_AHEAD, -b), (BODY_AHEAD, b)])
    ax.plot(body[:, 0], body[:, 1], color=color, linewidth=1.0, label="robot poses" if first else None)
    for side in (b, -b):
        wheel = world([(r, side), (-r, side)])
        ax.plot(wheel[:, 0], wheel[:, 1], color=color, linewidth=3.5, solid_capstyle="butt")
    arm = world([(0.0, 0.0), (p_mx, 0.0), (p_mx, p_my)])
    ax.plot(arm[:, 0], arm[:, 1], color=color, linewidth=1.6)
    ax.plot(arm[-1, 0], arm[-1, 1], marker="o", markersize=3.5, color="tab:red")
    label_at = world([(-behind, 0.0)])[0]
    ax.annotate(
        f"{float(column(result, 't')[k]):.3g} s",
        label_at,
        fontsize="x-small",
        color="0.2",
        xytext=(-3, -3),
        textcoords="offset points",
        ha="right",
        va="top",
        bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.8},
    )


def _limits(result: ResultLike, keep: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    """Plan-view limits [m] around the samples kept, robot bodies included."""
    reach = parameter(result, "caster_offset") + parameter(result, "b")
    xs = np.concatenate([column(result, name)[keep] for name in ("ref_x", "torch_x", "x_c")])
    ys = np.concatenate([column(result, name)[keep] for name in ("ref_y", "torch_y", "y_c")])
    low = np.array([xs.min(), ys.min()]) - reach
    high = np.array([xs.max(), ys.max()]) + reach
    pad = MARGIN * float(max(high - low))
    return (low[0] - pad, high[0] + pad), (low[1] - pad, high[1] + pad)
