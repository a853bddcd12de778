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

Every recorded sample it measures the TRUE torch against the TRUE seam
(:mod:`wmm.weld.metrics`): ``seam_s``, ``ctwd_error``, ``lateral_error`` (from the
weave's offset after arc on), ``work_angle``, ``travel_angle``, ``travel_speed`` (of
the held command's motion, the floor's included) and ``heat_input`` (over the moving
mean of the travel speed). Until the arc strikes the settled rule needs them, so
:meth:`WeldStage.row` measures each sample as it is recorded; from arc on nothing
reads them during the run, so the row keeps the torch axis and the tip's velocity
and :meth:`WeldStage.complete` measures those rows after the run, the pose
vectorised (the same numbers, to round-off, at a fraction of the cost). Then it adds
``summary["weld"]`` (:func:`~wmm.weld.report.weld_summary`, with the arc on as it
happened).

The stage reads the truth when the row is taken, after the controller, so it keeps
the kernel's :class:`~wmm.sim.truth.Truth` (filled in place) from :meth:`reset`.
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Mapping

import numpy as np

from wmm.paths.closest import SeamPoint
from wmm.paths.seam import Seam
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Stage
from wmm.sim.truth import Truth
from wmm.weld.heat import RunningHeatInput
from wmm.weld.metrics import (
    SeamFrame,
    frame_from,
    heat_input,
    sample_metrics,
    sample_travel_speed,
    torch_pose,
    travel_speed,
)
from wmm.weld.procedure import WeldingProcedure, default_procedure
from wmm.weld.report import bands, weld_summary
from wmm.weld.weaving import weaving_reference

_SLACK = 1e-9  # [s]
_LATER = (math.nan,) * 7  # a row measured after the run (complete)
_MOTION = 6  # floats kept a row for complete: the torch axis (3) and the tip's velocity (3)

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
        self._heat = RunningHeatInput(self._power, self.procedure.heat_input_window)
        self._later = array("d")  # from arc on: each row's torch axis and tip velocity, for complete
        self._speed_ok = False  # the last row's travel speed and heat input in band
        self._run_start: float | None = None
        # the settled rule's q, closest point and pose, for the row of the same instant
        self._cached: tuple[list[float], SeamPoint, tuple[float, float, float, float]] | None = None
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
        """The weld metrics of the sample being recorded (the true torch, the true seam).

        Until the arc strikes the settled rule reads them at the next instant, so they
        are measured now; from arc on nothing reads them during the run: the row keeps
        the torch axis and the tip's velocity, and :meth:`complete` measures them all
        after the run (``nan`` until then).
        """
        truth = self._truth
        assert truth is not None
        if self.arc_on_time is not None:
            later, velocity = self._later, truth.tip_velocity
            later.extend(truth.state.torch_views()[0][:, 2].tolist())
            later.extend((velocity if velocity is not None else self._tip_velocity(truth)).tolist())
            return _LATER
        ctwd, lateral, work, travel, speed = self._metrics(truth, with_speed=True)
        self._s = self._s_now
        t = truth.record_time
        self._ds = _guess_step(speed, t, self._heat.times, self._ds)
        heat = self._heat.add(t, speed)
        self._speed_ok = self._in_band("travel_speed", speed) and self._in_band("heat_input", heat)
        return (self._s, ctwd, lateral, work, travel, speed, heat)

    def _tip_velocity(self, truth: Truth) -> np.ndarray:
        """The tip's world velocity (3,) [m/s] of the sample being recorded."""
        if truth.tip_velocity is not None:
            return truth.tip_velocity
        assert truth.velocity is not None  # a truth not filled by the kernel
        return truth.state.jacobian()[:3] @ truth.velocity  # LOCAL_WORLD_ALIGNED

    def _metrics(self, truth: Truth, *, with_speed: bool) -> tuple[float, float, float, float, float]:
        """The metrics of the truth's state: its closest seam point followed from the last row's."""
        state = truth.state
        rotation, tip = state.torch_views()
        x, y, z = tip.tolist()
        cached, self._cached = self._cached, None
        if cached is not None and cached[0] == state.q.tolist():
            here, pose = cached[1], cached[2]  # the row of the instant the settled rule just sensed
        else:
            here = truth.seam.closest((x, y, z), self._s + self._ds)  # from where the last speed took it
            ax, ay, az = rotation[:, 2].tolist()
            ctwd, lateral, work, travel, _ = sample_metrics((x, y, z), (ax, ay, az), None, here.position,
                                                            here.tangent, here.tangent_rate,
                                                            torch_side=self._side)  # fmt: skip
            pose = (ctwd, lateral, work, travel)
        self._s_now = here.s
        if not with_speed:  # the settled rule: the row of the same instant comes next
            self._cached = (state.q.tolist(), here, pose)
            return (pose[0], pose[1], pose[2], pose[3], math.nan)
        vx, vy, vz = self._tip_velocity(truth).tolist()
        speed = sample_travel_speed((x, y, z), (vx, vy, vz), here.position, here.tangent, here.tangent_rate)
        return (pose[0], pose[1], pose[2], pose[3], speed)

    def _in_band(self, name: str, value: float) -> bool:
        _, lower, upper = self._bands[name]
        return lower <= value <= upper

    # -- after the run ----------------------------------------------------------------

    def complete(self, columns: dict[str, np.ndarray]) -> None:
        """Measure the rows from arc on (the record's last ones), as :meth:`row` would have.

        The closest points are followed from the last row measured during the run: at
        once where the seam has a closed form (:meth:`~wmm.paths.Seam.closest_all`), else
        one by one, each from where the last speed took it, the heat input going on from
        its history; the pose is vectorised (:func:`~wmm.weld.metrics.torch_pose`).
        The stage itself is left as it was, so a second call gives the same columns.
        """
        truth = self._truth
        count = len(self._later) // _MOTION
        if truth is None or count == 0:
            return
        first = columns["t"].size - count
        t = columns["t"][first:]
        tips = np.stack([columns[f"torch_{axis}"][first:] for axis in "xyz"], axis=1)
        motion = np.frombuffer(self._later, dtype=float).reshape(count, _MOTION)
        velocities = motion[:, 3:]
        fast = truth.seam.closest_all(tips, self._s + self._ds)
        if fast is not None:  # a closed form: the closest points at once
            frame = frame_from(*fast, torch_side=self._side)
            speeds = travel_speed(frame, tips, velocities)
            heats = self._heat_after(columns, first, speeds)
        else:
            frame, speeds, heats = self._follow(truth.seam, tips, velocities, t)
        pose = torch_pose(frame, tips, motion[:, :3])
        lateral = pose.lateral
        if self.arc_on_time is not None and self.procedure.weave.active:
            lateral = lateral - self.procedure.weave.offset(t - self.arc_on_time)
        values = (frame.s, pose.ctwd_error, lateral, pose.work_angle, pose.travel_angle, speeds, heats)
        for column, value in zip(WELD_STAGE_COLUMNS, values, strict=True):
            columns[column.name][first:] = value

    def _follow(
        self, seam: Seam, tips: np.ndarray, velocities: np.ndarray, t: np.ndarray
    ) -> tuple[SeamFrame, np.ndarray, np.ndarray]:
        """The seam frame, travel speeds and heat inputs of rows measured after the run, one by one."""
        s_now, step, heat, closest = self._s, self._ds, self._heat.copy(), seam.closest
        found: list[tuple[float, ...]] = []  # s, point, tangent, tangent rate
        speeds: list[float] = []
        heats: list[float] = []
        for tip, velocity, time in zip(tips.tolist(), velocities.tolist(), t.tolist(), strict=True):
            here = closest(tip, s_now + step)
            speed = sample_travel_speed(tip, velocity, here.position, here.tangent, here.tangent_rate)
            s_now = here.s
            step = _guess_step(speed, time, heat.times, step)
            speeds.append(speed)
            heats.append(heat.add(time, speed))
            found.append((s_now, *here.position, *here.tangent, *here.tangent_rate))
        g = np.array(found)
        frame = frame_from(g[:, 0], g[:, 1:4], g[:, 4:7], g[:, 7:10], torch_side=self._side)
        return frame, np.array(speeds), np.array(heats)

    def _heat_after(self, columns: dict[str, np.ndarray], first: int, speeds: np.ndarray) -> np.ndarray:
        """The heat inputs [J/m] of the rows from ``first``, given their travel speeds [m/s]."""
        t = columns["t"]
        if np.all(np.diff(t) > 0.0):  # no time recorded twice: the whole record at once
            speed = np.concatenate((columns["travel_speed"][:first], speeds))
            power, window = self._power, self.procedure.heat_input_window
            return heat_input(t, speed, power=power, window=window)[first:]
        heat = self._heat.copy()
        return np.array(
            [heat.add(time, v) for time, v in zip(t[first:].tolist(), speeds.tolist(), strict=True)]
        )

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


def _guess_step(speed: float, t: float, times: list[float], step: float) -> float:
    """How far [m] the next sample's closest point is guessed past this one's: moved on at this speed.

    ``times`` are the rows' times before this one at t [s]; the last step is kept when
    there is none or the speed [m/s] is not finite.
    """
    if times and math.isfinite(speed):
        return max(speed, 0.0) * max(t - times[-1], 0.0)
    return step


def weld_stage(scenario: Scenario) -> WeldStage:
    """The weld stage of a scenario: its procedure (the default at its seam's speed if None)."""
    procedure = (
        scenario.procedure if scenario.procedure is not None else default_procedure(scenario.seam.speed)
    )
    return WeldStage(procedure, planned_duration=scenario.duration)
