"""Figures of the motor loop and of the emulated experiment: the thesis's Figs. 3-9 and 4-13 to 4-15.

:func:`velocity_response_figure` is Fig. 3-9 (the velocity loop's step response,
K1 = 30), drawn for the continuous law, the exact and the Euler sampled law at the
DSP's period, and a first-order motor. :func:`experiment_errors_figure`,
:func:`experiment_wheel_rates_figure` and :func:`experiment_joint_rates_figure` are
Figs. 4-13 to 4-15 from a :func:`~wmm.sim.experiment.run_experiment` result: what the
sensors measured against the truth. matplotlib is imported only when drawing.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from wmm.plots._figure import MM, ResultLike, column, new_figure, save_png, style_axes

#: The experiment's figures: (thesis number, file stem).
EXPERIMENT_FIGURES: tuple[tuple[str, str], ...] = (
    ("4-13", "fig4-13_experiment_errors"),
    ("4-14", "fig4-14_experiment_wheel_rates"),
    ("4-15", "fig4-15_experiment_joint_rates"),
)


def velocity_response_figure(
    reference: float = 10.0,
    *,
    gain: float = 30.0,
    period: float = 0.01,
    duration: float = 0.3,
    title: str = "Fig. 3-9  Velocity response with K1 = 30",
):
    """The velocity loop's response to a step of ``reference`` [rad/s at the wheel] (Fig. 3-9).

    Four curves: the continuous law (3.8), the sampled law at ``period`` [s] in its
    exact and Euler forms on the thesis's static motor, and the exact law on a
    first-order motor (:meth:`~wmm.actuators.MotorModel.typical`); the 1 % band dashed.
    """
    from wmm.actuators import MotorModel, Servo, continuous_step_response, step_response

    motor = MotorModel.wheel()
    figure, ax = new_figure(size=(8.0, 4.5))
    continuous = continuous_step_response(motor, reference, duration, gain=gain)
    ax.plot(continuous.t, continuous.speed, color="0.2", linewidth=1.6, label="continuous law (3.8)")
    for servo, colour, label in (
        (Servo(motor, gain=gain, period=period), "tab:blue", f"exact sampled, T = {period * 1e3:g} ms"),
        (Servo(motor, gain=gain, period=period, discretisation="euler"), "tab:orange", "Euler sampled"),
        (Servo(MotorModel.typical(), gain=gain, period=period), "tab:green", "exact, first-order motor"),
    ):
        response = step_response(servo, reference, duration)
        ax.plot(response.t, response.speed, color=colour, linewidth=1.1, label=label)
    for level in (0.99, 1.01):
        ax.axhline(level * reference, color="0.5", linestyle="--", linewidth=0.8)
    settle = continuous.time_within(0.01)
    ax.axvline(settle, color="0.5", linestyle=":", linewidth=0.9, label=f"within 1 % at {settle:.3f} s")
    style_axes(ax, ylabel="wheel speed [rad/s]")
    figure.suptitle(title)
    return figure


def experiment_errors_figure(result: ResultLike, *, title: str = "Fig. 4-13  Tracking errors, experiment"):
    """e1, e2, e3 [mm] and e4 [deg]: measured (thin) against true (thick)."""
    t = column(result, "t")
    figure, axes = new_figure(4, 1, size=(8.0, 8.0), sharex=True)
    for ax, name in zip(axes, ("e1", "e2", "e3", "e4"), strict=True):
        scale, unit = (np.degrees(1.0), "deg") if name == "e4" else (MM, "mm")
        ax.plot(t, column(result, f"{name}_measured") * scale, color="tab:orange", linewidth=0.6,
                label="measured")  # fmt: skip
        ax.plot(t, column(result, name) * scale, color="tab:blue", linewidth=1.2, label="true")
        ax.axhline(0.0, color="0.5", linewidth=0.6)
        style_axes(ax, ylabel=f"{name} [{unit}]", xlabel=None if name != "e4" else "time t [s]")
    figure.suptitle(title)
    return figure


def _rates_figure(result: ResultLike, motors: tuple[str, ...], labels: tuple[str, ...], ylabel: str,
                  title: str):  # fmt: skip
    t = column(result, "t")
    figure, axes = new_figure(len(motors), 1, size=(8.0, 2.4 * len(motors) + 1.0), sharex=True)
    for ax, motor, label in zip(np.atleast_1d(axes), motors, labels, strict=True):
        ax.plot(t, column(result, f"{motor}_measured"), color="tab:orange", linewidth=0.6,
                label="measured (encoder)")  # fmt: skip
        ax.plot(t, column(result, f"{motor}_command"), color="0.3", linestyle="--", linewidth=0.9,
                label="commanded")  # fmt: skip
        ax.plot(t, column(result, motor), color="tab:blue", linewidth=1.2, label="true")
        style_axes(ax, ylabel=f"{label} {ylabel}", xlabel=None)
    np.atleast_1d(axes)[-1].set_xlabel("time t [s]")
    figure.suptitle(title)
    return figure


def experiment_wheel_rates_figure(result: ResultLike, *, title: str = "Fig. 4-14  Wheel rates, experiment"):
    """Left and right wheel rates [rad/s]: encoder, command and truth."""
    return _rates_figure(result, ("wheel_left", "wheel_right"), ("left", "right"), "[rad/s]", title)


def experiment_joint_rates_figure(result: ResultLike, *, title: str = "Fig. 4-15  Joint rates, experiment"):
    """The three joint rates [rad/s]: encoder, command and truth."""
    motors = ("theta2_rate", "theta3_rate", "theta4_rate")
    return _rates_figure(result, motors, ("joint 2", "joint 3", "joint 4"), "[rad/s]", title)


def write_experiment_figures(result: ResultLike, directory: str | os.PathLike[str]) -> list[Path]:
    """Write Figs. 4-13 to 4-15 of an experiment result as PNGs into ``directory``.

    Returns:
        The paths written.
    """
    folder = Path(directory)
    written = []
    makers = (experiment_errors_figure, experiment_wheel_rates_figure, experiment_joint_rates_figure)
    for (_, stem), make in zip(EXPERIMENT_FIGURES, makers, strict=True):
        figure = make(result)
        written.append(save_png(figure, folder / f"{stem}.png"))
        figure.clear()
    return written
