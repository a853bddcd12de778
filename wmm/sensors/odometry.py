"""Dead reckoning of the platform from its wheel encoders: :class:`WheelOdometry`, seeded.

A platform knows where it is between two looks at the seam only by integrating its
wheels' rotations (2.1): each wheel's travel is its encoder count times its nominal
radius, the heading turns by the travels' difference over the nominal track, and the
centre moves along the arc between. The encoders are the prototype's (3.2): 500
pulses per motor turn (HEDS-5500 class, :mod:`wmm.actuators.encoder`) behind the 1:30
wheel gearbox, 15 000 counts a wheel turn. The count is whole, so the travel is
quantised (10 um on the 25 mm wheel) but the quantisation does not accumulate.

The error grows with the travel, in the two classes of Borenstein and Feng's UMBmark
error model for differential-drive odometry (systematic and non-systematic):

- **systematic**: each wheel's effective radius differs from the nominal one the DSP
  uses (tread wear, load, tolerance), a scale error ``epsilon_i`` of its travel, and
  the effective track (the contact patches' spacing) from the nominal, ``epsilon_b``.
  Their difference ``epsilon_right - epsilon_left`` makes the believed heading drift
  by ``(epsilon_right - epsilon_left) / (2 b)`` rad per metre travelled; ``epsilon_b``
  makes every turn ``epsilon_b`` too short. Drawn once per run from the seed:
  ``epsilon_i`` of 0.1 % rms, ``epsilon_b`` of 0.5 % rms (assumed: the order of an
  uncalibrated platform's wheel-diameter ratio and track errors that UMBmark reports
  before calibration; rubber or polyurethane treads on a steel deck);
- **non-systematic**: slip and the floor's roughness, a random error of each wheel's
  travel of variance ``slip`` times the distance it rolled (assumed 1e-6 m^2/m: 1 mm
  rms over a metre, slow travel on a clean steel floor).

Over the distance D between a seam point's exposure and the torch's arrival there
(the laser's lead), the heading drifts by delta = (epsilon_right - epsilon_left) D / (2 b),
so the believed seam under the torch is off across the seam by about
delta (x_t + D / 2), x_t the torch ahead of the platform's centre (0.44 m on the
thesis's robot: 0.16 mm for the default draws' rms difference, 0.14 %); this is what
the laser's believed seam inherits from the odometry, however far the platform has
gone (:func:`lead_error`). The absolute error (centimetres of drift over a few
metres) does not enter.
"""

from __future__ import annotations

import math

import numpy as np

from wmm import law
from wmm.actuators.encoder import DEFAULT_PULSES
from wmm.actuators.motor import WHEEL_GEAR_RATIO
from wmm.exceptions import ParameterError, check_finite, check_nonnegative, check_positive

#: Encoder counts per wheel turn: 500 pulses per motor turn behind the 1:30 gearbox.
DEFAULT_COUNTS = int(DEFAULT_PULSES * WHEEL_GEAR_RATIO)
#: Each wheel's effective-radius (travel scale) error [-, rms over runs] (assumed, see the module).
DEFAULT_SCALE_STD = 1e-3
#: The effective track's error [-, rms over runs] (assumed).
DEFAULT_TRACK_STD = 5e-3
#: Variance of each wheel's travel per metre it rolls [m^2/m] (assumed: 1 mm rms over 1 m).
DEFAULT_SLIP = 1e-6
_BLOCK = 256  # slip draws taken at a time


class WheelOdometry:
    """The platform's pose by dead reckoning from its wheel encoders (see the module docstring).

    Args:
        counts_per_revolution: encoder counts per wheel turn, or None for an exact count.
        scale_std: rms of each wheel's travel scale error, drawn per run [-], >= 0.
        track_std: rms of the track's error, drawn per run [-], >= 0.
        slip: variance of each wheel's travel per metre rolled [m^2/m], >= 0.
        scale_errors: the wheels' (left, right) scale errors [-] instead of drawing them.
        track_error: the track's error [-] instead of drawing it.
        seed: seed of the draws (``numpy.random.default_rng``).
    """

    def __init__(
        self,
        *,
        counts_per_revolution: int | None = DEFAULT_COUNTS,
        scale_std: float = DEFAULT_SCALE_STD,
        track_std: float = DEFAULT_TRACK_STD,
        slip: float = DEFAULT_SLIP,
        scale_errors: tuple[float, float] | None = None,
        track_error: float | None = None,
        seed: int | None = 0,
    ) -> None:
        counts = counts_per_revolution
        if counts is not None and (isinstance(counts, bool) or not isinstance(counts, int) or counts < 1):
            raise ParameterError("counts_per_revolution", counts, "None or a whole number >= 1")
        self.counts_per_revolution = counts
        self.scale_std = check_nonnegative("scale_std", scale_std)
        self.track_std = check_nonnegative("track_std", track_std)
        self.slip = check_nonnegative("slip", slip)
        if scale_errors is not None:
            if len(scale_errors) != 2:
                raise ParameterError("scale_errors", scale_errors, "a pair (left, right) of scale errors")
            scale_errors = (
                check_finite("scale_errors", scale_errors[0]),
                check_finite("scale_errors", scale_errors[1]),
            )
        self.scale_errors = scale_errors
        self.track_error = None if track_error is None else check_finite("track_error", track_error)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
            raise ParameterError("seed", seed, "an integer or None")
        self.seed = seed
        self.reset((0.0, 0.0, 0.0), radius=1.0, half_track=1.0)

    @classmethod
    def ideal(cls) -> WheelOdometry:
        """Exact odometry: the believed pose is the true one."""
        return cls(counts_per_revolution=None, scale_std=0.0, track_std=0.0, slip=0.0)

    @property
    def exact(self) -> bool:
        """True when the odometry adds no error."""
        no_draw = self.scale_errors in (None, (0.0, 0.0)) and self.track_error in (None, 0.0)
        return self.counts_per_revolution is None and no_draw and self.scale_std == 0.0 and (
            self.track_std == 0.0 and self.slip == 0.0
        )  # fmt: skip

    def settings(self) -> dict[str, object]:
        """The settings and this run's drawn errors, for a run's metadata."""
        names = ("counts_per_revolution", "scale_std", "track_std", "slip", "seed")
        return {**{name: getattr(self, name) for name in names}, "scale": self.scale, "track": self.track}

    def reset(self, pose: tuple[float, float, float], *, radius: float, half_track: float) -> None:
        """Start at the true ``pose`` (x [m], y [m], phi [rad]) on wheels of ``radius``, ``half_track`` [m].

        Draws the run's systematic errors from the seed.
        """
        self.radius = check_positive("radius", radius)
        self.half_track = check_positive("half_track", half_track)
        self._rng = np.random.default_rng(self.seed)
        drawn = self.scale_std * self._rng.standard_normal(2)
        scale = self.scale_errors if self.scale_errors is not None else (float(drawn[0]), float(drawn[1]))
        track = (
            self.track_error
            if self.track_error is not None
            else self.track_std * float(self._rng.standard_normal())
        )
        self.scale, self.track = scale, track
        self._true = (float(pose[0]), float(pose[1]), float(pose[2]))
        self.pose = self._true
        self._angles = (0.0, 0.0)  # the wheels' rotations since the start [rad]
        self._counted = (0.0, 0.0)  # their travel as counted [m]
        # read once a run (the settings take effect here): the per-period update's constants
        self._exact = self.exact
        counts = self.counts_per_revolution
        self._count_step = None if counts is None else 2.0 * math.pi / counts  # [rad] a count
        self._track = 2.0 * self.half_track * (1.0 + self.track)  # the effective track [m]
        self._normals: list[float] = []  # the slip's next standard normal draws, last first

    def update(self, x: float, y: float, phi: float) -> tuple[float, float, float]:
        """Advance by the true motion since the last call to the true pose (x, y, phi); the believed pose.

        Args:
            x: the platform centre's true x [m].
            y: its true y [m].
            phi: its true heading [rad] (any branch).

        Returns:
            The believed (x [m], y [m], phi [rad]).
        """
        x0, y0, phi0 = self._true
        turn = law.wrap_angle(phi - phi0)
        phi = phi0 + turn
        self._true = (x, y, phi)
        if self._exact:
            self.pose = self._true
            return self.pose
        c, s = math.cos(phi0), math.sin(phi0)
        dx, dy = x - x0, y - y0
        chord = math.copysign(math.hypot(dx, dy), c * dx + s * dy)
        half = 0.5 * turn
        arc = chord * (half / math.sin(half) if abs(half) > 1e-9 else 1.0)  # the wheels roll the arc
        b, r = self.half_track, self.radius
        turned = b * turn
        left, right = arc - turned, arc + turned  # the wheels' travels [m]
        if self.slip > 0.0:
            if left != 0.0:
                left += math.sqrt(self.slip * abs(left)) * self._normal()
            if right != 0.0:
                right += math.sqrt(self.slip * abs(right)) * self._normal()
        angles = (
            self._angles[0] + (1.0 + self.scale[0]) * left / r,
            self._angles[1] + (1.0 + self.scale[1]) * right / r,
        )
        self._angles = angles
        step = self._count_step
        if step is None:
            counted = (angles[0] * r, angles[1] * r)
        else:  # whole counts
            counted = (math.floor(angles[0] / step) * step * r, math.floor(angles[1] / step) * step * r)
        left, right = counted[0] - self._counted[0], counted[1] - self._counted[1]
        self._counted = counted
        xb, yb, phib = self.pose
        ds, dphi = 0.5 * (left + right), (right - left) / self._track
        mx, my, _ = law.unicycle_chord(ds, dphi, 1.0, math.cos(phib), math.sin(phib))
        self.pose = (xb + mx, yb + my, phib + dphi)
        return self.pose

    def _normal(self) -> float:
        """The generator's next standard normal draw (drawn by blocks: the same sequence, faster)."""
        if not self._normals:
            self._normals = self._rng.standard_normal(_BLOCK).tolist()[::-1]
        return self._normals.pop()


def lead_error(
    scale_difference: float, lead: float, torch_ahead: float, half_track: float, *, ahead: float = 0.0
) -> float:
    """The believed seam's error across the seam near the torch from the odometry's heading drift [m].

    A seam point ``ahead`` of the torch was exposed when the platform was D' = lead - ahead
    behind; the odometry has since turned by delta = scale_difference D' / (2 b) too much,
    which puts the point off across the seam, relative to the platform, by
    delta (x_t + ahead + D' / 2) (the turn about the platform's centre, and the path it
    believes it curved along). Straight travel along the seam; first order in delta.

    Args:
        scale_difference: epsilon_right - epsilon_left, the wheels' travel scale errors' difference [-].
        lead: D, the scan line's lead ahead of the torch [m].
        torch_ahead: x_t, the torch tip ahead of the platform's centre along its heading [m].
        half_track: b [m].
        ahead: where along the seam, from the torch [m] (negative: behind it).

    Returns:
        The error [m], positive when the believed seam lies right of the true one (the
        believed heading turned left: epsilon_right > epsilon_left).
    """
    travel = lead - ahead
    delta = scale_difference * travel / (2.0 * half_track)
    return delta * (torch_ahead + ahead + 0.5 * travel)
