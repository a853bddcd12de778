"""Every figure of wmm, as PNGs: the thesis's chapter 4 figures and those of the studies.

- a simulation result: :func:`write_thesis_figures` (the six of chapter 4) and each
  one alone, :func:`configuration_figure`; a comparison of controllers,
  :func:`comparison_figure`; an emulated experiment, :func:`write_experiment_figures`;
- the studies: :func:`disturbance_figure` (:func:`wmm.dynamics.disturbance_study`),
  :func:`convergence_figure` (:func:`wmm.sweep.convergence_region`) and
  :func:`lever_study_figure` (:func:`wmm.sweep.lever_arm_study`) and
  :func:`observer_study_figure` (``wmm sweep observer``, :func:`wmm.sweep.floor_points`).

Plotting sits at the edge of wmm: the studies return data and this package draws
it. Importing it does not import matplotlib; each figure function imports it when
it draws, on the Agg canvas and without pyplot, so it works headless and never
changes a user's backend.
"""

from wmm.plots.compare_figure import comparison_figure, write_comparison_figure
from wmm.plots.configuration import configuration_figure
from wmm.plots.convergence_figure import convergence_figure, write_convergence_figure
from wmm.plots.disturbance_figure import disturbance_figure, write_disturbance_figure
from wmm.plots.experiment_figures import (
    EXPERIMENT_FIGURES,
    experiment_errors_figure,
    experiment_joint_rates_figure,
    experiment_wheel_rates_figure,
    velocity_response_figure,
    write_experiment_figures,
)
from wmm.plots.lever_figure import lever_study_figure, write_lever_study_figure
from wmm.plots.observer_figure import observer_study_figure, write_observer_study_figure
from wmm.plots.seam_figure import seam_study_figure, write_seam_study_figure
from wmm.plots.thesis_figures import (
    FIGURES,
    errors_figure,
    joint_angles_figure,
    joint_rates_figure,
    speeds_figure,
    thesis_figures,
    wheel_rates_figure,
    write_thesis_figures,
)
from wmm.plots.weld_figure import weld_figure, write_weld_figure

__all__ = [
    "EXPERIMENT_FIGURES",
    "FIGURES",
    "comparison_figure",
    "configuration_figure",
    "convergence_figure",
    "disturbance_figure",
    "errors_figure",
    "experiment_errors_figure",
    "experiment_joint_rates_figure",
    "experiment_wheel_rates_figure",
    "joint_angles_figure",
    "joint_rates_figure",
    "lever_study_figure",
    "observer_study_figure",
    "seam_study_figure",
    "speeds_figure",
    "thesis_figures",
    "velocity_response_figure",
    "weld_figure",
    "wheel_rates_figure",
    "write_comparison_figure",
    "write_convergence_figure",
    "write_disturbance_figure",
    "write_experiment_figures",
    "write_lever_study_figure",
    "write_observer_study_figure",
    "write_seam_study_figure",
    "write_thesis_figures",
    "write_weld_figure",
]
