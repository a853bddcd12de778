"""A laser line scanner looking ahead of the torch: :class:`LaserScanner`, seeded.

Most welding robots today find the seam with a laser triangulation line scanner
mounted on the torch, a *lead* ahead of the wire: a laser line is projected across the
joint and a camera finds the groove in its profile. The class modelled here is the
compact seam-tracking head of the Meta Vision, Servo-Robot or Scansonic kind, or a
profile scanner such as Micro-Epsilon's scanCONTROL used as one. Defaults, typical of
that class (check them against the datasheet of the unit you model; we had none at
hand and took them as a representative set, not one product's figures):

- lead 50 mm (the class mounts 30 to 80 mm ahead, clear of the arc's light and spatter);
- 100 profiles per second (the class runs from 50 Hz to a few kHz; the control rate
  bounds what a controller can use);
- 20 ms latency from exposure to the seam point at the controller (exposure, profile
  extraction, the fieldbus);
- 0.05 mm rms noise on the seam point across and along the depth (the class resolves
  its 1024 to 2048 points over a 25 mm line: 12 to 25 um per point, worse on shiny
  steel and near the arc);
- a 25 mm field of view across (the line's length) and 25 mm of depth range.

The model, per profile: the scan line is the horizontal segment across the platform's
heading x_m, through Q = W + lead x_m (W the torch tip); the groove is where the true
seam crosses the vertical plane through it. The reading is the groove's position in
the scanner's frame (lateral along y_m, vertical along z) plus noise, or nothing when
the groove is outside the field of view or depth range or in a :class:`~wmm.paths.Gap`;
on a :class:`~wmm.paths.TackWeld` the reading is the bead's crown, its height above
the groove. Profiles are taken at the calls (the control instants) once 1 / rate has
passed, and a reading is returned by the first call at least ``latency`` after its
exposure, with the pose the caller believed the scanner had at the exposure.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.paths.sampled import SampledSeam
from wmm.paths.seam import Seam

#: Defaults of the scanner class (see the module's docstring) [m, s, Hz].
DEFAULT_LEAD = 0.05
DEFAULT_RATE = 100.0
DEFAULT_LATENCY = 0.02
DEFAULT_NOISE = 0.05e-3
DEFAULT_FIELD_OF_VIEW = 0.025
DEFAULT_DEPTH_RANGE = 0.025

_SLACK = 1e-9  # [s], for times such as 3 * 0.01
_BLOCK = 256  # noise draws taken at a time


@dataclass(frozen=True, slots=True)
class LaserReading:
    """One profile's seam point, in the scanner's frame at its exposure.

    Attributes:
        time: exposure time [s].
        lateral: the groove's offset along y_m (left of the heading) from the line's centre [m].
        vertical: its height above the line's centre [m].
        seen: False when the profile found no groove (then lateral and vertical are nan).
        reason: why nothing was seen: ``""``, ``"gap"``, ``"field of view"`` or ``"depth range"``.
        pose: what the caller gave as the scanner's believed pose at the exposure.
    """

    time: float
    lateral: float
    vertical: float
    seen: bool
    reason: str
    pose: object


class LaserScanner:
    """A laser line seam scanner a ``lead`` ahead of the torch (see the module docstring).

    Args:
        lead: distance of the scan line ahead of the torch tip along the heading [m], > 0.
        rate: profiles per second [Hz], > 0.
        latency: delay from exposure to the reading [s], >= 0.
        noise: noise of the seam point, each axis [m rms], >= 0.
        field_of_view: length of the laser line across the heading [m], > 0.
        depth_range: depth the camera resolves about the line's centre [m], > 0.
        seed: seed of the noise (``numpy.random.default_rng``).
    """

    def __init__(
        self,
        *,
        lead: float = DEFAULT_LEAD,
        rate: float = DEFAULT_RATE,
        latency: float = DEFAULT_LATENCY,
        noise: float = DEFAULT_NOISE,
        field_of_view: float = DEFAULT_FIELD_OF_VIEW,
        depth_range: float = DEFAULT_DEPTH_RANGE,
        seed: int | None = 0,
    ) -> None:
        self.lead = check_positive("lead", lead)
        self.rate = check_positive("rate", rate)
        self.latency = check_nonnegative("latency", latency)
        self.noise = check_nonnegative("noise", noise)
        self.field_of_view = check_positive("field_of_view", field_of_view)
        self.depth_range = check_positive("depth_range", depth_range)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
            raise ParameterError("seed", seed, "an integer or None")
        self.seed = seed
        self.reset()

    def settings(self) -> dict[str, object]:
        """The scanner's settings, for a run's metadata (SI units)."""
        names = ("lead", "rate", "latency", "noise", "field_of_view", "depth_range", "seed")
        return {name: getattr(self, name) for name in names}

    def reset(self) -> None:
        """Forget pending readings and restart the noise and the profile clock."""
        self._rng = np.random.default_rng(self.seed)
        self._pending: deque[LaserReading] = deque()
        self._next = -math.inf
        self._guess = 0
        self._table: SampledSeam | None = None
        self._normals: list[float] = []  # the noise's next standard normal draws, last first

    @property
    def table(self) -> SampledSeam | None:
        """The table of the seam the scanner looks at (sampled as the scan goes), None before a scan."""
        return self._table

    def scan(
        self,
        time: float,
        torch: Sequence[float] | np.ndarray,
        heading: float,
        seam: Seam,
        *,
        pose: object = None,
        hint: float | None = None,
    ) -> list[LaserReading]:
        """Expose a profile if one is due, and return the readings whose latency has passed.

        Args:
            time: now [s], not decreasing from call to call.
            torch: the torch tip's true position W (3 floats or (3,)) [m], world frame.
            heading: the platform's true heading phi [rad].
            seam: the true seam.
            pose: the scanner's pose as the caller believes it now, returned with the reading.
            hint: an arc length [m] near the torch, to start the first search on a seam
                that passes the same place more than once (a circle); the closest point
                of the whole seam if None.

        Returns:
            The readings due, oldest first (none, one, or more after a pause).
        """
        if time >= self._next - _SLACK:
            self._pending.append(self._expose(time, torch, heading, seam, pose, hint))
            self._next = max(self._next + 1.0 / self.rate, time + 0.5 / self.rate)
        due = []
        while self._pending and self._pending[0].time + self.latency <= time + _SLACK:
            due.append(self._pending.popleft())
        return due

    def _expose(
        self,
        time: float,
        torch: Sequence[float] | np.ndarray,
        heading: float,
        seam: Seam,
        pose: object,
        hint: float | None,
    ) -> LaserReading:
        c, s = math.cos(heading), math.sin(heading)
        x, y, z = torch
        centre = (float(x) + self.lead * c, float(y) + self.lead * s, float(z))
        table = self._table
        if table is None or table.seam is not seam:
            table = self._table = SampledSeam(seam)
            start = seam.project(centre) if hint is None else hint + self.lead
            self._guess = table.crossing(centre, None, table.index_near(start))[1]
        parameter, self._guess = table.crossing(centre, (c, s, 0.0), self._guess)
        point = table.position_at(parameter, self._guess)
        visible, tack = table.features(parameter, self._guess)
        dx, dy = point[0] - centre[0], point[1] - centre[1]
        lateral, vertical = -s * dx + c * dy, point[2] - centre[2] + tack
        reason = ""
        if not visible:
            reason = "gap"
        elif abs(lateral) > 0.5 * self.field_of_view:
            reason = "field of view"
        elif abs(vertical) > 0.5 * self.depth_range:
            reason = "depth range"
        if reason:
            return LaserReading(time, math.nan, math.nan, False, reason, pose)
        if self.noise > 0.0:
            lateral += self.noise * self._normal()
            vertical += self.noise * self._normal()
        return LaserReading(time, lateral, vertical, True, "", pose)

    def _normal(self) -> float:
        """The generator's next standard normal draw (drawn by blocks: the same sequence, faster)."""
        if not self._normals:
            self._normals = self._rng.standard_normal(_BLOCK).tolist()[::-1]
        return self._normals.pop()
