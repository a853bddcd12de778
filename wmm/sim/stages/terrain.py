"""The floor as the controller is told of it: :class:`TerrainStage`, the compensation modes as a stage.

It wraps :class:`~wmm.sim.terrain_feed.TerrainFeed` (true floor, tilt-sensor
estimate by the chord or the integrating estimator, or none) and writes the
belief's terrain fields: the rates and the gradient over the travel the
controller compensates, and the floor as the controller knows it (the record's
``d0_est`` and ``theta1_est``), which is also the floor in the controller's
state unless the compensation is ``true``: with ``estimated`` the estimator's, with
``off`` a flat floor (0, 0). The default
``estimated`` estimator, the observer, is :class:`~wmm.sim.stages.terrain_observer.ObserverStage`
(:func:`wmm.sim.stages.floor.terrain_stage` picks). The estimate is
updated at the control instants only and held in between (Runge-Kutta stages).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from wmm.sim.belief import Belief
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Stage
from wmm.sim.start_fact import start_fact
from wmm.sim.terrain_feed import TerrainFeed
from wmm.sim.truth import Truth

#: The metadata keys the stage always writes (None where the compensation mode has no estimator).
METADATA_KEYS = ("estimator", "floor_behind", "tracking_wavenumber", "chord_window", "tilt_sensor")
_TILT_FIELDS = ("noise_std", "bias", "bandwidth", "sample_period", "resolution", "seed")
#: The start's transient, excluded from the floor's summary numbers [s].
SETTLE_TIME = 2.0


def summarize_floor(columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
    """Add the peak true |e3| after :data:`SETTLE_TIME` (the floor's share of the torch height error) [m]."""
    t = columns["t"]
    late = t >= SETTLE_TIME
    if late.any():
        summary["peak_e3_after_2s"] = float(np.nanmax(np.abs(columns["e3"][late])))


class TerrainStage(Stage):
    """The scenario's compensation mode (``true``, ``estimated``, ``off``) as a sensing stage.

    Args:
        scenario: gives the compensation, the estimator and the tilt sensor.
    """

    name = "terrain estimator"

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.feed: TerrainFeed | None = None

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Build the feed over the true floor; start it at s = 0 on the start's fact (the torch's height)."""
        self.feed = TerrainFeed(self.scenario, truth.plant, start=start_fact(truth, belief))
        belief.terrain_estimate = self.feed.believed_joints

    def sense(self, truth: Truth, belief: Belief) -> None:
        """The rates, gradient and believed floor at ``truth``'s travel (the estimator updated at samples)."""
        feed = self.feed
        assert feed is not None
        rates, gradient = feed.observe(truth.time, truth.s, truth.v, sample=truth.sample)
        belief.terrain_rates = rates
        belief.terrain_gradient = gradient
        belief.terrain_estimate = feed.believed_joints
        if self.scenario.compensation != "true":  # the controller's floor is the believed one
            belief.terrain_joints = feed.believed_joints

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The peak true |e3| after the start, on a floor."""
        if self.scenario.terrain is not None:
            summarize_floor(columns, summary)

    def metadata(self) -> Mapping[str, object]:
        """The estimator's settings; the same keys in every mode (None where there is no estimator)."""
        sc = self.scenario
        if sc.compensation != "estimated":
            return dict.fromkeys(METADATA_KEYS)
        sensor = None if self.feed is None else self.feed.sensor
        return {
            "estimator": sc.estimator,
            "floor_behind": sc.floor_behind,
            "tracking_wavenumber": sc.tracking_wavenumber,
            "chord_window": sc.chord_window,
            "tilt_sensor": None if sensor is None else {name: getattr(sensor, name) for name in _TILT_FIELDS},
        }
