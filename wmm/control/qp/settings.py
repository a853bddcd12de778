"""The QP controller's tunables: task gains and weights, limits, solver."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from wmm.exceptions import ParameterError, check_nonnegative, check_positive


@dataclass(frozen=True)
class QPSettings:
    """Gains, weights and limits of the resolved-rate QP.

    The cost is a weighted sum of squared task-velocity residuals; each task's
    desired velocity is its feed-forward plus a gain times its error. Weights
    are relative: the torch position dominates, the torch orientation (heading
    and the level of link 4) follows, the lever-arm posture and the
    regularisation are weak so that they do not fight the geometry.

    Attributes:
        position_gain: torch position feedback [1/s].
        orientation_gain: torch orientation feedback [1/s].
        lever_gain: feedback of the torch's reach P_mx to its target [1/s].
        lateral_gain: turn rate asked per unit speed and lateral error, the thesis's k2
            [1/m^2]: the heading task's guidance term.
        position_weight: weight of the position task [s^2/m^2].
        heading_weight: weight of the orientation task about the vertical [s^2/rad^2].
        level_weight: weight of the orientation task about the horizontal axes [s^2/rad^2].
        lever_weight: weight of the reach task [s^2/m^2].
        regularisation: weight pulling (v, w, arm rates) towards the feed-forward
            (the platform riding along at a fixed posture) [s^2/m^2, s^2/rad^2].
        straight_curvature: below this seam curvature the reach target P_mx* is the
            reach of the description's level start posture (0.44 m), above it 0 [1/m].
            On an arc the torch can be on the seam with zero heading error only abeam
            the axle (MODEL.md section 5): any other target leaves a steady error
            (1.3 mm of reach left 2 mm of error on the 150 mm arc).
        retract_heading: the heading error at which the reach target falls to 0 [rad],
            or None (the target ignores the heading): the lever-arm-aware mode.
        wheel_limits: bound the wheel rates by the description's wheel_velocity_limit.
        joint_limits: bound the arm by its position and rate limits.
        acceleration_limit: largest change of each variable per second, or None
            [m/s^2 for v, rad/s^2 for w and the arm].
        limit_margin: fraction of each position range kept clear of the limits.
        solver: ``daqp`` (default: exact and fastest), ``osqp``, ``proxqp``, or
            ``qpsolvers:NAME``.
    """

    position_gain: float = 5.0
    orientation_gain: float = 3.0
    lever_gain: float = 0.5
    lateral_gain: float = 100.0
    position_weight: float = 1.0
    heading_weight: float = 1e-2
    level_weight: float = 1.0
    lever_weight: float = 1e-2
    regularisation: float = 1e-5
    straight_curvature: float = 1e-3
    retract_heading: float | None = None
    wheel_limits: bool = True
    joint_limits: bool = True
    acceleration_limit: float | None = None
    limit_margin: float = 0.01
    solver: str = "daqp"

    def __post_init__(self) -> None:
        for name in (
            "position_gain",
            "orientation_gain",
            "lever_gain",
            "position_weight",
            "straight_curvature",
        ):
            check_positive(name, getattr(self, name))
        for name in (
            "lateral_gain",
            "heading_weight",
            "level_weight",
            "lever_weight",
            "regularisation",
            "limit_margin",
        ):
            check_nonnegative(name, getattr(self, name))
        if self.retract_heading is not None:
            check_positive("retract_heading", self.retract_heading)
        if self.acceleration_limit is not None:
            check_positive("acceleration_limit", self.acceleration_limit)
        if self.limit_margin >= 0.5:
            raise ParameterError("limit_margin", self.limit_margin, "a fraction in [0, 0.5)")

    @classmethod
    def lever_arm_aware(cls, **changes: object) -> QPSettings:
        """The lever-arm-aware mode: retract the arm while the heading is off, turn, extend.

        Turning the platform by e4 swings the torch sideways by about P_mx e4, which
        the arm cannot undo (it moves only along x and z). With the reach target
        falling to 0 as the heading error grows (``retract_heading`` = 3 deg), the QP
        draws the torch in towards the axle, where the platform can turn about the
        torch without swinging it, then reaches out again. Retracting while holding
        the torch still makes the platform cover the same distance, so the pace is
        set inside the QP by the wheel and joint limits, never clipped after it.
        Stronger reach and position feedback (8 and 15 1/s), with the reach weighted
        lightly (0.01) so that retracting barely moves the torch, make the manoeuvre
        quick: from table 4-1's start it settles in 4.8 s on the straight seam and 3.2 s
        on the arc (the thesis's law: 32 and 26 s), and over the thesis's range of starts
        (0 to 20 mm, 0 to 0.3 rad) its excursion is at most 0.22 (straight) and 0.035
        (arc) of the thesis's law's, settling at least 4.3 and 6.9 times faster.

        Args:
            **changes: fields to change from the mode's values.
        """
        values: dict[str, object] = {
            "retract_heading": math.radians(3.0),
            "lever_gain": 8.0,
            "lever_weight": 0.01,
            "position_gain": 15.0,
        }
        values.update(changes)
        return cls(**values)  # type: ignore[arg-type]

    def as_dict(self) -> dict[str, object]:
        """The settings as JSON-friendly values."""
        return asdict(self)
