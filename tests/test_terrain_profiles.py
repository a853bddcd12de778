"""Tests of the floor profiles: Fourier, sinusoids, step, ramp, ISO 8608, sums."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wmm.terrain
from wmm.exceptions import ParameterError
from wmm.terrain import (
    FlatProfile,
    FourierProfile,
    RampProfile,
    RandomProfile,
    SineProfile,
    StepProfile,
    SumProfile,
    TerrainProfile,
)

# off the blends' ends (the fourth derivative of a smoothstep jumps there, which
# would make central differences of the third derivative O(h) at those points)
S = np.linspace(-1.0, 3.0, 401) + 0.0031
RNG = np.random.default_rng(7)
PROFILES = {
    "flat": FlatProfile(0.01),
    "fourier": FourierProfile(1.5, 0.003, RNG.normal(0, 1e-3, 6), RNG.normal(0, 1e-3, 6)),
    "sine": SineProfile([0.005, 0.001], [0.5, 0.13], [0.3, -1.0]),
    "step": StepProfile(0.01, at=1.0, width=0.3),
    "ramp": RampProfile(math.radians(2.0), start=0.5, end=2.0, blend=0.4),
    "random": RandomProfile.iso8608("B", length=4.0, seed=3, n_max=3.0, periodic=True),
    "sum": SineProfile(0.002, 0.7) + RampProfile(-0.03, start=0.0, end=1.0, blend=0.5),
}


def test_public_names_import_and_are_sorted() -> None:
    assert wmm.terrain.__all__ == sorted(wmm.terrain.__all__)
    for name in wmm.terrain.__all__:
        assert getattr(wmm.terrain, name) is not None


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_derivatives_match_finite_differences(name: str) -> None:
    profile = PROFILES[name]
    h = 1e-4  # central differences: error ~ h^2 f'''', round-off ~ eps f / h
    for order in (1, 2, 3):
        below = np.asarray(profile.derivative(S - h, order - 1))
        above = np.asarray(profile.derivative(S + h, order - 1))
        numeric = (above - below) / (2 * h)
        exact = np.asarray(profile.derivative(S, order))
        scale = max(1.0, float(np.abs(exact).max()))
        np.testing.assert_allclose(exact, numeric, rtol=0, atol=1e-5 * scale)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_scalar_in_float_out_and_shape_kept(name: str) -> None:
    profile = PROFILES[name]
    assert isinstance(profile.height(0.25), float)
    grid = S.reshape(401, 1)[:400].reshape(20, 20)
    assert profile.slope(grid).shape == (20, 20)
    assert profile(0.25) == profile.height(0.25)


def test_fourier_round_trip_through_samples() -> None:
    original = PROFILES["fourier"]
    assert isinstance(original, FourierProfile)
    x = 0.37 + np.arange(64) * original.length / 64  # one period, not starting at 0
    fitted = FourierProfile.from_samples(x, original.height(x), original.length, 6)
    np.testing.assert_allclose(fitted.a, original.a, atol=1e-12)
    np.testing.assert_allclose(fitted.b, original.b, atol=1e-12)
    assert fitted.a0 == pytest.approx(original.a0, abs=1e-12)
    np.testing.assert_allclose(fitted.height(S), original.height(S), atol=1e-9)


def test_fourier_from_samples_accepts_the_closing_sample() -> None:
    x = np.linspace(0.0, 2.0, 33)  # 32 intervals, endpoint repeats x = 0
    f = 0.004 * np.cos(math.pi * x) + 0.001
    fitted = FourierProfile.from_samples(x, f, 2.0, 3)
    # f = a0/L + (2/L) a1 cos(c1 x): a0 = 0.002 m^2, a1 = 0.004 m^2
    assert fitted.a0 == pytest.approx(0.002, abs=1e-14)
    np.testing.assert_allclose(fitted.a, [0.004, 0.0, 0.0], atol=1e-14)


def test_fourier_refuses_bad_input() -> None:
    with pytest.raises(ParameterError, match=r"a\[1\]"):
        FourierProfile(1.0, 0.0, [0.0, math.nan], [0.0, 0.0])
    with pytest.raises(ParameterError, match="length"):
        FourierProfile(-1.0)
    with pytest.raises(ParameterError, match="b"):
        FourierProfile(1.0, 0.0, [1.0], [])
    with pytest.raises(ParameterError, match="n_terms"):
        FourierProfile.from_samples(np.arange(8) / 8, np.zeros(8), 1.0, 4)


def test_sine_amplitude_period_and_phase() -> None:
    profile = SineProfile(0.005, 0.5)
    s = np.linspace(0.0, 2.0, 20001)
    heights = profile.height(s)
    assert heights.max() == pytest.approx(0.005, rel=1e-9)
    assert heights.min() == pytest.approx(-0.005, rel=1e-9)
    np.testing.assert_allclose(profile.height(s + 0.5), heights, atol=1e-15)
    assert profile.height(0.125) == pytest.approx(0.005)  # phase 0: rises first
    assert profile.max_slope == pytest.approx(2 * math.pi * 0.005 / 0.5)
    assert np.abs(profile.slope(s)).max() == pytest.approx(profile.max_slope, rel=1e-6)
    shifted = SineProfile(0.005, 0.5, math.pi / 2)
    assert shifted.height(0.0) == pytest.approx(0.005)


@pytest.mark.parametrize(
    ("arguments", "name"),
    [
        ((-0.001, 0.5), r"amplitudes\[0\]"),
        ((0.001, 0.0), r"periods\[0\]"),
        (([0.001, 0.002], [0.5, -0.2]), r"periods\[1\]"),
        ((math.inf, 0.5), r"amplitudes\[0\]"),
        (([0.001, 0.002], [0.5]), "periods"),
    ],
)
def test_sine_refuses_bad_terms(arguments: tuple[object, object], name: str) -> None:
    with pytest.raises(ParameterError, match=name):
        SineProfile(*arguments)  # type: ignore[arg-type]


def test_step_and_ramp_levels() -> None:
    step = StepProfile(0.01, at=1.0, width=0.05)
    np.testing.assert_allclose(step.height([0.0, 0.975, 1.0, 1.025, 3.0]), [0, 0, 0.005, 0.01, 0.01])
    assert np.abs(step.slope(S)).max() <= step.max_slope * (1 + 1e-12)
    ramp = RampProfile(math.radians(2.0), start=0.5, end=2.0, blend=0.1)
    assert ramp.height(0.4) == 0.0
    assert ramp.height(2.05) == pytest.approx(ramp.rise, rel=1e-12)
    assert ramp.slope(1.2) == pytest.approx(math.tan(math.radians(2.0)), rel=1e-12)
    with pytest.raises(ParameterError, match="end"):
        RampProfile(0.01, start=1.0, end=1.0)
    with pytest.raises(ParameterError, match="width"):
        StepProfile(0.01, width=0.0)


def test_sum_adds_and_flattens() -> None:
    a, b, c = PROFILES["sine"], PROFILES["step"], PROFILES["ramp"]
    total = a + b + c
    assert isinstance(total, SumProfile) and len(total.terms) == 3
    np.testing.assert_allclose(total.height(S), a.height(S) + b.height(S) + c.height(S))


def test_iso8608_band_variance_matches_the_spectrum() -> None:
    profile = RandomProfile.iso8608("C", length=50.0, seed=11)
    n_samples = 2**16
    x = np.arange(n_samples) * profile.length / n_samples
    spectrum = np.fft.rfft(profile.height(x)) / n_samples
    power = 2.0 * np.abs(spectrum) ** 2  # variance per bin, one-sided
    frequencies = np.arange(power.size) / profile.length
    low, high = 0.5, 5.0
    band = (frequencies >= low) & (frequencies <= high)
    # bins of width 1/L centred on the grid: integrate G_d over their edges
    edges = (low - 0.5 / profile.length, high + 0.5 / profile.length)
    expected = 256e-6 * 0.1**2 * (1 / edges[0] - 1 / edges[1])  # int of G0 (n/n0)^-2
    assert power[band].sum() == pytest.approx(expected, rel=2e-3)
    np.testing.assert_allclose(power[band], profile.psd(frequencies[band]) / profile.length)


def test_iso8608_reproducible_by_seed_and_classes_scale() -> None:
    s = np.linspace(0.0, 10.0, 1001)
    first = RandomProfile.iso8608("A", length=10.0, seed=5).height(s)
    again = RandomProfile.iso8608("A", length=10.0, seed=5).height(s)
    other = RandomProfile.iso8608("A", length=10.0, seed=6).height(s)
    rougher = RandomProfile.iso8608("B", length=10.0, seed=5).height(s)
    assert np.array_equal(first, again)
    assert not np.allclose(first, other)
    np.testing.assert_allclose(rougher, 2.0 * first, rtol=1e-12)  # B has 4x the PSD
    floor = RandomProfile.industrial_floor(length=10.0, seed=5).height(s)
    np.testing.assert_allclose(floor, first / 4.0, rtol=1e-12)


def test_random_profile_refuses_distances_beyond_its_length() -> None:
    profile = RandomProfile.iso8608("A", length=10.0, seed=1)
    assert profile.domain == (0.0, 10.0)
    with pytest.raises(ParameterError, match="10.5"):
        profile.height(np.array([1.0, 10.5]))
    with pytest.raises(ParameterError, match="-0.1"):
        profile.slope(-0.1)
    periodic = RandomProfile.iso8608("A", length=10.0, seed=1, periodic=True)
    assert periodic.height(10.5) == pytest.approx(periodic.height(0.5), abs=1e-12)
    with pytest.raises(ParameterError, match="road_class"):
        RandomProfile.iso8608("A", roughness=1e-6)
    with pytest.raises(ParameterError, match="one of A, B"):
        RandomProfile.iso8608("Z")


def test_non_finite_distances_are_refused() -> None:
    with pytest.raises(ParameterError, match="nan"):
        SineProfile(0.001, 1.0).height([0.0, math.nan])
    with pytest.raises(ParameterError, match="order"):
        FlatProfile().derivative(0.0, 4)


def test_every_profile_is_a_terrain_profile() -> None:
    assert all(isinstance(profile, TerrainProfile) for profile in PROFILES.values())
