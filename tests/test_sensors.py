"""Tests of the roller sensor (3.2) and the joint potentiometers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.exceptions import ParameterError
from wmm.sensors import Potentiometer, RollerSensor, TiltSensor


def test_exports_keep_tilt():
    assert TiltSensor.ideal().measure(0.1, 0.0) == 0.1


@pytest.mark.parametrize("side", ["right", "left"])
def test_ideal_rollers_invert_exactly(rng, side):
    sensor = RollerSensor.ideal(side=side)
    for _ in range(200):
        e1, e2 = rng.uniform(-0.03, 0.03, 2)
        e4 = rng.uniform(-0.5, 0.5)
        kappa = rng.uniform(-7.0, 7.0)
        reading = sensor.measure(e1, e2, e4, curvature=kappa, arc_length=rng.uniform(0.0, 6.0))
        assert (reading.e1, reading.e2, reading.e4) == pytest.approx((e1, e2, e4), abs=1e-12)


def test_straight_wall_geometry():
    """On a straight wall rho_i is the distance along the rollers' axis to the seam's line."""
    sensor = RollerSensor.ideal(baseline=0.1)
    e1, e2, e4 = 0.0, -0.004, 0.0  # torch 4 mm to the right of R: 4 mm into the wall
    front, rear = sensor.readings(e1, e2, e4)
    assert front == pytest.approx(0.004) and rear == pytest.approx(0.004)
    front, rear = sensor.readings(0.0, 0.0, math.radians(10.0))  # turned left of the seam
    assert rear - front == pytest.approx(0.1 * math.tan(math.radians(10.0)))
    # the sagitta of a 150 mm arc over a 50 mm baseline, turning right: the wall falls away
    front, rear = RollerSensor.ideal().readings(0.0, 0.0, 0.0, curvature=-1 / 0.15)
    assert front == pytest.approx(0.025**2 / (2 * 0.15))


def test_noisy_rollers_are_seeded_and_resolved():
    a, b = RollerSensor(seed=3), RollerSensor(seed=3)
    readings = [(a.measure(0.001, 0.002, 0.01), b.measure(0.001, 0.002, 0.01)) for _ in range(20)]
    assert all(x == y for x, y in readings)
    lsb = 0.1 / 1023
    rho = readings[0][0].rho_front
    code = (rho + 0.05) / lsb  # the stroke starts at -50 mm
    assert abs(code - round(code)) < 1e-6  # on the ADC's grid
    errors = np.array([[r.e1 - 0.001, r.e2 - 0.002, r.e4 - 0.01] for r, _ in readings])
    assert np.all(np.abs(errors[:, :2]) < 1e-3) and np.all(np.abs(errors[:, 2]) < 0.02)


def test_rollers_report_clipping():
    assert RollerSensor().measure(0.0, 0.2, 0.0).clipped
    assert not RollerSensor().measure(0.0, 0.01, 0.0).clipped


def test_potentiometer_resolution_and_noise():
    pot = Potentiometer(bits=10, noise_std=0.0)
    assert pot.lsb == pytest.approx(math.radians(340) / 1023)
    value = pot.measure(0.5)
    assert abs(value - 0.5) <= 0.5 * pot.lsb + 1e-15
    noisy = Potentiometer(bits=None, noise_std=0.01, seed=1)
    samples = np.array([noisy.measure(0.5) for _ in range(4000)])
    assert abs(samples.mean() - 0.5) < 0.001 and samples.std() == pytest.approx(0.01, rel=0.05)
    noisy.reset()
    assert noisy.measure(0.5) == samples[0]
    assert Potentiometer(bits=None).measure(0.3) == 0.3
    assert Potentiometer(bits=None).measure(10.0) == pytest.approx(math.radians(170))  # clipped


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: Potentiometer(bits=0), "bits"),
        (lambda: Potentiometer(noise_std=-1.0), "noise_std"),
        (lambda: Potentiometer(span=(1.0, 0.0)), "span"),
        (lambda: RollerSensor(baseline=0.0), "baseline"),
        (lambda: RollerSensor(side="up"), "side"),  # type: ignore[arg-type]
    ],
)
def test_bad_parameters_raise(make, name):
    with pytest.raises(ParameterError, match=name):
        make()
