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
  rollers do not measure height: e3 stays the drawing's;
- ``laser``: a :class:`~wmm.sensors.LaserScanner` a lead ahead of the torch; its
  readings, mapped through the platform's odometry at their exposure, build the
  believed seam (:class:`~wmm.sensors.SeamTracker`), whose reference the controller
  tracks. When the scanner has been blind for longer than the tracker's
  ``lost_limit`` the run stops (a :class:`~wmm.exceptions.SimulationError` naming
  where the seam was last seen).

Every stage records the believed seam point (``seam_x``, ``seam_y``, ``seam_z``) and
the torch's error to the true seam in the plane normal to it (``seam_error_lateral``
along the true seam's horizontal normal, left positive; ``seam_error_vertical`` along
U = T x N), and puts their RMS and peak after the first 10 s in the summary.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping

import numpy as np

from wmm.exceptions import ParameterError
from wmm.paths.deviation import DeviatedSeam
from wmm.paths.deviation_spec import parse_seam_deviation
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam
from wmm.sensors.laser_scanner import LaserScanner
from wmm.sensors.rollers import RollerSensor
from wmm.sensors.seam_tracker import ScanPose, SeamTracker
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


class SeamStage(Stage):
    """The ``ideal`` seam sensor, and the base of the others: the true seam, recorded.

    Args:
        drawing: the seam as drawn (what the controller plans with).
    """

    name = "seam sensor"
    columns = _COLUMNS
    kind = "ideal"

    def __init__(self, drawing: Seam) -> None:
        self.drawing = drawing
        self._row: tuple[float, ...] = (math.nan,) * len(_COLUMNS)
        self.coasting, self.blind = False, 0.0

    def sense(self, truth: Truth, belief: Belief) -> None:
        """Write the belief's reference (and errors) from the sensor; record the torch's error."""
        if truth.sample:
            self.measure(truth, belief)
        self.hold(belief)
        reference = belief.reference
        x, y, z = reference.position.tolist()
        lateral, vertical = normal_plane_error(truth.state.torch_xyz(), truth.reference)
        self._row = (x, y, z, lateral, vertical, 1.0 if self.coasting else 0.0, self.blind)

    def measure(self, truth: Truth, belief: Belief) -> None:
        """Read the sensor at a control instant (the ideal sensor: nothing to read)."""

    def hold(self, belief: Belief) -> None:
        """Write the belief from the last reading (the ideal sensor: the truth, already there)."""

    def row(self) -> tuple[float, ...]:
        """This sample's believed seam point, normal-plane errors and flags."""
        return self._row

    def metadata(self) -> Mapping[str, object]:
        """The sensor's kind and settings."""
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

    def __init__(self, drawing: Seam, sensor: RollerSensor | None = None) -> None:
        super().__init__(drawing)
        self.template = sensor if sensor is not None else RollerSensor()
        self.sensor = copy.deepcopy(self.template)
        self.clipped = 0

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Copy and reseed the sensor."""
        self.sensor = copy.deepcopy(self.template)
        self.sensor.reset()
        self.clipped = 0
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
        reading = self.sensor.measure(c * dx + s * dy, c * dy - s * dx, e4, curvature=curvature,
                                      arc_length=float(true.arc_length))  # fmt: skip
        self.clipped += int(reading.clipped)
        self._reference = self.drawing.reference(truth.time)
        self._errors = (reading.e1, reading.e2, reading.e4)

    def hold(self, belief: Belief) -> None:
        """The drawing's reference, with the errors the rollers measured against the wall."""
        belief.reference = self._reference
        belief.errors = self._errors

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The base summary, and how often a roller left its stroke."""
        super().summarize(columns, summary)
        summary["seam_rollers_clipped"] = self.clipped

    def metadata(self) -> Mapping[str, object]:
        """The rollers' settings."""
        r = self.template
        return {**super().metadata(), "baseline": r.baseline, "stroke": r.stroke, "noise_std": r.noise_std}


class LaserStage(SeamStage):
    """``laser``: a laser line scanner ahead of the torch and the believed seam built from it.

    The readings are mapped through the platform's odometry: the true pose's increments
    (ideal wheel odometry; the platform is the plant's, so odometry is exact here).

    Args:
        drawing: the seam as drawn.
        scanner: the scanner (copied for the run); the defaults if None.
        window: the tracker's fit half-width [m].
        lost_limit: blind distance after which the seam is lost [m].
    """

    kind = "laser"

    def __init__(self, drawing: Seam, scanner: LaserScanner | None = None, *, window: float | None = None,
                 lost_limit: float | None = None) -> None:  # fmt: skip
        super().__init__(drawing)
        self.template = scanner if scanner is not None else LaserScanner()
        options = {k: v for k, v in (("window", window), ("lost_limit", lost_limit)) if v is not None}
        self.tracker = SeamTracker(drawing, **options)
        self.scanner = copy.deepcopy(self.template)
        self.lost_at: float | None = None

    def reset(self, truth: Truth, belief: Belief) -> None:
        """Copy and reseed the scanner, empty the tracker."""
        self.scanner = copy.deepcopy(self.template)
        self.scanner.reset()
        self.tracker.reset()
        self.lost_at = None
        self._reference: SeamReference = self.tracker.reference(0.0)

    def measure(self, truth: Truth, belief: Belief) -> None:
        """Scan, map the due readings into the world, and rebuild the believed reference."""
        state = truth.state
        _, _, c, s = state.planar_pose()
        torch = state.torch_xyz()
        lead = self.scanner.lead
        pose = ScanPose((torch[0] + lead * c, torch[1] + lead * s, torch[2]), math.atan2(s, c))
        tracker = self.tracker
        hint = float(truth.reference.arc_length)  # which turn of a circle the torch is on
        scan = self.scanner.scan(truth.time, torch, pose.heading, truth.seam, pose=pose, hint=hint)
        for reading in scan:
            tracker.add(reading)
        self.blind = tracker.blind
        if tracker.lost:
            self.lost_at = tracker.last_seen
            tracker.check()
        self._reference = tracker.reference(truth.time)
        self.coasting = tracker.coasting

    def hold(self, belief: Belief) -> None:
        """Track the believed seam."""
        belief.reference = self._reference

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:
        """The base summary, and where the seam was lost (the drawing's arc length [m]), if it was."""
        super().summarize(columns, summary)
        summary["seam_lost_at"] = self.lost_at

    def metadata(self) -> Mapping[str, object]:
        """The scanner's and the tracker's settings."""
        tracker = {"window": self.tracker.window, "lost_limit": self.tracker.lost_limit}
        return {**super().metadata(), "scanner": self.template.settings(), "tracker": tracker}


def normal_plane_error(torch: tuple[float, float, float], reference: SeamReference) -> tuple[float, float]:
    """The torch's offset from the true seam in the plane normal to it: (along N, along U) [m].

    The offset from the reference point with its component along the seam's tangent
    removed; N is the horizontal normal (left of the travel), U = T x N. Exact to the
    along-seam offset squared times the curvature over 2.
    """
    vx, vy, vz = reference.velocity.tolist()
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    tx, ty, tz = vx / speed, vy / speed, vz / speed
    px, py, pz = reference.position.tolist()
    dx, dy, dz = torch[0] - px, torch[1] - py, torch[2] - pz
    along = dx * tx + dy * ty + dz * tz
    dx, dy, dz = dx - along * tx, dy - along * ty, dz - along * tz
    h = math.hypot(tx, ty)
    nx, ny = -ty / h, tx / h
    ux, uy, uz = -tz * ny, tz * nx, tx * ny - ty * nx  # T x N with N = (nx, ny, 0)
    return dx * nx + dy * ny, dx * ux + dy * uy + dz * uz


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


def seam_stages(scenario: Scenario) -> tuple[SeamStage, ...]:
    """The scenario's seam sensing stage; none for an ideal sensor on a seam drawn exactly.

    (So that a run without deviations and sensors keeps its record's columns.)
    """
    if scenario.drawing is None and scenario.seam_sensor == "ideal":
        return ()
    return (seam_stage(scenario.seam_sensor, scenario.drawn_seam, scanner=scenario.laser_scanner),)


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
