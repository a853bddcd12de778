"""The weld as a stage of the kernel: :class:`WeldStage`, the metrics, the arc, the weave, the report.

Every control instant, before the controller (:meth:`WeldStage.sense`):

- while the arc is off, it decides whether it strikes now: ``start`` at the first
  instant, a time at the first instant at or after it, ``settled`` once every metric
  has stayed in its band for the procedure's ``settle_time`` (the torch's pose at
  this instant, its travel speed and heat input over the last period), at the latest
  ``arc_on_latest`` after the start;
- from arc on, it moves the reference the controller tracks (the belief's) by the
  weave (:func:`~wmm.weld.weaving.weaving_reference`), and errors a seam sensor
  measured against the centreline (the prototype's rollers) by the same offset, in the
  believed platform frame. Run it after the sensing stages.

Every recorded sample (:meth:`WeldStage.row`) it measures the TRUE torch against
the TRUE seam (:mod:`wmm.weld.metrics`): ``seam_s``, ``ctwd_error``,
``lateral_error`` (from the weave's offset after arc on), ``work_angle``,
``travel_angle``, ``travel_speed`` (of the held command's motion, the floor's
included) and ``heat_input`` (over the moving mean of the travel speed). After the
run it adds ``summary["weld"]`` (:func:`~wmm.weld.report.weld_summary`, with the
arc on as it happened).

The stage reads the truth when the row is taken, after the controller, so it keeps
the kernel's :class:`~wmm.sim.truth.Truth` (filled in place) from :meth:`reset`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from wmm.paths.closest import SeamPoint
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Stage
from wmm.sim.truth import Truth
from wmm.weld.metrics import sample_metrics
from wmm.weld.procedure import WeldingProcedure, default_procedure
from wmm.weld.report import bands, weld_summary
from wmm.weld.weaving import weaving_reference

_SLACK = 1e-9  # [s]

#: The weld's columns, in the record's order.
WELD_STAGE_COLUMNS = (
    Column("seam_s", "m", "arc length of the true seam's point closest to the torch tip"),
    Column("ctwd_error", "m", "contact-tip-to-work distance minus the procedure's, along the torch axis"),
    Column(
        "lateral_error", "m", "torch tip across the seam, perpendicular to the torch, from the weave's offset"
    ),
    Column("work_angle", "rad", "work angle (AWS A3.0): the wall's normal to the plane of torch and seam"),
    Column("travel_angle", "rad", "travel angle (AWS A3.0), + drag, - push"),
    Column("travel_speed", "m/s", "speed of the tip's closest seam point along the seam"),
    Column("heat_input", "J/m", "arc_efficiency voltage current over the travel speed's moving mean"),
)


class WeldStage(Stage):
    """The welding procedure in the loop: arc on, weave, weld metrics and the weld report.

    Args:
        procedure: the welding procedure.
        planned_duration: the run's planned duration [s]; a run that stops earlier
            counts the seam it did not weld as out of band (None: no such count).
    """

    name = "weld"
    columns = WELD_STAGE_COLUMNS

    def __init__(self, procedure: WeldingProcedure, *, planned_duration: float | None = None) -> None:
        self.procedure = procedure
        self.planned_duration = planned_duration
        self._bands = bands(procedure)
        self._power = procedure.arc_efficiency * procedure.voltage * procedure.current
        self._truth: Truth | None = None
        self.arc_on_time: float | None = None
        self.forced = False

    # -- the run --------------------------------------------------------------------

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Arc off, no history; keep the truth for the rows."""
        self._truth = truth
        robot = truth.state.robot
        self._side = str(robot.params["torch_side"])
        self._s = 0.0
        self._ds = 0.0
        self._times: list[float] = []
        self._speeds: list[float] = []
        self._integral: list[float] = []
        self._window = 1  # index of the first time at or after the heat input window's start
        self._speed_ok = False  # the last row's travel speed and heat input in band
        self._run_start: float | None = None
        self._cached: tuple[list[float], SeamPoint] | None = None  # the settled rule's closest point
        self.arc_on_time = None
        self.forced = False

    def sense(self, truth: Truth, belief: Belief) -> None:
        """Strike the arc when the procedure says; from then on weave the belief's reference."""
        p = self.procedure
        if truth.sample and self.arc_on_time is None:
            t = truth.time
            if p.arc_on == "start":
                self.arc_on_time = t
            elif not isinstance(p.arc_on, str):
                if t >= float(p.arc_on) - _SLACK:
                    self.arc_on_time = t
            else:
                self._settle(truth)
        if self.arc_on_time is not None and p.weave.active:
            centre = belief.reference
            belief.reference = weaving_reference(
                centre, truth.seam, p, self.arc_on_time, torch_side=self._side
            )
            if belief.errors is not None:  # a seam sensor measured against the centreline: add the offset
                e1, e2, e4 = belief.errors
                ox, oy, _ = (belief.reference.position - centre.position).tolist()
                c, s = math.cos(float(centre.heading) - e4), math.sin(float(centre.heading) - e4)
                belief.errors = (e1 + c * ox + s * oy, e2 - s * ox + c * oy, e4)

    def _settle(self, truth: Truth) -> None:
        """The ``settled`` rule at this instant: the pose now, the speed and heat input of the last row."""
        t = truth.time
        ctwd, lateral, work, travel, _ = self._metrics(truth, with_speed=False)
        ok = self._speed_ok and self._in_band("ctwd_error", ctwd) and self._in_band("lateral_error", lateral)
        ok = ok and self._in_band("work_angle", work) and self._in_band("travel_angle", travel)
        if ok:
            self._run_start = t if self._run_start is None else self._run_start
            if t - self._run_start >= self.procedure.settle_time - _SLACK:
                self.arc_on_time = t
        else:
            self._run_start = None
        if self.arc_on_time is None and t >= self.procedure.arc_on_latest - _SLACK:
            self.arc_on_time, self.forced = t, True

    def row(self) -> tuple[float, ...]:
        """The weld metrics of the sample being recorded (the true torch, the true seam)."""
        truth = self._truth
        assert truth is not None
        ctwd, lateral, work, travel, speed = self._metrics(truth, with_speed=True)
        self._s = self._s_now
        if self._times and math.isfinite(
            speed
        ):  # the next sample's closest point, guessed: moved on at this speed
            self._ds = max(speed, 0.0) * max(truth.record_time - self._times[-1], 0.0)
        t = truth.record_time
        heat = self._heat_input(t, speed)
        if self.arc_on_time is not None and self.procedure.weave.active:
            lateral -= float(self.procedure.weave.offset(t - self.arc_on_time))
        if self.arc_on_time is None:  # what the settled rule reads at the next instant
            self._speed_ok = self._in_band("travel_speed", speed) and self._in_band("heat_input", heat)
        return (self._s, ctwd, lateral, work, travel, speed, heat)

    def _metrics(self, truth: Truth, *, with_speed: bool) -> tuple[float, float, float, float, float]:
        """The metrics of the truth's state: its closest seam point followed from the last row's."""
        state = truth.state
        rotation, tip = state.torch_views()
        x, y, z = tip.tolist()
        cached, self._cached = self._cached, None
        if cached is not None and cached[0] == state.q.tolist():
            here = cached[1]  # the row of the instant the settled rule just sensed
        else:
            here = truth.seam.closest((x, y, z), self._s + self._ds)  # from where the last speed took it
        if not with_speed:  # the settled rule: the row of the same instant comes next
            self._cached = (state.q.tolist(), here)
        self._s_now = here.s
        velocity = None
        if with_speed:
            tip_velocity = truth.tip_velocity
            if tip_velocity is None:  # a truth not filled by the kernel
                assert truth.velocity is not None
                tip_velocity = state.jacobian()[:3] @ truth.velocity  # LOCAL_WORLD_ALIGNED
            vx, vy, vz = tip_velocity.tolist()
            velocity = (vx, vy, vz)
        ax, ay, az = rotation[:, 2].tolist()
        return sample_metrics((x, y, z), (ax, ay, az), velocity, here.position, here.tangent,
                              here.tangent_rate, torch_side=self._side)  # fmt: skip

    def _heat_input(self, t: float, speed: float) -> float:
        """The heat input [J/m] at time t [s]: the power over the travel speed's moving mean (trapezoid)."""
        times, speeds, integral = self._times, self._speeds, self._integral
        if times and t <= times[-1]:  # a row recorded again at the same time (the run's last instant)
            times.pop(), speeds.pop(), integral.pop()
        integral.append(integral[-1] + 0.5 * (speed + speeds[-1]) * (t - times[-1]) if times else 0.0)
        times.append(t)
        speeds.append(speed)
        start = max(t - self.procedure.heat_input_window, times[0])
        span = t - start
        if span <= 0.0:
            mean = speed
        else:
            k = min(max(self._window, 1), len(times) - 1)  # the last row's, as start only grows
            while times[k] < start:
                k += 1
            self._window = k  # times[k - 1] < start <= times[k]
            weight = (start - times[k - 1]) / (times[k] - times[k - 1])
            before = integral[k - 1] + weight * (integral[k] - integral[k - 1])
            mean = (integral[-1] - before) / span
        return self._power / mean if mean > 0.0 else math.inf

    def _in_band(self, name: str, value: float) -> bool:
        _, lower, upper = self._bands[name]
        return lower <= value <= upper

    # -- after the run ----------------------------------------------------------------

    def metadata(self) -> Mapping[str, object]:
        """``weld``: the procedure, every key."""
        return {"weld": {"procedure": self.procedure.to_mapping()}}

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """``summary["weld"]``: the weld report, with the arc on as it struck in the run."""
        t = np.asarray(columns["t"], dtype=float)
        arc_on: tuple[int | None, bool] = (None, False)
        if self.arc_on_time is not None:
            index = np.flatnonzero(t >= self.arc_on_time - _SLACK)
            arc_on = (int(index[0]) if index.size else None, self.forced)
        summary["weld"] = weld_summary(columns, self.procedure, planned_duration=self.planned_duration,
                                       arc_on=arc_on)  # fmt: skip


def weld_stage(scenario: Scenario) -> WeldStage:
    """The weld stage of a scenario: its procedure (the default at its seam's speed if None)."""
    procedure = (
        scenario.procedure if scenario.procedure is not None else default_procedure(scenario.seam.speed)
    )
    return WeldStage(procedure, planned_duration=scenario.duration)
