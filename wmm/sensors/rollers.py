"""The two-roller sensor of section 3.2: e1, e2 and e4 measured against the seam's wall.

The thesis shows the sensor only as a photograph and a sketch (Fig. 3-3): two small
rollers at O1 and O2, a distance O1O2 apart chosen for the seam's radius, pressed
against the wall, read through potentiometers. The geometry wmm models (ours):

- A carriage rides with the torch tip W, aligned with the platform's heading x_m.
  It carries two spring-loaded **linear potentiometers** across the heading, at
  ``a1 = +d/2`` (ahead of W) and ``a2 = -d/2`` (behind), d the baseline O1O2. Each
  pushes a roller towards the wall (on the torch's side) and reads the distance
  rho_i from the line through W along x_m to the wall (0 when W is on the seam).
- The front roller turns a continuous-rotation potentiometer: the DSP unwraps it
  into the distance sigma rolled along the wall, referred to the torch's foot point
  (its start calibrated to the reference's), so ``A = s_r(t) - sigma`` is how far the
  reference point R is ahead of the torch along the seam.

With delta the offset of W from the seam along the seam's left normal and
``e4 = phi_r - phi``, a wall on the right that curves with the seam's signed
curvature kappa (positive turning left; locally a circle, to second order in a)
gives the readings::

    rho_i = (delta - a_i sin e4) / cos e4 - kappa a_i^2 / 2          (wall on the right)

(the signs of rho flip for a wall on the left). The DSP inverts them with the
reference's curvature (the sagitta ``kappa d^2 / 8`` is why O1O2 must suit the
radius: 2 mm at d = 50 mm on the thesis's 150 mm arc)::

    u_i = rho_i + kappa a_i^2 / 2,   tan e4 = (u2 - u1) / d,   delta = cos e4 (u1 + u2) / 2

and rotates (A, delta) from the seam's frame into the moving frame (2.16)::

    e1 = A cos e4 + delta sin e4,    e2 = A sin e4 - delta cos e4.

The forward model is ``A = e1 cos e4 + e2 sin e4``, ``delta = e1 sin e4 - e2 cos e4``,
so without noise and quantisation the sensor returns the true errors to round-off.
Errors: each linear potentiometer has noise (the rough steel wall and the circuit,
4.2), a stroke and the DSP's 10-bit ADC; the odometer a resolution and noise (slip).

**A gap in the wall** (a :class:`~wmm.paths.Gap`: the wall missing over a length g)
is what a roller of diameter D (assumed 20 mm, the odometer roller's) physically
meets (:func:`roller_recess`): with its centre over the gap, at c from the nearer
edge, it rests on that edge and sinks into the gap by ``D/2 - sqrt((D/2)^2 - c^2)``
(both edges hold it up when g < D: it *bridges* the gap, sinking at most
``D/2 - sqrt(D^2 - g^2)/2``, 1.3 mm for a 10 mm gap, read as a real error); once c
reaches D/2 (g > D) nothing holds it and its spring *drops* it to its stroke's end.
The DSP leaves a roller over a gap out (sinking or dropped) and measures with the
other roller alone, with e4 held from the last reading of both (delta = u_i cos e4 +
a_i sin e4); with both off the wall it holds the last errors. Its recognising the
roller over a gap is modelled as exact (the stage knows the gaps); a real DSP would
have to tell it from the reading's jump, which this model does not attempt. A
dropped front roller turns no more: the DSP bridges its odometer with the wheels'
encoders over the drop (g - D, tens of millimetres, over which their error is
micrometres), so the rolled distance is modelled as continuing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.paths.features import Gap
from wmm.sensors.potentiometer import DSP_ADC_BITS, Potentiometer, check_bits

#: Assumed baseline O1O2 [m]: a sagitta of 2 mm on the 150 mm arc, corrected by curvature.
DEFAULT_BASELINE = 0.05
#: Assumed stroke of each linear potentiometer [m] (+-50 mm: the transients of ch. 4).
DEFAULT_STROKE = 0.1
#: Assumed noise of each roller reading [m rms]: wall roughness and electrical noise.
DEFAULT_ROLLER_NOISE = 0.1e-3
#: Odometer: a 20 mm roller on a 10-bit continuous-rotation potentiometer [m].
DEFAULT_ODOMETER_RESOLUTION = math.pi * 0.02 / (2**DSP_ADC_BITS - 1)
#: Odometer noise (slip of the roller on the wall) [m rms].
DEFAULT_ODOMETER_NOISE = 0.05e-3
#: Assumed diameter of each roller [m]: the 20 mm odometer roller's.
DEFAULT_ROLLER_DIAMETER = 0.02
#: :attr:`RollerReading.on_gap`'s values: on the wall, bridging a gap, one roller dropped, both dropped.
ON_WALL, BRIDGING, ONE_DROPPED, BOTH_DROPPED = 0, 1, 2, 3


@dataclass(frozen=True, slots=True)
class RollerReading:
    """One reading of the roller sensor and the errors the DSP derives from it.

    Attributes:
        rho_front: front roller's reading rho_1 [m].
        rho_rear: rear roller's reading rho_2 [m].
        rolled: the odometer's torch arc length along the seam sigma [m].
        e1: measured error along the heading [m] (2.16).
        e2: measured error to the left of the heading [m] (2.16).
        e4: measured heading error [rad] (2.16).
        clipped: True when a roller left its potentiometer's stroke.
        on_gap: :data:`ON_WALL`; :data:`BRIDGING` (a roller over a gap, sinking into it
            on an edge: left out); :data:`ONE_DROPPED` (a roller dropped into a gap
            longer than it: left out); :data:`BOTH_DROPPED` (both over gaps: the last
            errors held).
    """

    rho_front: float
    rho_rear: float
    rolled: float
    e1: float
    e2: float
    e4: float
    clipped: bool
    on_gap: int = ON_WALL


class RollerSensor:
    """The two-roller potentiometer sensor (3.2, Fig. 3-3), seeded.

    Args:
        baseline: d = O1O2, the rollers' spacing along the heading [m], > 0.
        stroke: travel of each linear potentiometer, centred on 0 [m], > 0.
        bits: the ADC's resolution [bits], or None.
        noise_std: noise of each roller reading [m rms].
        odometer_resolution: step of the rolled distance [m], 0 for none.
        odometer_noise: noise of the rolled distance [m rms].
        side: the wall's side of the path, ``"right"`` (the thesis's torch side) or ``"left"``.
        seed: seed of the noise; the two rollers and the odometer draw from seed, seed + 1, seed + 2.
        diameter: each roller's diameter D [m], > 0 (how it meets a gap in the wall).
    """

    def __init__(
        self,
        baseline: float = DEFAULT_BASELINE,
        *,
        stroke: float = DEFAULT_STROKE,
        bits: int | None = DSP_ADC_BITS,
        noise_std: float = DEFAULT_ROLLER_NOISE,
        odometer_resolution: float = DEFAULT_ODOMETER_RESOLUTION,
        odometer_noise: float = DEFAULT_ODOMETER_NOISE,
        side: Literal["right", "left"] = "right",
        seed: int | None = 0,
        diameter: float = DEFAULT_ROLLER_DIAMETER,
    ) -> None:
        self.baseline = check_positive("baseline", baseline)
        self.diameter = check_positive("diameter", diameter)
        self.stroke = check_positive("stroke", stroke)
        self.bits = check_bits(bits)
        self.noise_std = check_nonnegative("noise_std", noise_std)
        self.odometer_resolution = check_nonnegative("odometer_resolution", odometer_resolution)
        self.odometer_noise = check_nonnegative("odometer_noise", odometer_noise)
        if side not in ("right", "left"):
            raise ParameterError("side", side, "'right' or 'left'")
        self.side = side
        self._sign = 1.0 if side == "right" else -1.0
        span = (-0.5 * self.stroke, 0.5 * self.stroke)
        seeds = (None, None, None) if seed is None else (seed, seed + 1, seed + 2)
        self._front = Potentiometer(span, self.bits, self.noise_std, seeds[0])
        self._rear = Potentiometer(span, self.bits, self.noise_std, seeds[1])
        self._seed = seeds[2]
        self.reset()

    @classmethod
    def ideal(
        cls, baseline: float = DEFAULT_BASELINE, side: Literal["right", "left"] = "right"
    ) -> RollerSensor:
        """A sensor without noise or quantisation, and a stroke no error leaves."""
        return cls(baseline, stroke=1e3, bits=None, noise_std=0.0, odometer_resolution=0.0,
                   odometer_noise=0.0, side=side)  # fmt: skip

    def reset(self) -> None:
        """Restart the noise from the seeds."""
        self._front.reset()
        self._rear.reset()
        self._rng = np.random.default_rng(self._seed)
        self._last: tuple[float, float, float] | None = None  # the last errors from both rollers

    def readings(self, e1: float, e2: float, e4: float, curvature: float = 0.0) -> tuple[float, float]:
        """The true roller distances (rho_1, rho_2) [m] for the errors (2.16) and the curvature [1/m]."""
        sin4, cos4 = math.sin(e4), math.cos(e4)
        delta = e1 * sin4 - e2 * cos4
        a = 0.5 * self.baseline
        sagitta = 0.5 * curvature * a * a
        front = self._sign * ((delta - a * sin4) / cos4 - sagitta)
        rear = self._sign * ((delta + a * sin4) / cos4 - sagitta)
        return front, rear

    def errors(
        self, rho_front: float, rho_rear: float, ahead: float, curvature: float = 0.0
    ) -> tuple[float, float, float]:
        """The DSP's inversion: (e1, e2, e4) from the two readings and the distance ``ahead`` = A [m]."""
        a = 0.5 * self.baseline
        sagitta = 0.5 * curvature * a * a
        u1, u2 = self._sign * rho_front + sagitta, self._sign * rho_rear + sagitta
        e4 = math.atan2(u2 - u1, self.baseline)
        sin4, cos4 = math.sin(e4), math.cos(e4)
        delta = cos4 * 0.5 * (u1 + u2)
        return ahead * cos4 + delta * sin4, ahead * sin4 - delta * cos4, e4

    def errors_one(
        self, rho: float, front: bool, e4: float, ahead: float, curvature: float = 0.0
    ) -> tuple[float, float, float]:
        """The DSP's inversion with one roller (the other off the wall): (e1, e2, e4), ``e4`` held."""
        a = 0.5 * self.baseline * (1.0 if front else -1.0)
        u = self._sign * rho + 0.5 * curvature * a * a
        sin4, cos4 = math.sin(e4), math.cos(e4)
        delta = u * cos4 + a * sin4
        return ahead * cos4 + delta * sin4, ahead * sin4 - delta * cos4, e4

    def measure(
        self,
        e1: float,
        e2: float,
        e4: float,
        *,
        curvature: float = 0.0,
        arc_length: float = 0.0,
        recess: tuple[float, float] = (0.0, 0.0),
    ) -> RollerReading:
        """Read the sensor with the torch at the true errors (2.16) from the reference point.

        Args:
            e1: true error along the heading [m].
            e2: true error to the left of the heading [m].
            e4: true heading error [rad], |e4| < pi/2 (the rollers face the wall).
            curvature: the seam's signed curvature at the reference, w_r / v_r [1/m].
            arc_length: the reference's arc length s_r [m] (the odometer's reference).
            recess: how far the (front, rear) roller sinks behind the wall's line into a
                gap [m] (:func:`roller_recess`), ``math.inf`` when it dropped.

        Returns:
            The readings and the measured errors.
        """
        front, rear = self.readings(e1, e2, e4, curvature)
        dropped = (math.isinf(recess[0]), math.isinf(recess[1]))
        front = self._front.high + self.stroke if dropped[0] else front + recess[0]
        rear = self._rear.high + self.stroke if dropped[1] else rear + recess[1]
        clipped = self._front.saturates(front) or self._rear.saturates(rear)
        rho1, rho2 = self._front.measure(front), self._rear.measure(rear)
        rolled = arc_length - (e1 * math.cos(e4) + e2 * math.sin(e4))  # sigma = s_r - A
        if self.odometer_noise > 0.0:
            rolled += self.odometer_noise * float(self._rng.standard_normal())
        if self.odometer_resolution > 0.0:
            rolled = self.odometer_resolution * round(rolled / self.odometer_resolution)
        ahead = arc_length - rolled
        off = (recess[0] > 0.0, recess[1] > 0.0)  # the DSP leaves a roller over a gap out
        if all(off):
            on_gap = BOTH_DROPPED
        elif any(dropped):
            on_gap = ONE_DROPPED
        else:
            on_gap = BRIDGING if any(off) else ON_WALL
        if not any(off) or self._last is None:  # (dropped before any reading: what the rollers read)
            m1, m2, m4 = self.errors(rho1, rho2, ahead, curvature)
            if not any(off):
                self._last = (m1, m2, m4)
        elif all(off):
            m1, m2, m4 = self._last
        else:
            rho, is_front = (rho2, False) if off[0] else (rho1, True)
            m1, m2, m4 = self.errors_one(rho, is_front, self._last[2], ahead, curvature)
        return RollerReading(rho1, rho2, rolled, m1, m2, m4, clipped, on_gap)


def roller_recess(centre: float, gaps: Sequence[Gap], diameter: float) -> float:
    """How far a roller centred at ``centre`` sinks into the wall's gaps [m]; ``math.inf`` if it drops.

    Args:
        centre: the roller's centre along the wall, the drawing's arc length [m].
        gaps: the wall's gaps (the same arc length), sorted and apart.
        diameter: the roller's diameter D [m].

    Returns:
        0 on the wall; ``D/2 - sqrt((D/2)^2 - c^2)`` with c the distance to the nearer
        edge when over a gap; ``math.inf`` when c >= D/2 (nothing holds it).
    """
    radius = 0.5 * diameter
    for gap in gaps:
        if gap.start < centre < gap.end:
            c = min(centre - gap.start, gap.end - centre)
            return math.inf if c >= radius else radius - math.sqrt(radius * radius - c * c)
    return 0.0
