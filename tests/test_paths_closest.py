"""Seam.closest: the closed forms (straight, arc) and the generic Newton search in floats against the old."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from closest_reference import closest_geometry

from wmm.exceptions import ParameterError
from wmm.paths import (
    ArcSeam,
    DeviatedSeam,
    PolylineSeam,
    Seam,
    SplineSeam,
    StraightSeam,
    corner_seam,
    parse_seam_deviation,
)

SPEED = 0.1  # [m/s]
POINTS = 120  # random points per seam (a third of them on the deviated seams, slow to evaluate)
SPREAD = 0.02  # [m] the points' scatter about the seam (a torch is within millimetres of it)
HORIZON = 2.5  # [m] of an endless seam to draw points along


def _deviated_line() -> DeviatedSeam:
    drawing = StraightSeam([0.2, 0.1, 0.05], 0.4, SPEED, length=1.5)
    sine = parse_seam_deviation("sine:amplitude=0.005,period=0.4").profile
    bump = parse_seam_deviation("sine:amplitude=0.002,period=0.7").profile
    return DeviatedSeam(drawing, horizontal=sine, vertical=bump)


def _deviated_arc() -> DeviatedSeam:
    drawing = ArcSeam([0.0, 0.0, 0.1], 0.3, 0.3, SPEED, turn="left", angle=4.0)
    return DeviatedSeam(drawing, horizontal=parse_seam_deviation("sine:amplitude=0.004,period=0.3").profile)


SEAMS: dict[str, Callable[[], Seam]] = {
    "straight": lambda: StraightSeam([0.1, -0.2, 0.05], math.radians(30.0), SPEED),
    "straight-sloped": lambda: StraightSeam([0, 0, 0], 2.0, 0.05, slope=0.3, length=0.7),
    "arc-right": lambda: ArcSeam([0.0, 0.0, 0.1], 0.3, 0.15, SPEED),
    "arc-left": lambda: ArcSeam([1.0, 2.0, 0.0], -2.0, 0.4, 0.2, turn="left", angle=5.0),
    "corner": lambda: corner_seam([0.0, 0.0, 0.1], 0.2, [0.5, 0.4, 0.3], 0.02, SPEED),
    "polyline-3d": lambda: PolylineSeam(
        [[0.0, 0.0, 0.0], [0.5, 0.0, 0.1], [0.6, 0.5, 0.1], [0.2, 0.8, 0.0]], SPEED, corner_radius=0.05
    ),
    "spline": lambda: SplineSeam(
        [[0.0, 0.0, 0.0], [0.3, 0.1, 0.01], [0.5, 0.4, 0.0], [0.9, 0.5, 0.02]], SPEED
    ),
    "deviated-line": _deviated_line,
    "deviated-arc": _deviated_arc,
}


@pytest.fixture(params=sorted(SEAMS), name="seam", scope="module")
def seam_fixture(request: pytest.FixtureRequest) -> Seam:
    return SEAMS[request.param]()


def _cases(seam: Seam, seed: int, guess_spread: float) -> list[tuple[np.ndarray, float]]:
    """Random points about the seam (and past its ends), each with a guess near its arc length."""
    rng = np.random.default_rng(seed)
    top = min(seam.length, HORIZON)
    n = POINTS // 3 if isinstance(seam, DeviatedSeam) else POINTS
    s = rng.uniform(-0.05, top + 0.05, n)
    points = seam.point_at(np.clip(s, 0.0, top)) + rng.normal(0.0, SPREAD, (n, 3))
    guesses = s + rng.normal(0.0, guess_spread, n)
    return list(zip(points, guesses.tolist(), strict=True))


@pytest.mark.parametrize("guess_spread", [0.01, 0.3])  # near (a run's next sample) and far (fallbacks)
def test_closest_is_the_old_search_to_round_off(seam: Seam, guess_spread: float) -> None:
    for point, guess in _cases(seam, 20261212, guess_spread):
        s, g = closest_geometry(seam, point, guess)
        here = seam.closest(point, guess)
        assert abs(here.s - s) <= 1e-12 * max(1.0, abs(s)), (point, guess)
        np.testing.assert_allclose(here.position, g.position[0], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(here.tangent, g.tangent[0], rtol=0.0, atol=1e-12)
        exact = seam._geometry(np.array([here.s]))
        np.testing.assert_allclose(here.position, exact.position[0], rtol=0.0, atol=1e-12)
        # the Newton search leaves the curvature vector where its last (< 1e-9 m) step
        # started (off by 1e-9 m |dt'/ds|), a closed form has it at the answer
        rate = np.array(here.tangent_rate)
        off = min(np.abs(rate - g.tangent_rate[0]).max(), np.abs(rate - exact.tangent_rate[0]).max())
        assert off <= 1e-12


@pytest.mark.parametrize("guess_spread", [0.01, 0.3])
@pytest.mark.parametrize("name", ["arc-left", "arc-right", "straight", "straight-sloped"])  # closed forms
def test_the_closed_forms_are_the_generic_search(name: str, guess_spread: float) -> None:
    seam = SEAMS[name]()
    for point, guess in _cases(seam, 7, guess_spread):
        clipped = min(max(guess, 0.0), seam.length)
        generic = Seam._closest(
            seam, tuple(np.asarray(point, dtype=float).tolist()), clipped
        )  # not the override
        here = seam.closest(point, guess)
        assert abs(here.s - generic.s) <= 1e-12 * max(1.0, abs(generic.s))
        np.testing.assert_allclose(here.position, generic.position, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(here.tangent, generic.tangent, rtol=0.0, atol=1e-12)
        exact = seam._geometry(np.array([here.s])).tangent_rate[0]  # see the test above
        rate = np.array(here.tangent_rate)
        assert min(np.abs(rate - generic.tangent_rate).max(), np.abs(rate - exact).max()) <= 1e-12


def test_the_answer_is_the_nearest_point_about_it(seam: Seam) -> None:
    for point, guess in _cases(seam, 3, 0.01)[:60]:
        here = seam.closest(point, guess)
        offset = np.subtract(here.position, point)
        if 0.0 < here.s < seam.length:  # inside: the offset is normal to the seam
            assert abs(offset @ np.array(here.tangent)) < 1e-12
        nearby = np.clip(here.s + np.linspace(-0.01, 0.01, 201), 0.0, seam.length)
        distances = np.linalg.norm(seam.point_at(nearby) - point, axis=1)
        assert np.linalg.norm(offset) <= distances.min() + 1e-12


def test_an_endless_arc_keeps_counting_laps() -> None:
    seam = ArcSeam([0.0, 0.0, 0.1], 0.3, 0.15, SPEED)
    lap = 2.0 * math.pi * seam.radius
    s = np.array([1.1, 1.5, 2.3]) * lap
    for s_true, point in zip(s, seam.point_at(s) + [0.003, -0.002, 0.004], strict=True):
        here = seam.closest(point, s_true + 0.01)
        assert abs(here.s - s_true) < 0.01 and here.s > lap  # project() would answer on the first lap
        assert abs(here.s - seam.project(point) - lap * round((here.s - seam.project(point)) / lap)) < 1e-9


def test_ends_and_straight_lines_in_closed_form() -> None:
    seam = StraightSeam([1.0, 2.0, 0.5], 0.0, SPEED, length=2.0)
    assert seam.closest([0.5, 2.1, 0.5], 1.0).s == 0.0  # behind the start
    assert seam.closest([3.4, 2.1, 0.5], 1.0).s == 2.0  # past the end
    here = seam.closest(np.array([1.25, 1.0, 0.0]), 123.0)  # the guess does not matter on a line
    assert here.s == pytest.approx(0.25, abs=1e-15)
    assert here.position == pytest.approx((1.25, 2.0, 0.5), abs=1e-15)
    assert here.tangent == (1.0, 0.0, 0.0) and here.tangent_rate == (0.0, 0.0, 0.0)
    arc = ArcSeam([0.0, 0.0, 0.0], 0.0, 0.5, SPEED, turn="left", angle=math.pi)
    here = arc.closest([2.0, 0.5, 0.3], 0.5)  # at the centre's height, on the +x side: a quarter turn
    assert here.s == pytest.approx(0.25 * math.pi, abs=1e-15)
    assert here.position == pytest.approx((0.5, 0.5, 0.0), abs=1e-15)
    assert here.tangent_rate == pytest.approx((-2.0, 0.0, 0.0), abs=1e-15)  # towards the centre, 1/R


@pytest.mark.parametrize(
    ("point", "guess", "name"),
    [
        ([0.0, math.nan, 0.0], 0.0, "point"),
        ([0.0, 0.0], 0.0, "point"),
        ("abc", 0.0, "point"),
        (np.zeros((1, 3)), 0.0, "point"),
        ([0.0, 0.0, 0.0], math.inf, "guess"),
        ([0.0, 0.0, 0.0], "soon", "guess"),
    ],
)
def test_bad_input_names_itself(point: object, guess: object, name: str) -> None:
    for seam in (StraightSeam([0, 0, 0], 0.0, SPEED), ArcSeam([0, 0, 0], 0.0, 0.2, SPEED)):
        with pytest.raises(ParameterError, match=f"^{name}="):
            seam.closest(point, guess)  # type: ignore[arg-type]
