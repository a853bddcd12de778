"""Tests of wmm.actuators: the velocity loop (3.3 to 3.8), encoder (3.2), backlash, PWM, servo."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.actuators import (
    Backlash,
    Encoder,
    MotorModel,
    Pwm,
    Servo,
    VelocityLoop,
    continuous_step_response,
    step_response,
)
from wmm.exceptions import ParameterError, WmmError

K1 = 30.0


def test_motor_constants_match_model_md():
    wheel, arm = MotorModel.wheel(), MotorModel.arm()
    assert wheel.max_output_speed == pytest.approx(22.9546, abs=1e-4)  # 6576 rpm / 30
    assert arm.max_output_speed == pytest.approx(6.8864, abs=1e-4)  # 6576 rpm / 100
    assert wheel.output_gain == pytest.approx(274 * 2 * math.pi / 60 / 30)


def test_continuous_error_decays_as_exp_minus_k1_t():
    response = continuous_step_response(MotorModel.wheel(), 10.0, 0.3, gain=K1)
    error = (response.reference - response.speed) / response.reference
    assert np.max(np.abs(error - np.exp(-K1 * response.t))) < 1e-6
    assert response.time_within(0.01) <= 0.154  # ln(100) / 30 = 0.1535 s
    assert response.time_within(0.005) <= 0.18  # the thesis: about 0.18 s
    assert response.time_within(0.01) > 0.15


def test_exact_sampled_law_matches_continuous_at_the_samples():
    servo = Servo(MotorModel.wheel(), gain=K1, period=0.01)
    response = step_response(servo, 10.0, 0.3, substeps=1)
    error = (response.reference - response.speed) / response.reference
    assert np.max(np.abs(error - np.exp(-K1 * response.t))) < 1e-12
    assert abs(error[16]) < 0.01 and abs(error[18]) < 0.005  # at 0.16 s and 0.18 s


def test_euler_sampled_law_departs_by_its_factor():
    loop = VelocityLoop(1.0, K1, 0.01, "euler")
    assert loop.decay_per_sample == pytest.approx(0.7)
    euler = Servo(MotorModel.wheel(), gain=K1, period=0.01, discretisation="euler")
    response = step_response(euler, 10.0, 0.3, substeps=1)
    error = (response.reference - response.speed) / response.reference
    assert np.allclose(error, 0.7 ** np.arange(error.size), rtol=0, atol=1e-12)
    assert error[10] < 0.6 * math.exp(-K1 * 0.1)  # faster than the design: 2.8 % left vs 5.0 %
    unstable = step_response(Servo(MotorModel.wheel(), gain=250.0, period=0.01, discretisation="euler"), 1.0,
                             0.2, substeps=1)  # fmt: skip
    exact = step_response(Servo(MotorModel.wheel(), gain=250.0, period=0.01), 1.0, 0.2, substeps=1)
    assert np.max(np.abs(unstable.speed - 1.0)) > 1.0  # K1 T = 2.5 > 2: the Euler loop diverges
    assert np.max(exact.speed) <= 1.0 + 1e-12  # the exact law stays monotone


def test_lag_of_a_ramp():
    assert VelocityLoop(1.0, K1).lag == pytest.approx(1 / K1)
    assert VelocityLoop(1.0, K1, 0.001).lag == pytest.approx(1 / K1 - 0.0005, rel=1e-3)


def test_first_order_motor_departs_from_the_ideal():
    ideal = step_response(Servo(MotorModel.wheel(), period=0.01), 10.0, 0.5)
    real = step_response(Servo(MotorModel.typical(), period=0.01), 10.0, 0.5)
    assert np.max(real.speed) > 10.0 > np.max(ideal.speed)  # the lag in the loop overshoots
    assert abs(real.speed[-1] - 10.0) < 0.01  # and still settles: the law integrates V


def test_supply_saturation_is_reported():
    servo = Servo(MotorModel.wheel(), period=0.01)
    response = step_response(servo, 22.0, 0.3)
    assert not response.saturated.any()
    real = Servo(MotorModel.typical(), period=0.01)  # friction: 21.2 rad/s at 24 V
    for _ in range(50):
        real.sample(22.0)
        real.advance(0.01)
    assert real.saturated and real.duty == 1.0 and real.speed < 21.3
    out = Pwm(24.0)(30.0)
    assert out.saturated and out.duty == 1.0 and out.voltage == 24.0
    assert Pwm(24.0, counts=100)(12.345).duty == pytest.approx(0.51)


def test_encoder_within_one_count_per_period(rng):
    period = 0.01
    encoder = Encoder(500, period)
    angle = 0.0
    for speed in rng.uniform(-700.0, 700.0, 2000):  # [rad/s at the motor]
        angle += speed * period
        estimate = encoder.speed(angle)
        assert abs(estimate - speed) < encoder.resolution
    assert Encoder.rpm(50, 500, 0.01) == pytest.approx(600.0)  # (3.2)
    assert encoder.resolution == pytest.approx(2 * math.pi / 5.0)


def test_backlash_dead_band():
    play = Backlash(0.1)
    play.reset(0.0)
    assert play.update(0.04) == 0.0  # inside the band
    assert play.update(0.30) == pytest.approx(0.25)  # pushed at the edge
    assert play.update(0.20) == pytest.approx(0.25)  # reversing: lost motion
    assert play.update(0.10) == pytest.approx(0.15)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: Encoder(0), "pulses_per_revolution"),
        (lambda: Encoder(500, 0.0), "period"),
        (lambda: VelocityLoop(1.0, -30.0), "K1"),
        (lambda: VelocityLoop(1.0, 30.0, 0.0), "period"),
        (lambda: Servo(MotorModel.wheel(), period=0.0), "period"),
        (lambda: MotorModel(gear_ratio=-1.0), "gear_ratio"),
        (lambda: Backlash(-0.1), "backlash"),
        (lambda: MotorModel.wheel().check_reachable(30.0), "speed"),
        (lambda: step_response(Servo(MotorModel.arm()), 7.0, 0.1), "reference"),
        (lambda: MotorModel(supply_voltage=12.0).check_reachable(20.0), "speed"),
    ],
)
def test_bad_parameters_raise(make, name):
    with pytest.raises(ParameterError) as caught:
        make()
    assert isinstance(caught.value, WmmError)
    assert name in str(caught.value)
