"""What the controller is told about the floor: the scenario's terrain compensation.

The floor moves the torch through the Jacobian columns of the virtual joints
terrain_z (d0) and terrain_pitch (theta1); the arm mapping (2.25) subtracts that
motion using the rates in the :class:`~wmm.control.controller.Observation`.
The virtual joints depend on the travel s alone, so their rates are a gradient
over s times the speed: ``d0dot = f'(s) v``, ``theta1dot = -u'(s) v / (1 + u^2)``
(``u = tan(-theta1)``). The law's v (2.21) does not depend on the arm command, so
the controller computes v first and multiplies: :class:`TerrainFeed` hands it the
gradient (``terrain_gradient``) and, for controllers that do not use it, the rates
at the previous command's speed (``terrain_rates``). No fixed point is needed;
what remains is the zero-order hold (the gradient changes during the period, about
0.04 mm of torch height on the 5 mm, 0.5 m floor at 10 ms). By compensation:

- ``"true"``: the gradient of the true floor at the current travel.
- ``"estimated"``: a :class:`~wmm.sensors.tilt.TiltSensor`, read at every control
  instant, and the odometry's travel feed a terrain estimator; two
  :class:`~wmm.terrain.tracker.SlopeTracker` over s (``tracking_wavenumber``)
  turn its d0 and the measured pitch into the gradient. The tilt is first
  advanced by the sensor's (datasheet) time constant times the tracked pitch
  rate, undoing the lag of its low-pass. Both start from the start's one fact,
  the torch's height (:class:`~wmm.sim.start_fact.StartFact`), read at the pitch
  of the first tilt reading. ``"chord"`` inverts the
  two-contact geometry, reading its past through a centred mean (``chord_window``)
  so that its noise stays bounded instead of growing as a random walk; it takes
  the floor under the platform at the start as straight along the first pitch
  (``floor_behind="flat"``: no relief known), so the relief there is an error
  that repeats with the period c for ever (3.6 mm peak |e3| after 2 s on the
  terrain preset, lyapunov, 20 s); handed the true floor there (``"known"``, an
  oracle), it is nearly exact for an ideal sensor.
  ``"integrating"`` is the thesis's (2.4): it takes the chord pitch for the slope
  at the axle, so its d0 is the floor smoothed over c and lagged by c / 2, as
  wrong in rate as no estimate at all on a 0.5 m period floor. The chord
  estimator learns the floor forward only: while the platform is behind the
  furthest travel reached (the thesis's start backs up a few millimetres) the
  estimate is held and the gradient given is zero.
- ``"off"``: zero rates; only the feedback k3 fights the floor.

The feed also says what the controller believes the virtual joints are, for the
record (``d0_est``, ``theta1_est``): the truth for ``"true"``, the estimator's
for ``"estimated"``, a flat floor (0, 0) for ``"off"``.
"""

from __future__ import annotations

import copy
import math

from wmm.sensors.tilt import TiltSensor
from wmm.sim.plant import Plant
from wmm.sim.scenario import Scenario
from wmm.sim.start_fact import StartFact
from wmm.terrain.estimator import ChordEstimator, IntegratingEstimator, TerrainEstimator
from wmm.terrain.tracker import SlopeTracker

Pair = tuple[float, float]


class TerrainFeed:
    """The floor as the controller sees it, one control instant after another.

    Args:
        scenario: gives the compensation, the estimator, its sensor and filters.
        plant: the true floor (its virtual joints and their gradient over s).
    """

    def __init__(self, scenario: Scenario, plant: Plant, *, start: StartFact | None = None) -> None:
        self.mode = scenario.compensation
        self.plant = plant
        self.start = start
        self.sensor: TiltSensor | None = None
        self.estimator: TerrainEstimator | None = None
        self.trackers: tuple[SlopeTracker, SlopeTracker] | None = None
        if self.mode == "estimated":
            sensor = scenario.tilt_sensor
            self.sensor = (
                TiltSensor(sample_period=scenario.control_period) if sensor is None else copy.deepcopy(sensor)
            )
            self.estimator = make_estimator(scenario)
            wavenumber = scenario.tracking_wavenumber
            self.trackers = (SlopeTracker(wavenumber), SlopeTracker(wavenumber))
        self.reset()

    def reset(self) -> None:
        """Start over at s = 0 (the sensor restarts from its seed)."""
        self._s = 0.0  # travel at the last estimator update, the furthest reached [m]
        self._t = 0.0  # time of the last estimator update [s]
        self._t_sensor = 0.0  # time of the last sensor reading [s]
        self._started = False
        self._gradient: Pair = (0.0, 0.0)
        self._believed: Pair = self.plant.terrain_joints(0.0) if self.mode == "true" else (0.0, 0.0)
        for part in (self.sensor, self.estimator, *(self.trackers or ())):
            if part is not None:
                part.reset()

    @property
    def believed_joints(self) -> Pair:
        """(d0 [m], theta1 [rad]) as the controller knows them, for the record."""
        return self._believed

    def observe(self, t: float, s: float, last_speed: float, *, sample: bool) -> tuple[Pair, Pair | None]:
        """The terrain rates and gradient for the controller at time t [s] and travel s [m].

        Args:
            t: time [s].
            s: distance travelled [m].
            last_speed: the previous command's platform speed [m/s].
            sample: a control instant, where the sensor is read and the estimator
                updated (the estimate is held between them, e.g. in RK4 stages).

        Returns:
            ``(terrain_rates, terrain_gradient)`` for the
            :class:`~wmm.control.controller.Observation`: the rates at
            ``last_speed`` [m/s, rad/s] and the gradient [-, rad/m], or
            ``((0, 0), None)`` with compensation off.

        Raises:
            ParameterError: the estimator refused a value (non-finite).
        """
        if self.mode == "off":
            return (0.0, 0.0), None
        if self.mode == "true":
            self._gradient = self.plant.terrain_gradient(s)
            self._believed = self.plant.terrain_joints(s)
        elif sample:
            self._update(t, s)
        gradient = self._gradient
        return (gradient[0] * last_speed, gradient[1] * last_speed), gradient

    def _update(self, t: float, s: float) -> None:
        sensor, estimator, trackers = self.sensor, self.estimator, self.trackers
        assert sensor is not None and estimator is not None and trackers is not None
        theta1_true = self.plant.terrain_joints(s)[1]
        if not self._started:
            tilt = sensor.measure(theta1_true, 0.0)
            if self.start is not None and not _floor_given(estimator):
                # the start's one fact: the torch's height, at the pitch the tilt reads;
                # under the platform the floor is taken straight along that pitch
                estimator.initial_height = self.start.height_of_c(tilt)
                if isinstance(estimator, ChordEstimator):
                    estimator.initial_slope = math.tan(-tilt)
                estimator.reset()
            estimate = estimator.update(tilt, 0.0, 0.0)
            ds = 0.0
            self._started = True
        else:
            tilt = sensor.measure(theta1_true, t - self._t_sensor)
            self._t_sensor = t
            ds, dt = s - self._s, t - self._t
            if ds < 0.0 and isinstance(estimator, ChordEstimator):  # behind the furthest travel: hold
                self._gradient = (0.0, 0.0)
                return
            if dt > 0.0:  # undo the sensor's lag: theta1(t) ~ output + tau theta1dot
                tilt += sensor.time_constant * self._gradient[1] * ds / dt
            estimate = estimator.update(tilt, ds, dt)
        self._s, self._t = s, t
        self._gradient = (trackers[0].update(estimate.d0, ds), trackers[1].update(estimate.theta1, ds))
        self._believed = (estimate.d0, estimate.theta1)


def _floor_given(estimator: TerrainEstimator) -> bool:
    """Whether the estimator was handed the floor behind the start (``floor_behind="known"``)."""
    return isinstance(estimator, ChordEstimator) and estimator.behind is not None


def make_estimator(scenario: Scenario) -> TerrainEstimator:
    """The scenario's terrain estimator; the feed starts it on the start's fact.

    Nothing of the true floor reaches it: its height at the start comes from the
    torch's height and the first tilt reading (:class:`~wmm.sim.start_fact.StartFact`),
    and the chord estimator takes the floor under the platform at the start, on
    [-c, 0], as straight along that pitch (``floor_behind="flat"``: no relief
    assumed); only with ``floor_behind="known"``, an oracle for studies, is it
    handed the scenario's true floor there. It reads its past through a mean
    ``chord_window`` wide. The estimators' own rate filters are not used (the feed
    tracks the gradient over s instead).
    """
    if scenario.estimator == "integrating":
        return IntegratingEstimator(rate_bandwidth=None)
    behind = scenario.terrain if scenario.floor_behind == "known" else None
    return ChordEstimator(
        scenario.caster_offset,
        behind=behind,
        rate_bandwidth=None,
        window=scenario.chord_window,
    )
