"""The comparison's overlay: each scenario's torch position error under every controller."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from wmm.plots._figure import MM, column, new_figure, save_png, style_axes

SETTLED_BAND = 0.5e-3  # [m], the settling band of the summary


def comparison_figure(results: Mapping[tuple[str, str], Any]) -> Any:
    """Position error [mm, log scale] against time, one panel per scenario, one line per controller.

    Args:
        results: simulation results by (scenario, controller).
    """
    scenarios = list(dict.fromkeys(name for name, _ in results))
    figure, axes = new_figure(len(scenarios), 1, size=(8.0, 2.4 * len(scenarios) + 0.6), sharex=False)
    axes = np.atleast_1d(axes)
    for ax, scenario in zip(axes, scenarios, strict=True):
        for (name, controller), result in results.items():
            if name != scenario:
                continue
            error = np.maximum(column(result, "position_error"), 1e-9)  # log scale: no zeros
            ax.semilogy(column(result, "t"), error * MM, label=controller, linewidth=1.2)
        ax.axhline(SETTLED_BAND * MM, color="0.4", linestyle=":", linewidth=1.0, label="0.5 mm")
        ax.set_title(scenario, loc="left", fontsize=10)
        style_axes(ax, ylabel="position error [mm]")
    figure.suptitle("torch position error: the controllers side by side")
    return figure


def write_comparison_figure(results: Mapping[tuple[str, str], Any], path: str | os.PathLike[str]) -> Path:
    """Write :func:`comparison_figure` as a PNG, atomically."""
    return save_png(comparison_figure(results), path)
