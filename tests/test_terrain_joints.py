"""Tests of terrain_joints: the virtual joints d0, theta1 and their exact rates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.exceptions import ParameterError
from wmm.terrain import (
    FlatProfile,
    RampProfile,
    RandomProfile,
    SineProfile,
    TerrainProfile,
    terrain_joints,
)

FLOORS: dict[str, TerrainProfile] = {
    "sine": SineProfile([0.005, 0.001], [0.5, 0.12], [0.0, 1.0]),
    "ramp": RampProfile(math.radians(3.0), start=0.3, end=1.0, blend=0.2),
    "random": RandomProfile.iso8608("C", length=5.0, seed=2, n_max=4.0, periodic=True),
}


def travel(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return s, s_dot, s_ddot of an accelerating, swaying travel [m, m/s, m/s^2]."""
    s = 0.3 + 0.1 * t + 0.02 * t**2 + 0.05 * np.sin(1.3 * t)
    s_dot = 0.1 + 0.04 * t + 0.065 * np.cos(1.3 * t)
    s_ddot = 0.04 - 0.0845 * np.sin(1.3 * t)
    return s, s_dot, s_ddot


@pytest.mark.parametrize("model", ["two_contact", "point_slope"])
@pytest.mark.parametrize("name", sorted(FLOORS))
def test_rates_equal_central_differences_along_the_travel(name: str, model: str) -> None:
    floor, h = FLOORS[name], 1e-4  # [s]; tolerances ~ h^2 * third time derivative
    t = np.linspace(0.0, 6.0, 301)
    now = terrain_joints(floor, *travel(t), model=model)  # type: ignore[arg-type]
    before = terrain_joints(floor, *travel(t - h), model=model)  # type: ignore[arg-type]
    after = terrain_joints(floor, *travel(t + h), model=model)  # type: ignore[arg-type]
    for value, rate in (("d0", "d0_dot"), ("theta1", "theta1_dot"), ("d0_dot", "d0_ddot"),
                        ("theta1_dot", "theta1_ddot")):  # fmt: skip
        numeric = (np.asarray(getattr(after, value)) - getattr(before, value)) / (2 * h)
        exact = np.asarray(getattr(now, rate))
        np.testing.assert_allclose(exact, numeric, rtol=0, atol=1e-6 * max(1.0, np.abs(exact).max()))


def test_signs_uphill_gives_negative_pitch() -> None:
    ramp = FLOORS["ramp"]
    on_ramp = terrain_joints(ramp, 0.8, 0.1)
    assert on_ramp.theta1 == pytest.approx(-math.radians(3.0), rel=1e-12)
    assert on_ramp.d0_dot == pytest.approx(0.1 * math.tan(math.radians(3.0)))
    assert isinstance(on_ramp.d0, float)
    flat = terrain_joints(FlatProfile(), np.zeros(3), 0.2)
    assert np.all(np.asarray(flat.theta1) == 0.0) and np.all(np.asarray(flat.d0) == 0.0)


def test_two_contact_pitch_is_the_chord() -> None:
    floor, s, c = FLOORS["sine"], 1.234, 0.2
    joints = terrain_joints(floor, s, 0.1, caster_offset=c)
    chord = (floor.height(s) - floor.height(s - c)) / c
    assert math.tan(-joints.theta1) == pytest.approx(chord, rel=1e-12)


def test_two_contact_tends_to_point_slope_linearly_in_the_offset() -> None:
    floor = FLOORS["sine"]
    s = np.linspace(0.5, 1.5, 101)
    point = terrain_joints(floor, s, 0.1, 0.05, model="point_slope")
    errors = []
    for c in (0.02, 0.01, 0.005):
        chord = terrain_joints(floor, s, 0.1, 0.05, caster_offset=c)
        errors.append(
            [np.abs(np.asarray(getattr(chord, k)) - getattr(point, k)).max()
             for k in ("theta1", "theta1_dot", "theta1_ddot")]
        )  # fmt: skip
    ratios = np.array(errors[0]) / np.array(errors[1]), np.array(errors[1]) / np.array(errors[2])
    np.testing.assert_allclose(ratios, 2.0, rtol=0.05)  # halving c halves the error: O(c)


def test_bad_arguments() -> None:
    floor = FLOORS["sine"]
    with pytest.raises(ParameterError, match="model"):
        terrain_joints(floor, 1.0, 0.1, model="wheel")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="caster_offset"):
        terrain_joints(floor, 1.0, 0.1, caster_offset=-0.1)
    with pytest.raises(ParameterError, match="caster_offset"):
        terrain_joints(floor, 1.0, 0.1, caster_offset=0.0)
    finite = RandomProfile.iso8608("A", length=5.0, seed=0)
    with pytest.raises(ParameterError, match="-0.1"):
        terrain_joints(finite, 0.1, 0.1)  # the caster would be at s = -0.1
    with pytest.raises(ParameterError, match="s_dot"):
        terrain_joints(floor, 1.0, math.nan)
