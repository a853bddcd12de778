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
    deviation_closest,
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


@pytest.mark.parametrize("name", ["arc-left", "arc-right", "straight", "straight-sloped"])
def test_closest_all_follows_the_points_as_closest_does(name: str) -> None:
    seam = SEAMS[name]()
    rng = np.random.default_rng(11)
    top = min(seam.length, HORIZON)
    s = np.linspace(-0.03, top + 0.03, 400)  # a torch's path: along the seam, past both ends, jittered
    points = seam.point_at(np.clip(s, 0.0, top)) + rng.normal(0.0, 0.003, (s.size, 3))
    found = seam.closest_all(points, 0.01)
    assert found is not None
    last = 0.01
    for k, point in enumerate(points):
        here = seam.closest(point, last)
        last = here.s
        assert abs(found.s[k] - here.s) <= 1e-12 * max(1.0, abs(here.s))
        for a, b in zip(found[1:], here[1:], strict=True):
            np.testing.assert_allclose(a[k], b, rtol=0.0, atol=1e-12)
    if seam.length == math.inf and isinstance(seam, ArcSeam):
        assert found.s[-1] > 2.0 * math.pi * seam.radius  # laps counted, as closest counts them


def test_closest_all_declines_where_only_the_search_knows() -> None:
    arc = ArcSeam([0.0, 0.0, 0.0], 0.0, 0.2, SPEED, turn="left")
    jump = arc.point_at(np.array([0.1, 0.1 + 0.2 * 2.0]))  # two radians apart: beyond the closed form's reach
    assert arc.closest_all(jump, 0.1) is None
    assert arc.closest_all([list(arc.centre)], 0.0) is None  # right above the centre
    assert corner_seam([0.0, 0.0, 0.1], 0.2, [0.5, 0.4], 0.02, SPEED).closest_all([[0.1, 0.0, 0.1]]) is None
    with pytest.raises(ParameterError, match="^points="):
        StraightSeam([0, 0, 0], 0.0, SPEED).closest_all([[0.0, math.nan, 0.0]])


def _fitup(drawing: Seam) -> DeviatedSeam:
    fitup = parse_seam_deviation("fitup:class=F,seed=3,length=2").profile
    return DeviatedSeam(drawing, horizontal=fitup, vertical=fitup, extent=1.4)


DEVIATED: dict[str, Callable[[], DeviatedSeam]] = {
    "sine-line": _deviated_line,
    "sine-arc": _deviated_arc,
    "fitup-line": lambda: _fitup(StraightSeam([0.0, 0.3, 0.1], -0.7, SPEED, length=2.0)),
    "fitup-arc": lambda: _fitup(ArcSeam([0.5, 0.0, 0.0], 1.0, 0.25, SPEED, turn="left")),  # endless
}
DEVIATED_PATH = 60  # points along a torch's path (each followed one by one too: slow)


@pytest.mark.parametrize("name", sorted(DEVIATED))
def test_closest_all_on_a_deviated_seam_is_closest_followed_point_by_point(name: str) -> None:
    # the same roots of (c(s) - p) . t(s) as the one-by-one search: agreement to 1e-10 m
    # promised (the round-off of the arc-length table's inversion), 1e-12 m seen
    seam = DEVIATED[name]()
    rng = np.random.default_rng(5)
    s = np.linspace(0.0, seam.length, DEVIATED_PATH)
    path = seam.point_at(s) + rng.normal(0.0, 0.003, (s.size, 3))
    ends = seam._geometry(np.array([0.0, seam.length]))
    before, after = ends.position + np.array([[-0.02], [0.02]]) * ends.tangent  # 2 cm past each end
    points = np.vstack([before, path, after])
    found = seam.closest_all(points, 0.01)
    assert found is not None
    assert found.s[0] == 0.0 and found.s[-1] == seam.length
    # the one-by-one search leaves the curvature vector where its last (< 1e-9 m) step
    # started, this one where its last (< 1e-12 m) step did: off by the step x |dt'/ds|
    exact = seam._geometry(found.s)
    rate2 = np.linalg.norm(exact.tangent_rate2, axis=1)
    assert np.all(np.linalg.norm(found.tangent_rate - exact.tangent_rate, axis=1) <= 1e-12 * (1.0 + rate2))
    last = 0.01
    for k, point in enumerate(points):
        here = seam.closest(point, last)
        last = here.s
        assert abs(found.s[k] - here.s) <= 1e-12, (k, found.s[k], here.s)
        np.testing.assert_allclose(found.position[k], here.position, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(found.tangent[k], here.tangent, rtol=0.0, atol=1e-12)
        off = np.linalg.norm(found.tangent_rate[k] - np.array(here.tangent_rate))
        assert off <= 1e-9 * rate2[k] + 1e-12
    inside = (found.s > 0.0) & (found.s < seam.length)  # there the offset is normal to the seam
    normal = np.einsum("ij,ij->i", found.position - points, found.tangent)
    assert inside.sum() >= DEVIATED_PATH - 2 and np.abs(normal[inside]).max() < 1e-12


def test_closest_all_on_a_deviated_seam_declines_as_its_drawing_does(monkeypatch: pytest.MonkeyPatch) -> None:
    drawing = corner_seam([0.0, 0.0, 0.1], 0.2, [0.5, 0.4], 0.02, SPEED)  # no closed form
    seam = DeviatedSeam(drawing, horizontal=parse_seam_deviation("sine:amplitude=0.003,period=0.3").profile)
    assert seam.closest_all(seam.point_at(np.array([0.1, 0.2])), 0.1) is None
    arc = _deviated_arc()
    centre = list(arc.nominal.centre)  # right above the drawing's centre: the drawing declines
    assert arc.closest_all([centre], 0.0) is None
    path = arc.point_at(np.array([0.2, 0.3])) + 0.002
    assert arc.closest_all(path, 0.2) is not None
    monkeypatch.setattr(deviation_closest, "MAX_STEPS", 1)  # one step from the drawing's: not converged
    assert arc.closest_all(path, 0.2) is None
    with pytest.raises(ParameterError, match="^points="):
        arc.closest_all([[0.0, math.inf, 0.0]])
    assert arc.closest_all(np.empty((0, 3))).s.size == 0
