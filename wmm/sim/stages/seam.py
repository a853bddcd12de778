"""The seam as the controller knows it: one sensing stage per seam sensor.

The plant welds the true seam (the scenario's ``seam``, a
:class:`~wmm.paths.DeviatedSeam` when it departs from its drawing); the controller
plans with the drawing (the scenario's ``drawing``) and knows the true seam only
through its sensor, every controller on the same protocol (it gets
``belief.reference``, and ``belief.errors`` where the sensor measures them):

- ``ideal``: the true seam's reference (today's default, no sensor);
- ``none``: the drawing's reference; the controller follows the drawing;
- ``rollers``: the thesis's two-roller sensor (3.2, :class:`~wmm.sensors.RollerSensor`)
  measures e1, e2 and e4 against the true seam's wall at the torch; the controller
  tracks the drawing's reference with those errors, so it steers onto the wall. The
  rollers do not measure height: e3 stays the drawing's. Over a gap in the wall a
  roller bridges it or drops into it (:func:`~wmm.sensors.rollers.roller_recess`),
  flagged in ``rollers_on_gap``; with both dropped the errors are held (coasting);
- ``laser``: a :class:`~wmm.sensors.LaserScanner` a lead ahead of the torch; its
  readings, mapped through the platform's odometry at their exposure, build the
  believed seam (:class:`~wmm.sensors.SeamTracker`), whose reference the controller
  tracks. When the scanner has been blind for longer than the tracker's
  ``lost_limit`` the run stops (a :class:`~wmm.exceptions.SimulationError` naming
  where the seam was last seen).

Every stage records the believed seam point (``seam_x``, ``seam_y``, ``seam_z``) and
the torch's error to the true seam in the plane normal to it at the torch's foot (the
true seam's point nearest the torch; ``seam_error_lateral`` along the seam's
horizontal normal, left positive; ``seam_error_vertical`` along U = T x N), and puts
their RMS and peak after the first 10 s in the summary.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping

import numpy as np

from wmm import law
from wmm.exceptions import ParameterError
from wmm.paths.deviation import DeviatedSeam
from wmm.paths.deviation_spec import parse_seam_deviation
from wmm.paths.displaced_point import ReferenceParts, reference_from_parts
from wmm.paths.reference import SeamReference
from wmm.paths.sampled import SampledSeam
from wmm.paths.seam import Seam
from wmm.sensors.laser_scanner import LaserScanner
from wmm.sensors.odometry import WheelOdometry
from wmm.sensors.rollers import BOTH_DROPPED, BRIDGING, ON_WALL, ONE_DROPPED, RollerSensor, roller_recess
from wmm.sensors.seam_tracker import DEFAULT_GATE, ScanPose, SeamTracker
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.scenario import Scenario
from wmm.sim.stages.stage import Stage
from wmm.sim.truth import Truth

SEAM_SENSORS = ("ideal", "laser", "none", "rollers")
#: The summary's errors are taken after this time [s] (the start's transient).
SETTLE_TIME = 10.0

_COLUMNS = (
    Column("seam_x", "m", "world x of the seam point the controller tracks (the believed seam)"),
    Column("seam_y", "m", "world y of the seam point the controller tracks"),
    Column("seam_z", "m", "world z of the seam point the controller tracks"),
    Column("seam_error_lateral", "m", "torch to true seam, along the seam's horizontal normal (left +)"),
    Column("seam_error_vertical", "m", "torch to true seam, along U = T x N (up on a level seam)"),
    Column("seam_coasting", "-", "1 when the believed seam is coasted (no reading around the reference)"),
    Column("seam_blind", "m", "seam the sensor has passed since it last saw the seam"),
)
_CLIPPED = Column("rollers_clipped", "-", "1 when a roller left its stroke")
_ON_GAP = Column(
    "rollers_on_gap", "-", "0 on the wall, 1 a roller bridges a gap, 2 one dropped into it, 3 both"
)
_ODOMETRY = (
    Column("odometry_error", "m", "distance of the odometry's platform centre from the true one"),
    Column("odometry_heading_error", "rad", "the odometry's heading minus the true one"),
)
_REJECTED = Column(
    "seam_rejected", "-", "laser readings the tracker rejected as outliers (a tack's bead) here"
)


class SeamStage(Stage):
    """The ``ideal`` seam sensor, and the base of the others: the true seam, recorded.

    Args:
        drawing: the seam as drawn (what the controller plans with).
    """

    name = "seam sensor"
    columns: tuple[Column, ...] = _COLUMNS
    kind = "ideal"

    def __init__(self, drawing: Seam) -> None:
        self.drawing = drawing
        self._row: tuple[float, ...] = (math.nan,) * len(_COLUMNS)
        self.coasting, self.blind = False, 0.0
        self._table: SampledSeam | None = None  # the true seam, sampled for the torch's foot
        self._foot = 0

    def sense(self, truth: Truth, belief: Belief) -> None:
        """Write the belief's reference (and errors) from the sensor; record the torch's error."""
        if truth.sample:
            self.measure(truth, belief)
        self.hold(belief)
        reference = belief.reference
        x, y, z = reference.position.tolist()
        lateral, vertical = self.torch_error(truth)
        self._row = (x, y, z, lateral, vertical, 1.0 if self.coasting else 0.0, self.blind)

    def torch_error(self, truth: Truth) -> tuple[float, float]:
        """The torch's offset from the true seam's point nearest it: (along N, along U) [m].

        The foot of the torch on the true seam (a projection on a table of it,
        :class:`~wmm.paths.sampled.SampledSeam`), not the reference the schedule reached:
        a torch welding the seam a little off its schedule (odometry, a held reading)
        is on the seam, and on a 150 mm arc 10 mm along the seam is 0.3 mm across it.
        """
        torch = truth.state.torch_xyz()
        table = self._table
        if table is None or table.seam is not truth.seam or truth.time == 0.0:
            table = self._table = self.foot_table(truth.seam)
            self._foot = table.crossing(torch, None, table.index_near(float(truth.reference.arc_length)))[1]
        u, self._foot = table.crossing(torch, None, self._foot)
        point, normal, up = table.interpolate(u, self._foot)
        dx, dy, dz = torch[0] - point[0], torch[1] - point[1], torch[2] - point[2]
        return dx * normal[0] + dy * normal[1] + dz * normal[2], dx * up[0] + dy * up[1] + dz * up[2]

    def foot_table(self, seam: Seam) -> SampledSeam:
        """A table of the true seam ``seam`` for the torch's foot, taken at a run's start: a new one."""
        return SampledSeam(seam)

    def measure(self, truth: Truth, belief: Belief) -> None:
        """Read the sensor at a control instant (the ideal sensor: nothing to read)."""

    def hold(self, belief: Belief) -> None:
        """Write the belief from the last reading (the ideal sensor: the truth, already there)."""

    def row(self) -> tuple[float, ...]:
        """This sample's believed seam point, normal-plane errors and flags."""
        return self._row

    def metadata(self) -> Mapping[str, object]:
        """The sensor's kind and settings, under ``seam_sensor``."""
        return {"seam_sensor": self.settings()}

    def settings(self) -> dict[str, object]:
        """The sensor's kind and the drawing it refers to."""
        return {"kind": self.kind, "drawing": repr(self.drawing)}

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """RMS and peak of the normal-plane error after :data:`SETTLE_TIME` [m]; coasting and blindness."""
        t = columns["t"]
        after = t >= SETTLE_TIME
        error = np.hypot(columns["seam_error_lateral"], columns["seam_error_vertical"])[after]
        lateral = np.abs(columns["seam_error_lateral"][after])
        finite = error[np.isfinite(error)]
        summary["seam_sensor"] = self.kind
        summary["seam_error_rms_after_10s"] = float(np.sqrt(np.mean(finite**2))) if finite.size else None
        summary["seam_error_peak_after_10s"] = float(finite.max()) if finite.size else None
        vertical = np.abs(columns["seam_error_vertical"][after])
        summary["seam_lateral_peak_after_10s"] = float(np.nanmax(lateral)) if lateral.size else None
        summary["seam_vertical_peak_after_10s"] = float(np.nanmax(vertical)) if vertical.size else None
        summary["seam_coasting_samples"] = int(np.count_nonzero(columns["seam_coasting"] > 0.5))
        summary["seam_blind_max"] = float(np.nanmax(columns["seam_blind"])) if t.size else 0.0


class DrawingStage(SeamStage):
    """``none``: no seam sensor; the controller follows the drawing."""

    kind = "none"

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Nothing to reset: the drawing is known."""
        self._reference = self.drawing.reference(0.0)

    def measure(self, truth: Truth, belief: Belief) -> None:
        """The drawing's reference at the instant."""
        self._reference = self.drawing.reference(truth.time)

    def hold(self, belief: Belief) -> None:
        """Track the drawing."""
        belief.reference = self._reference


class RollerStage(SeamStage):
    """``rollers``: the thesis's two-roller sensor against the true seam's wall (3.2).

    Args:
        drawing: the seam as drawn.
        sensor: the rollers (copied for the run); the thesis's defaults if None.
    """

    kind = "rollers"
    columns = (*_COLUMNS, _CLIPPED, _ON_GAP)

    def __init__(self, drawing: Seam, sensor: RollerSensor | None = None) -> None:
        super().__init__(drawing)
        self.template = sensor if sensor is not None else RollerSensor()
        self.sensor = copy.deepcopy(self.template)
        self.clipped, self.on_gap = False, ON_WALL

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Copy and reseed the sensor."""
        self.sensor = copy.deepcopy(self.template)
        self.sensor.reset()
        self.clipped, self.on_gap, self.coasting = False, ON_WALL, False
        self._reference = self.drawing.reference(0.0)
        self._errors: tuple[float, float, float] | None = None

    def measure(self, truth: Truth, belief: Belief) -> None:
        """The rollers read the true errors against the true seam at the torch."""
        x_c, y_c, c, s = truth.state.planar_pose()
        x_w, y_w, _ = truth.state.torch_xyz()
        true = truth.reference
        x_r, y_r, _ = true.position.tolist()
        dx, dy = x_r - x_w, y_r - y_w
        e4 = float(true.heading) - math.atan2(s, c)
        v_r = float(true.speed)
        curvature = float(true.turn_rate) / v_r if v_r > 0.0 else 0.0
        e1, e2 = c * dx + s * dy, c * dy - s * dx
        recess = (0.0, 0.0)
        seam = truth.seam
        if isinstance(seam, DeviatedSeam) and seam.gaps:  # where each roller meets the wall
            foot = float(seam.drawing_arc_length(float(true.arc_length))) - (
                e1 * math.cos(e4) + e2 * math.sin(e4)
            )
            a, diameter = 0.5 * self.sensor.baseline, self.sensor.diameter
            recess = (
                roller_recess(foot + a, seam.gaps, diameter),
                roller_recess(foot - a, seam.gaps, diameter),
            )
        reading = self.sensor.measure(e1, e2, e4, curvature=curvature, arc_length=float(true.arc_length),
                                      recess=recess)  # fmt: skip
        self.clipped, self.on_gap = reading.clipped, reading.on_gap
        self.coasting = reading.on_gap == BOTH_DROPPED
        self._reference = self.drawing.reference(truth.time)
        self._errors = (reading.e1, reading.e2, reading.e4)

    def hold(self, belief: Belief) -> None:
        """The drawing's reference, with the errors the rollers measured against the wall."""
        belief.reference = self._reference
        belief.errors = self._errors

    def row(self) -> tuple[float, ...]:
        """The base row, whether a roller left its stroke, and how the rollers meet a gap."""
        return (*self._row, 1.0 if self.clipped else 0.0, float(self.on_gap))

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The base summary, ``rollers_clipped_count`` (samples a roller left its stroke), gap samples."""
        super().summarize(columns, summary)
        summary["rollers_clipped_count"] = int(np.count_nonzero(columns["rollers_clipped"]))
        gap = columns["rollers_on_gap"]
        summary["rollers_bridging_samples"] = int(np.count_nonzero(gap == BRIDGING))
        summary["rollers_dropped_samples"] = int(np.count_nonzero(gap >= ONE_DROPPED))

    def settings(self) -> dict[str, object]:
        """The rollers' settings."""
        r = self.template
        figures = {
            "baseline": r.baseline,
            "stroke": r.stroke,
            "noise_std": r.noise_std,
            "diameter": r.diameter,
        }
        return {**super().settings(), **figures}


class LaserStage(SeamStage):
    """``laser``: a laser line scanner ahead of the torch and the believed seam built from it.

    The readings are mapped through the platform's odometry (:class:`~wmm.sensors.WheelOdometry`:
    dead reckoning from the wheel encoders, its error growing with the travel): the
    scanner's pose at an exposure is the believed platform pose carrying the torch
    where the arm holds it. The believed seam is thus in the odometry's frame, and so is
    the platform as it believes itself; the controller gets the believed reference
    placed in the world by the same offset (true pose times believed pose inverse),
    which gives it the believed seam *relative to itself*, all that dead reckoning
    knows: what the odometry drifted between a point's exposure and now (over the lead)
    shows, the drift before does not (:func:`~wmm.sensors.odometry.lead_error`).

    Args:
        drawing: the seam as drawn.
        scanner: the scanner (copied for the run); the defaults if None.
        window: the tracker's fit half-width [m].
        lost_limit: blind distance after which the seam is lost [m].
        gate: the tracker's outlier gate on the vertical residual [m]
            (:data:`~wmm.sensors.seam_tracker.DEFAULT_GATE`), None to take every reading.
        odometry: the platform's odometry (copied for the run); the default wheel
            odometry if None, :meth:`WheelOdometry.ideal` for the true pose.
    """

    kind = "laser"
    columns = (*_COLUMNS, _REJECTED, *_ODOMETRY)

    def __init__(self, drawing: Seam, scanner: LaserScanner | None = None, *, window: float | None = None,
                 lost_limit: float | None = None, gate: float | None = DEFAULT_GATE,
                 odometry: WheelOdometry | None = None) -> None:  # fmt: skip
        super().__init__(drawing)
        self.template = scanner if scanner is not None else LaserScanner()
        self.odometry_template = odometry if odometry is not None else WheelOdometry()
        self.odometry = copy.deepcopy(self.odometry_template)
        self._drift = (0.0, 0.0)
        options = {k: v for k, v in (("window", window), ("lost_limit", lost_limit)) if v is not None}
        self.tracker = SeamTracker(drawing, gate=gate, **options)
        self.scanner = copy.deepcopy(self.template)
        self.lost_at: float | None = None
        self.rejected = 0

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Copy and reseed the scanner, empty the tracker."""
        self.scanner = copy.deepcopy(self.template)
        self.scanner.reset()
        self.tracker.reset()
        self.lost_at = None
        self.rejected = 0
        x_c, y_c, c, s = truth.state.planar_pose()
        params = truth.state.robot.params
        self.odometry = copy.deepcopy(self.odometry_template)
        self.odometry.reset(
            (x_c, y_c, math.atan2(s, c)), radius=float(params["r"]), half_track=float(params["b"])
        )
        self._drift = (0.0, 0.0)
        self._reference: SeamReference = self.tracker.reference(0.0)

    def measure(self, truth: Truth, belief: Belief) -> None:
        """Scan, map the due readings into the world, and rebuild the believed reference."""
        state = truth.state
        x_c, y_c, c, s = state.planar_pose()
        phi = math.atan2(s, c)
        torch = state.torch_xyz()
        believed = self.odometry.update(x_c, y_c, phi)
        xb, yb, phib = believed
        cb, sb = math.cos(phib), math.sin(phib)
        dx, dy = torch[0] - x_c, torch[1] - y_c
        ahead, left = c * dx + s * dy, c * dy - s * dx  # the torch in the platform's frame
        lead = self.scanner.lead
        pose = ScanPose(
            (xb + cb * (ahead + lead) - sb * left, yb + sb * (ahead + lead) + cb * left, torch[2]), phib
        )
        self._drift = (math.hypot(xb - x_c, yb - y_c), law.wrap_angle(phib - phi))
        tracker = self.tracker
        hint = float(truth.reference.arc_length)  # which turn of a circle the torch is on
        scan = self.scanner.scan(truth.time, torch, phi, truth.seam, pose=pose, hint=hint)
        rejected = tracker.rejected
        for reading in scan:
            tracker.add(reading)
        self.rejected = tracker.rejected - rejected
        self.blind = tracker.blind
        if tracker.lost:
            self.lost_at = tracker.last_seen
            tracker.check()
        parts = rebase_parts(tracker.reference_parts(truth.time), believed, (x_c, y_c, phi))
        self._reference = reference_from_parts(parts)
        self.coasting = tracker.coasting

    def foot_table(self, seam: Seam) -> SampledSeam:
        """The scanner's table of the true seam (just scanned), or a new one if it has none of ``seam``.

        One table of the true seam for both: sampling a deviated seam is a tenth of the stage's time.
        """
        table = self.scanner.table
        return table if table is not None and table.seam is seam else SampledSeam(seam)

    def hold(self, belief: Belief) -> None:
        """Track the believed seam."""
        belief.reference = self._reference

    def row(self) -> tuple[float, ...]:
        """The base row, the readings the tracker's gate rejected at this sample, the odometry's drift."""
        return (*self._row, float(self.rejected), *self._drift)

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The base summary, where the seam was lost (drawing's arc length [m]), the rejected readings."""
        super().summarize(columns, summary)
        summary["seam_lost_at"] = self.lost_at
        summary["seam_rejected_readings"] = int(np.sum(columns["seam_rejected"]))

    def settings(self) -> dict[str, object]:
        """The scanner's, the tracker's and the odometry's settings."""
        t = self.tracker
        tracker = {"window": t.window, "lost_limit": t.lost_limit, "gate": t.gate, "gate_span": t.gate_span}
        odometry = self.odometry.settings()
        return {
            **super().settings(),
            "scanner": self.template.settings(),
            "tracker": tracker,
            "odometry": odometry,
        }


def rebase(
    reference: SeamReference, believed: tuple[float, float, float], true: tuple[float, float, float]
) -> SeamReference:
    """``reference``, in the odometry's frame, placed in the world as the platform sees it.

    The planar motion taking the ``believed`` platform pose (x, y, phi) onto the ``true``
    one: the reference keeps its place relative to the platform. The same reference when
    the two poses are equal. :func:`rebase_parts` on its fields.
    """
    if believed == true:
        return reference
    x, y, z = reference.position.tolist()
    vx, vy, vz = reference.velocity.tolist()
    ax, ay, az = reference.acceleration.tolist()
    parts = (reference.time, reference.arc_length, (x, y, z), (vx, vy, vz), (ax, ay, az),
             float(reference.heading), reference.speed, reference.turn_rate, reference.turn_acceleration,
             reference.vertical_rate)  # fmt: skip
    return reference_from_parts(rebase_parts(parts, believed, true))  # type: ignore[arg-type]


def rebase_parts(
    parts: ReferenceParts, believed: tuple[float, float, float], true: tuple[float, float, float]
) -> ReferenceParts:
    """:func:`rebase` of a reference's fields in plain floats (a ``ReferenceParts``)."""
    if believed == true:
        return parts
    time, arc_length, (px, py, pz), (vx, vy, vz), (ax, ay, az), heading, speed, turn, turn_rate, rise = parts
    turn_angle = true[2] - believed[2]
    c, s = math.cos(turn_angle), math.sin(turn_angle)
    px, py = px - believed[0], py - believed[1]
    position = (true[0] + c * px - s * py, true[1] + s * px + c * py, pz)
    velocity, acceleration = (c * vx - s * vy, s * vx + c * vy, vz), (c * ax - s * ay, s * ax + c * ay, az)
    heading += turn_angle
    return time, arc_length, position, velocity, acceleration, heading, speed, turn, turn_rate, rise


def seam_stage(kind: str, drawing: Seam, *, scanner: LaserScanner | None = None,
               rollers: RollerSensor | None = None) -> SeamStage:  # fmt: skip
    """The stage of seam sensor ``kind`` (one of :data:`SEAM_SENSORS`) over ``drawing``.

    Raises:
        ParameterError: an unknown kind.
    """
    if kind == "ideal":
        return SeamStage(drawing)
    if kind == "none":
        return DrawingStage(drawing)
    if kind == "rollers":
        return RollerStage(drawing, rollers)
    if kind == "laser":
        return LaserStage(drawing, scanner)
    raise ParameterError("seam_sensor", kind, "one of " + ", ".join(SEAM_SENSORS))


def seam_stages(
    scenario: Scenario, *, kind: str | None = None, rollers: RollerSensor | None = None
) -> tuple[SeamStage, ...]:
    """The seam stage of ``kind`` (the scenario's if None); none for an ideal sensor on a seam drawn exactly.

    (So that a run without deviations and sensors keeps its record's columns.) ``rollers``
    is the ``"rollers"`` sensor (the defaults if None; the emulated experiment's are its settings').
    """
    kind = scenario.seam_sensor if kind is None else kind
    if scenario.drawing is None and kind == "ideal":
        return ()
    return (seam_stage(kind, scenario.drawn_seam, scanner=scenario.laser_scanner, rollers=rollers),)


def with_seam_deviation(
    scenario: Scenario, horizontal: str | None = None, vertical: str | None = None
) -> Scenario:
    """``scenario`` on a seam that departs from its drawing by deviation specs (:func:`parse_seam_deviation`).

    The drawing is the scenario's seam; the true seam a :class:`~wmm.paths.DeviatedSeam`
    over the run's travel plus 1 m (for a drawing without end). Gaps and tacks of
    both specs apply.
    """
    drawing = scenario.drawn_seam
    parsed = [parse_seam_deviation(spec) if spec else None for spec in (horizontal, vertical)]
    extent = min(drawing.length, drawing.speed * scenario.duration + 1.0)
    gaps = tuple(gap for p in parsed if p is not None for gap in p.gaps)
    tacks = tuple(tack for p in parsed if p is not None for tack in p.tacks)
    seam = DeviatedSeam(
        drawing,
        horizontal=None if parsed[0] is None else parsed[0].profile,
        vertical=None if parsed[1] is None else parsed[1].profile,
        gaps=gaps,
        tacks=tacks,
        extent=extent,
    )
    return scenario.with_changes(seam=seam, drawing=drawing)
