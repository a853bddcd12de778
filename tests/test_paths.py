"""Properties of the seams in wmm.paths: derivatives, constant speed, geometry, errors."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import wmm.paths
from wmm.exceptions import ParameterError
from wmm.paths import (
    ArcSeam,
    PolylineSeam,
    Seam,
    SplineSeam,
    StraightSeam,
    corner_seam,
)
from wmm.paths._cubic import evaluate_cubic, fit_cubic

SPEED = 0.1  # [m/s], the thesis's welding speed
RNG_SEED = 20240501


def _wavy_points() -> np.ndarray:
    """A 3D wavy seam with seeded jitter: 12 points over about 1 m."""
    rng = np.random.default_rng(RNG_SEED)
    x = np.linspace(0.0, 1.0, 12) + rng.uniform(-0.02, 0.02, 12)
    return np.column_stack([x, 0.1 * np.sin(4.0 * x), 0.05 + 0.01 * np.cos(3.0 * x)])


def _ellipse_points(n: int = 16) -> np.ndarray:
    angle = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.column_stack([0.4 * np.cos(angle), 0.25 * np.sin(angle), 0.02 * np.sin(2 * angle)])


SEAMS: dict[str, Callable[[], Seam]] = {
    "straight": lambda: StraightSeam([0.1, -0.2, 0.05], math.radians(30.0), SPEED),
    "straight-sloped": lambda: StraightSeam([0, 0, 0], 2.0, 0.05, slope=0.3, length=0.7),
    "arc-right": lambda: ArcSeam([0.0, 0.0, 0.1], 0.3, 0.15, SPEED),
    "arc-left": lambda: ArcSeam([1.0, 2.0, 0.0], -2.0, 0.4, 0.2, turn="left", angle=5.0),
    "spline": lambda: SplineSeam(_wavy_points(), SPEED),
    "spline-natural": lambda: SplineSeam(_wavy_points(), SPEED, end_condition="natural"),
    "spline-closed": lambda: SplineSeam(_ellipse_points(), SPEED, closed=True),
    "spline-3-points": lambda: SplineSeam([[0.0, 0.0, 0.0], [0.3, 0.1, 0.01], [0.5, 0.4, 0.0]], SPEED),
    "corner": lambda: corner_seam([0.0, 0.0, 0.1], 0.2, [0.5, 0.4, 0.3], 0.02, SPEED),
    "polyline-3d": lambda: PolylineSeam(
        [[0.0, 0.0, 0.0], [0.5, 0.0, 0.1], [0.6, 0.5, 0.1], [0.2, 0.8, 0.0]],
        SPEED,
        corner_radius=0.05,
    ),
}


@pytest.fixture(params=sorted(SEAMS), name="seam")
def seam_fixture(request: pytest.FixtureRequest) -> Seam:
    return SEAMS[request.param]()


def _horizon(seam: Seam) -> float:
    """A time span [s] to sample: the whole seam, or 30 s of an unbounded one."""
    return min(seam.duration, 30.0)


def _sample_times(seam: Seam, n: int = 40) -> np.ndarray:
    rng = np.random.default_rng(RNG_SEED)
    return np.sort(rng.uniform(0.01, 0.99, n)) * _horizon(seam)


def _central_difference(f: Callable[[np.ndarray], Any], t: np.ndarray, h: float) -> Any:
    return (f(t + h) - f(t - h)) / (2.0 * h)


def test_all_is_sorted_and_importable() -> None:
    assert wmm.paths.__all__ == sorted(wmm.paths.__all__)
    for name in wmm.paths.__all__:
        assert getattr(wmm.paths, name) is not None


def test_velocity_is_the_derivative_of_position(seam: Seam) -> None:
    t, h = _sample_times(seam), 1e-6 / seam.speed  # a step of 1 um along the seam
    ref = seam.reference(t)
    fd = _central_difference(lambda x: seam.reference(x).position, t, h)
    np.testing.assert_allclose(ref.velocity, fd, rtol=0.0, atol=1e-7 * seam.speed)
    fd_z = _central_difference(lambda x: seam.reference(x).position[:, 2], t, h)
    np.testing.assert_allclose(ref.vertical_rate, fd_z, rtol=0.0, atol=1e-7 * seam.speed)


def test_acceleration_is_the_derivative_of_velocity(seam: Seam) -> None:
    t, h = _sample_times(seam), 1e-6 / seam.speed
    fd = _central_difference(lambda x: seam.reference(x).velocity, t, h)
    scale = seam.speed**2 * (1.0 + np.max(np.abs(seam.reference(t).acceleration)))
    np.testing.assert_allclose(seam.reference(t).acceleration, fd, rtol=0.0, atol=1e-5 * scale)


def test_turn_rate_is_the_derivative_of_heading(seam: Seam) -> None:
    t, h = _sample_times(seam), 1e-6 / seam.speed
    ref = seam.reference(t)
    fd = _central_difference(lambda x: seam.reference(x).heading, t, h)
    np.testing.assert_allclose(ref.turn_rate, fd, rtol=0.0, atol=1e-6)
    fd_rate = _central_difference(lambda x: seam.reference(x).turn_rate, t, h)
    atol = 1e-5 * (1.0 + np.max(np.abs(ref.turn_acceleration)))
    np.testing.assert_allclose(ref.turn_acceleration, fd_rate, rtol=0.0, atol=atol)


def test_welding_speed_is_constant(seam: Seam) -> None:
    t = np.linspace(0.0, _horizon(seam), 2001)
    ref = seam.reference(t)
    np.testing.assert_allclose(np.linalg.norm(ref.velocity, axis=-1), seam.speed, rtol=1e-9)
    np.testing.assert_allclose(ref.speed, np.hypot(ref.velocity[:, 0], ref.velocity[:, 1]))
    np.testing.assert_allclose(ref.vertical_rate, ref.velocity[:, 2])
    np.testing.assert_allclose(ref.arc_length, seam.speed * t, rtol=1e-15, atol=1e-15)


def test_heading_follows_the_tangent_unwrapped(seam: Seam) -> None:
    t = np.linspace(0.0, _horizon(seam), 4001)
    ref = seam.reference(t)
    along_tangent = np.arctan2(ref.velocity[:, 1], ref.velocity[:, 0])
    np.testing.assert_allclose(np.cos(ref.heading - along_tangent), 1.0, atol=1e-12)
    heading = np.asarray(ref.heading)
    unwrapped = heading[0] + np.unwrap(along_tangent - heading[0])
    np.testing.assert_allclose(heading, unwrapped, atol=1e-9)


def test_vectorised_equals_scalar(seam: Seam) -> None:
    t = _sample_times(seam, 6).reshape(2, 3)
    ref = seam.reference(t)
    assert ref.position.shape == (2, 3, 3) and np.shape(ref.heading) == (2, 3)
    for index in np.ndindex(t.shape):
        one = seam.reference(float(t[index]))
        assert isinstance(one.heading, float) and one.position.shape == (3,)
        for name in ("position", "velocity", "acceleration", "heading", "speed", "turn_rate"):
            np.testing.assert_allclose(getattr(ref, name)[index], getattr(one, name), atol=1e-15)


def test_curvature_is_turn_rate_over_horizontal_speed(seam: Seam) -> None:
    t = _sample_times(seam)
    ref = seam.reference(t)
    np.testing.assert_allclose(seam.curvature(ref.arc_length), ref.turn_rate / ref.speed)


def test_project_recovers_the_arc_length(seam: Seam) -> None:
    s = seam.speed * _sample_times(seam, 10)
    if seam.length == math.inf:  # a full circle repeats: project answers on the first turn
        s = s[s < 2.0 * math.pi * getattr(seam, "radius", math.inf)]
    found = np.array([seam.project(p) for p in seam.point_at(s)])
    np.testing.assert_allclose(found, s, atol=1e-8)


def test_project_finds_the_closest_point(seam: Seam) -> None:
    rng = np.random.default_rng(RNG_SEED)
    grid = np.linspace(0.0, seam.speed * _horizon(seam), 20001)
    points = seam.point_at(grid)
    for p in points[rng.integers(0, grid.size, 5)] + rng.normal(0.0, 0.01, (5, 3)):
        distance = np.linalg.norm(seam.point_at(seam.project(p)) - p)
        assert distance <= np.min(np.linalg.norm(points - p, axis=1)) + 1e-12


def test_past_the_end_raises(seam: Seam) -> None:
    for bad in (-1e-3, math.nan, "soon"):
        with pytest.raises(ParameterError, match="^t="):
            seam.reference(bad)
    if seam.length < math.inf:
        seam.reference(seam.duration)  # the end itself is on the seam
        with pytest.raises(ParameterError, match=f"{seam.duration:.9g}"):
            seam.reference(np.array([0.0, seam.duration * 1.001]))
        with pytest.raises(ParameterError, match="^s="):
            seam.point_at(seam.length + 1e-6)


def test_straight_heading_is_constant() -> None:
    seam = StraightSeam([0, 0, 0], 2.0, 0.05, slope=0.3, length=0.7)
    ref = seam.reference(np.linspace(0.0, seam.duration, 11))
    np.testing.assert_allclose(ref.heading, 2.0)
    np.testing.assert_allclose(ref.turn_rate, 0.0)
    np.testing.assert_allclose(ref.speed, 0.05 * math.cos(0.3))
    np.testing.assert_allclose(ref.vertical_rate, 0.05 * math.sin(0.3))
    assert seam.duration == pytest.approx(0.7 / 0.05)
    assert StraightSeam([0, 0, 0], 0.0, SPEED).duration == math.inf


@pytest.mark.parametrize("turn, sign", [("right", -1.0), ("left", 1.0)])
def test_arc_is_a_circle_turning_the_right_way(turn: str, sign: float) -> None:
    radius = 0.15
    seam = ArcSeam([0.2, 0.1, 0.05], 0.7, radius, SPEED, turn=turn, angle=4.0)
    ref = seam.reference(np.linspace(0.0, seam.duration, 101))
    np.testing.assert_allclose(np.linalg.norm(ref.position - seam.centre, axis=1), radius)
    np.testing.assert_allclose(ref.position[:, 2], 0.05)
    np.testing.assert_allclose(ref.turn_rate, sign * SPEED / radius)
    np.testing.assert_allclose(seam.curvature(0.1), sign / radius)
    np.testing.assert_allclose(np.ptp(ref.heading), 4.0)
    np.testing.assert_allclose(np.diff(ref.heading), sign * 4.0 / 100)
    np.testing.assert_allclose(ref.position[0], [0.2, 0.1, 0.05])
    np.testing.assert_allclose(ref.velocity[0], SPEED * np.array([math.cos(0.7), math.sin(0.7), 0]))
    assert seam.length == pytest.approx(radius * 4.0)
    # seen from above, a right turn is clockwise: the centre lies to the right
    cross_z = np.cross(ref.velocity[0], seam.centre - ref.position[0])[2]
    assert np.sign(cross_z) == sign


def test_spline_passes_through_its_points() -> None:
    points = _wavy_points()
    seam = SplineSeam(points, SPEED)
    for p in points:
        np.testing.assert_allclose(seam.point_at(seam.project(p)), p, atol=1e-9)
    np.testing.assert_allclose(seam.point_at(0.0), points[0], atol=1e-15)
    np.testing.assert_allclose(seam.point_at(seam.length), points[-1], atol=1e-12)


WIGGLY = [[0.0, 0.0, 0.0], [0.3, 0.4, 0.0], [0.35, -0.3, 0.05], [0.9, 0.5, 0.1], [1.0, 0.0, 0.0]]


@pytest.mark.parametrize("points", [_wavy_points(), np.array(WIGGLY)], ids=["wavy", "wiggly"])
def test_spline_arc_length_is_accurate(points: np.ndarray) -> None:
    seam = SplineSeam(points, SPEED)

    def chords(n: int) -> float:
        corners = seam.point_at(np.linspace(0, seam.length, n + 1))
        return float(np.sum(np.linalg.norm(np.diff(corners, axis=0), axis=1)))

    # chord sums converge as 1/n^2: Richardson's extrapolation leaves O(1/n^4)
    extrapolated = (4.0 * chords(40000) - chords(20000)) / 3.0
    assert abs(extrapolated - seam.length) < 1e-11  # [m], the brief asks for 1e-9 m


@pytest.mark.parametrize("end_condition", ["not-a-knot", "natural", "periodic"])
def test_cubic_spline_is_c2_and_interpolates(end_condition: str) -> None:
    rng = np.random.default_rng(RNG_SEED)
    knots = np.cumsum(np.concatenate([[0.0], rng.uniform(0.1, 1.0, 7)]))
    values = rng.normal(size=(8, 2))
    if end_condition == "periodic":
        values[-1] = values[0]
    coefficients = fit_cubic(knots, values, end_condition)
    h = np.diff(knots)
    ends = evaluate_cubic(coefficients, np.arange(7), h)  # each segment at its right end
    starts = evaluate_cubic(coefficients, np.arange(7), np.zeros(7))
    np.testing.assert_allclose(starts[0], values[:-1], atol=1e-12)
    np.testing.assert_allclose(ends[0], values[1:], atol=1e-12)
    for k in (1, 2):  # first and second derivatives continuous at the inner knots
        np.testing.assert_allclose(ends[k][:-1], starts[k][1:], atol=1e-10)
    if end_condition == "natural":
        np.testing.assert_allclose([starts[2][0], ends[2][-1]], 0.0, atol=1e-12)
    if end_condition == "periodic":
        for k in (1, 2):
            np.testing.assert_allclose(ends[k][-1], starts[k][0], atol=1e-10)
    if end_condition == "not-a-knot":  # third derivative continuous at knots 1 and m - 1
        np.testing.assert_allclose(starts[3][0], starts[3][1], atol=1e-9)
        np.testing.assert_allclose(starts[3][-2], starts[3][-1], atol=1e-9)


def test_not_a_knot_reproduces_cubics() -> None:
    rng = np.random.default_rng(RNG_SEED)
    knots = np.sort(rng.uniform(0.0, 2.0, 6))
    cubic = rng.normal(size=(4, 3))  # three cubic polynomials, lowest power first
    values = np.polynomial.polynomial.polyval(knots, cubic).T
    coefficients = fit_cubic(knots, values, "not-a-knot")
    x = rng.uniform(knots[0], knots[-1], 50)
    segment = np.clip(np.searchsorted(knots, x) - 1, 0, 4)
    value = evaluate_cubic(coefficients, segment, x - knots[segment])[0]
    np.testing.assert_allclose(value, np.polynomial.polynomial.polyval(x, cubic).T, atol=1e-10)


def test_spline_of_collinear_points_is_the_line() -> None:
    points = np.array([[0.0, 0.0, 0.0], [0.1, 0.2, 0.02], [0.4, 0.8, 0.08], [0.5, 1.0, 0.1]])
    seam = SplineSeam(points, SPEED)
    assert seam.length == pytest.approx(np.linalg.norm(points[-1] - points[0]), abs=1e-12)
    line = StraightSeam(points[0], math.atan2(2.0, 1.0), SPEED, slope=math.atan2(0.1, math.sqrt(1.25)))
    t = np.linspace(0.0, seam.duration, 7)
    np.testing.assert_allclose(seam.reference(t).position, line.reference(t).position, atol=1e-12)
    two = SplineSeam(points[[0, -1]], SPEED)
    np.testing.assert_allclose(two.reference(t).velocity, line.reference(t).velocity, atol=1e-15)


def test_spline_is_c2_at_its_points() -> None:
    points = _wavy_points()
    seam = SplineSeam(points, SPEED)
    for p in points[1:-1]:
        s = seam.project(p)
        before, after = seam.reference(np.array([s - 1e-7, s + 1e-7]) / SPEED).acceleration
        np.testing.assert_allclose(before, after, atol=1e-6 * SPEED**2 * 100)


def test_natural_spline_is_straight_at_its_ends() -> None:
    seam = SplineSeam(_wavy_points(), SPEED, end_condition="natural")
    ends = seam.reference(np.array([0.0, seam.duration]))
    np.testing.assert_allclose(ends.acceleration, 0.0, atol=1e-12)


def test_closed_spline_joins_smoothly() -> None:
    seam = SplineSeam(_ellipse_points(), SPEED, closed=True)
    start, end = (seam.reference(t) for t in (0.0, seam.duration))
    np.testing.assert_allclose(end.position, start.position, atol=1e-12)
    np.testing.assert_allclose(end.velocity, start.velocity, atol=1e-12)
    np.testing.assert_allclose(end.acceleration, start.acceleration, atol=1e-9)
    assert end.heading - start.heading == pytest.approx(2.0 * math.pi)  # once round, left


def test_spline_of_a_circle_converges_to_it() -> None:
    radius = 0.3

    def errors(n: int) -> tuple[float, float]:
        angle = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        points = np.column_stack([radius * np.cos(angle), radius * np.sin(angle), np.zeros(n)])
        seam = SplineSeam(points, SPEED, closed=True)
        curvature = seam.curvature(np.linspace(0.0, seam.length, 101))
        return np.max(np.abs(curvature * radius - 1.0)), abs(seam.length / (2 * math.pi * radius) - 1)

    (curvature_32, length_32), (curvature_64, length_64) = errors(32), errors(64)
    assert 3.5 < curvature_32 / curvature_64 < 4.5  # curvature error O(h^2)
    assert 12.0 < length_32 / length_64 < 20.0  # length error O(h^4)


@pytest.mark.parametrize("turn, sign", [("left", 1.0), ("right", -1.0)])
@pytest.mark.parametrize("angle", [0.5 * math.pi, 0.3, 2.5])
def test_corner_is_c1_and_turns_by_its_angle(turn: str, sign: float, angle: float) -> None:
    radius, legs = 0.02, [0.5, 0.4, 0.3]
    seam = corner_seam([0.0, 0.0, 0.1], 0.2, legs, radius, SPEED, turn=turn, angle=angle)
    cut = radius * math.tan(0.5 * angle)  # each fillet starts this far before its vertex
    arc = radius * angle
    assert seam.length == pytest.approx(sum(legs) - 4.0 * cut + 2.0 * arc, abs=1e-12)
    joins = np.array([legs[0] - cut, legs[0] - cut + arc])
    joins = np.concatenate([joins, joins[-1] + legs[1] - 2 * cut + np.array([0.0, arc])])
    for s in joins:  # tangent continuous, curvature jumping between 0 and 1/radius
        before, after = seam.tangent_at(np.array([s - 1e-9, s + 1e-9]))
        np.testing.assert_allclose(before, after, atol=1e-7)
    np.testing.assert_allclose(seam.curvature(joins[:2].mean()), sign / radius)
    on_fillets = np.linspace(joins[0], joins[1], 7)[1:-1] / SPEED
    h = 1e-6 / SPEED
    ref = seam.reference(on_fillets)
    fd_heading = _central_difference(lambda x: seam.reference(x).heading, on_fillets, h)
    np.testing.assert_allclose(ref.turn_rate, fd_heading, rtol=1e-6)
    np.testing.assert_allclose(ref.turn_rate, sign * SPEED / radius)
    fd_position = _central_difference(lambda x: seam.reference(x).position, on_fillets, h)
    np.testing.assert_allclose(ref.velocity, fd_position, rtol=0.0, atol=1e-7 * SPEED)
    np.testing.assert_allclose(seam.curvature(0.5 * joins[0]), 0.0, atol=1e-12)
    ref = seam.reference(np.array([0.0, seam.duration]))
    np.testing.assert_allclose(ref.heading, [0.2, 0.2 + 2 * sign * angle], atol=1e-12)
    vertex = np.array([legs[0] * math.cos(0.2), legs[0] * math.sin(0.2), 0.1])
    miss = np.linalg.norm(seam.point_at(seam.project(vertex)) - vertex)
    assert miss == pytest.approx(radius * (1.0 / math.cos(0.5 * angle) - 1.0), rel=1e-9)


def test_replace_rebuilds_a_checked_seam(seam: Seam) -> None:
    faster = dataclasses.replace(seam, speed=2.0 * seam.speed)  # type: ignore[type-var]
    assert faster.length == pytest.approx(seam.length) and faster.speed == 2.0 * seam.speed
    t = _sample_times(faster, 5)
    np.testing.assert_allclose(faster.reference(t).position, seam.reference(2.0 * t).position)
    with pytest.raises(ParameterError, match="^speed="):
        dataclasses.replace(seam, speed=-1.0)  # type: ignore[type-var]


def test_seams_are_frozen() -> None:
    seam = StraightSeam([0, 0, 0], 0.0, SPEED)
    with pytest.raises(AttributeError):
        seam.speed = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        seam.start[0] = 1.0


GOOD = [[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.3, 0.3, 0.0]]
BAD_INPUTS: list[tuple[str, Callable[[], object]]] = [
    ("speed", lambda: StraightSeam([0, 0, 0], 0.0, 0.0)),
    ("speed", lambda: ArcSeam([0, 0, 0], 0.0, 0.1, -1.0)),
    ("speed", lambda: SplineSeam(GOOD, math.nan)),
    ("radius", lambda: ArcSeam([0, 0, 0], 0.0, 0.0, SPEED)),
    ("turn", lambda: ArcSeam([0, 0, 0], 0.0, 0.1, SPEED, turn="clockwise")),
    ("angle", lambda: ArcSeam([0, 0, 0], 0.0, 0.1, SPEED, angle=-1.0)),
    ("start", lambda: StraightSeam([0, 0], 0.0, SPEED)),
    ("start", lambda: StraightSeam([0, math.inf, 0], 0.0, SPEED)),
    ("heading", lambda: StraightSeam([0, 0, 0], math.nan, SPEED)),
    ("slope", lambda: StraightSeam([0, 0, 0], 0.0, SPEED, slope=0.5 * math.pi)),
    ("length", lambda: StraightSeam([0, 0, 0], 0.0, SPEED, length=-1.0)),
    ("points", lambda: SplineSeam([[0, 0, 0]], SPEED)),
    ("points", lambda: SplineSeam(GOOD[:2], SPEED, closed=True)),
    ("points", lambda: SplineSeam(np.zeros((4, 2)), SPEED)),
    ("points[1]", lambda: SplineSeam([GOOD[0], [0.0, math.nan, 0.0], GOOD[2]], SPEED)),
    ("points[2]", lambda: SplineSeam([GOOD[0], GOOD[1], GOOD[1], GOOD[2]], SPEED)),
    ("points[3]", lambda: SplineSeam(GOOD + [GOOD[0]], SPEED, closed=True)),
    ("points", lambda: SplineSeam([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], SPEED)),
    ("end_condition", lambda: SplineSeam(GOOD, SPEED, end_condition="clamped")),
    ("end_condition", lambda: SplineSeam(GOOD, SPEED, closed=True, end_condition="natural")),
    ("corner_radius", lambda: PolylineSeam(GOOD, SPEED, corner_radius=0.0)),
    ("corner_radius", lambda: PolylineSeam(GOOD, SPEED, corner_radius=0.31)),
    ("points[1]", lambda: PolylineSeam(GOOD[:2] + [[0, 0, 0]], SPEED, corner_radius=0.01)),
    ("points[1]", lambda: PolylineSeam([[0, 0, 0], [0, 0, 1]], SPEED, corner_radius=0.01)),
    ("legs", lambda: corner_seam([0, 0, 0], 0.0, [], 0.02, SPEED)),
    ("legs[1]", lambda: corner_seam([0, 0, 0], 0.0, [0.5, 0.0], 0.02, SPEED)),
    ("turn", lambda: corner_seam([0, 0, 0], 0.0, [0.5, 0.5], 0.02, SPEED, turn="up")),
    ("angle", lambda: corner_seam([0, 0, 0], 0.0, [0.5, 0.5], 0.02, SPEED, angle=math.pi)),
]


@pytest.mark.parametrize("name, build", BAD_INPUTS, ids=[name for name, _ in BAD_INPUTS])
def test_bad_input_raises_naming_it(name: str, build: Callable[[], object]) -> None:
    with pytest.raises(ParameterError) as caught:
        build()
    assert caught.value.name == name
    assert str(caught.value).startswith(f"{name}=") and "expected" in str(caught.value)
