"""What the terrain observer believes of the floor at the axle after a step."""

from __future__ import annotations

from dataclasses import dataclass

#: The observer's sensors, as they are named in its flags and the record.
SENSORS = ("tilt", "gyro", "accel", "height")


@dataclass(frozen=True)
class FloorEstimate:
    """The belief about the virtual joints at the current travel.

    Attributes:
        s: travel [m].
        d0: height of C [m].
        theta1: pitch [rad], positive nose down.
        d0_gradient: dd0/ds [-].
        theta1_gradient: dtheta1/ds [rad/m].
        d0_dot: d0's rate at the current speed [m/s].
        theta1_dot: theta1's rate at the current speed [rad/s].
        d0_std: standard deviation of d0 [m].
        theta1_std: standard deviation of theta1 [rad].
        covariance: 2 x 2 covariance of (d0, theta1), row-major [m^2, m rad, m rad, rad^2].
        tilt_bias: the estimated tilt bias [rad].
        missing: the sensors without a usable reading this step (dropout, nan).
        rejected: the sensors whose reading was refused (at its range, beyond the gate).
    """

    s: float
    d0: float
    theta1: float
    d0_gradient: float
    theta1_gradient: float
    d0_dot: float
    theta1_dot: float
    d0_std: float
    theta1_std: float
    covariance: tuple[float, float, float, float]
    tilt_bias: float
    missing: tuple[str, ...] = ()
    rejected: tuple[str, ...] = ()


_new = object.__new__


def trusted_estimate(**fields: object) -> FloorEstimate:
    """A :class:`FloorEstimate` of fields the observer computed (all of them, by name).

    The same record as ``FloorEstimate(**fields)``, built without the frozen
    dataclass's field-by-field ``object.__setattr__`` (a third of the cost of an
    observer's estimate): the instance's dictionary is filled at once.
    """
    estimate = _new(FloorEstimate)
    estimate.__dict__.update(fields)
    return estimate
