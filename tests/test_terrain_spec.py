"""Tests of parse_terrain_spec: the command-line syntax of terrain profiles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmm.exceptions import ParameterError, UnknownParameter
from wmm.terrain import (
    FlatProfile,
    FourierProfile,
    RampProfile,
    RandomProfile,
    SineProfile,
    StepProfile,
    SumProfile,
    parse_terrain_spec,
)


def test_each_kind_builds_its_profile() -> None:
    assert parse_terrain_spec("flat") == FlatProfile()
    assert parse_terrain_spec("sine:amplitude=0.005,period=0.5") == SineProfile(0.005, 0.5)
    assert parse_terrain_spec("sine:amplitude=0.005,period=0.5,phase=0") == SineProfile(0.005, 0.5, 0.0)
    assert parse_terrain_spec("sine: amplitude = 0.005;0.001, period=0.5;0.1") == SineProfile(
        [0.005, 0.001], [0.5, 0.1]
    )
    assert parse_terrain_spec("step:height=0.01,at=1.0,width=0.05") == StepProfile(0.01, at=1.0, width=0.05)
    assert parse_terrain_spec("ramp:angle_deg=2,start=0.5,end=2") == RampProfile(
        math.radians(2.0), start=0.5, end=2.0
    )
    assert parse_terrain_spec("iso8608:class=A,seed=1,length=10") == RandomProfile.iso8608(
        "A", seed=1, length=10.0, periodic=True
    )  # a spec's random floor repeats (the caster starts behind s = 0)
    assert parse_terrain_spec("iso8608:class=A,seed=1,length=10,periodic=false") == RandomProfile.iso8608(
        "A", seed=1, length=10.0
    )
    assert parse_terrain_spec("industrial:seed=2,periodic=true") == RandomProfile.industrial_floor(
        seed=2, periodic=True
    )
    assert parse_terrain_spec("fourier:L=2,a0=0.001,a=0.002;0,b=0;1e-3") == FourierProfile(
        2.0, 0.001, (0.002, 0.0), (0.0, 1e-3)
    )


def test_degrees_only_with_the_suffix() -> None:
    in_degrees = parse_terrain_spec("sine:amplitude=0.001,period=1,phase_deg=90")
    in_radians = parse_terrain_spec(f"sine:amplitude=0.001,period=1,phase={math.pi / 2}")
    assert in_degrees.height(0.3) == pytest.approx(in_radians.height(0.3))


def test_terms_add_and_exponents_are_not_split() -> None:
    profile = parse_terrain_spec("sine:amplitude=5e+0,period=1e+0 + step:height=1e-3,at=0")
    assert isinstance(profile, SumProfile)
    s = np.array([0.1, 0.7])
    np.testing.assert_allclose(
        profile.height(s), SineProfile(5.0, 1.0).height(s) + StepProfile(1e-3).height(s)
    )


def test_unknown_kind_names_the_valid_ones() -> None:
    with pytest.raises(ParameterError, match="bumpy.*fourier.*sine") as info:
        parse_terrain_spec("bumpy:amplitude=1")
    assert info.value.name == "kind"


def test_unknown_key_names_the_valid_ones() -> None:
    with pytest.raises(UnknownParameter, match="amplitude, period, phase, phase_deg") as info:
        parse_terrain_spec("sine:amplitude=0.001,perod=0.5")
    assert info.value.name == "perod"


@pytest.mark.parametrize(
    ("spec", "key"),
    [
        ("sine:amplitude=,period=0.5", "amplitude"),
        ("sine:amplitude,period=0.5", "amplitude"),
        ("sine:period=0.5", "amplitude"),
        ("sine:amplitude=-0.001,period=0.5", "amplitude"),
        ("sine:amplitude=0.001,period=-0.5", "period"),
        ("sine:amplitude=0.001,period=inf", "period"),
        ("sine:amplitude=0.001,period=0.5,phase=1,phase_deg=2", "phase_deg"),
        ("fourier:L=1,a=0.1;nan", "a"),
        ("fourier:a=0.1", "L"),
        ("ramp:angle=0.01,angle_deg=1,start=0,end=1", "angle"),
        ("step:height=0.01,width=0", "width"),
        ("iso8608:seed=1", "class"),
        ("iso8608:class=A,seed=1.5", "seed"),
        ("iso8608:class=A,periodic=maybe", "periodic"),
        ("step:height=0.01,height=0.02", "height"),
    ],
)
def test_bad_values_name_their_key(spec: str, key: str) -> None:
    with pytest.raises(ParameterError) as info:
        parse_terrain_spec(spec)
    assert info.value.name == key
