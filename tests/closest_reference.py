"""Frozen copies of the weld metrics' closest-point search and of the weld stage's rows, as they were.

Kept only for tests/test_paths_closest.py and tests/test_weld_fast.py, which check that
:meth:`wmm.paths.Seam.closest` (closed forms on straight seams and arcs, the generic
Newton search in floats elsewhere) and the weld stage built on it give the old
answers, to round-off. Do not edit it: it is the record of the old behaviour
(numpy Newton steps on one point at a time through ``seam._geometry``, every row's
metrics taken during the run).
"""

# ruff: noqa

from __future__ import annotations

import numpy as np

from wmm.paths.closest import SeamPoint
from wmm.paths.seam import Seam, SeamGeometry


def closest_geometry(seam: Seam, point: np.ndarray, guess: float) -> tuple[float, SeamGeometry]:
    """The arc length [m] of the seam point closest to ``point``, by Newton steps from ``guess``, and the geometry there."""
    s = min(max(guess, 0.0), seam.length)
    px, py, pz = (float(x) for x in point)
    for _ in range(50):
        g = seam._geometry(np.array([s]))
        (cx, cy, cz), (tx, ty, tz), (rx, ry, rz) = g.position[0], g.tangent[0], g.tangent_rate[0]
        ox, oy, oz = cx - px, cy - py, cz - pz
        slope = 1.0 + ox * rx + oy * ry + oz * rz
        if slope <= 0.0:
            s = seam.project(point)
            return s, seam._geometry(np.array([s]))
        new = min(max(s - (ox * tx + oy * ty + oz * tz) / slope, 0.0), seam.length)
        if new == s:
            return s, g
        step = new - s
        if abs(step) < 1e-9:  # the answer to curvature x 1e-18 m: move the geometry there to first order
            tangent = g.tangent + step * g.tangent_rate
            tangent /= np.linalg.norm(tangent)
            moved = SeamGeometry(
                g.position + step * g.tangent, tangent, g.tangent_rate, g.tangent_rate2, g.heading
            )
            return new, moved
        s = new
    return s, seam._geometry(np.array([s]))


def slow_closest(seam: Seam, point: object, guess: float = 0.0) -> SeamPoint:
    """:func:`closest_geometry` shaped as :meth:`wmm.paths.Seam.closest`'s answer (to patch it in)."""
    s, g = closest_geometry(seam, np.asarray(point, dtype=float), float(guess))
    return SeamPoint(
        float(s),
        tuple(g.position[0].tolist()),
        tuple(g.tangent[0].tolist()),
        tuple(g.tangent_rate[0].tolist()),
    )


def slow_weld_stage(procedure: object, *, planned_duration: float | None = None) -> object:
    """The weld stage as it was: every row's metrics during the run, the closest point by :func:`closest_geometry`."""
    import math
    from bisect import bisect_left

    from wmm.sim.stages.weld import WeldStage
    from wmm.weld.metrics import sample_metrics

    class SlowWeldStage(WeldStage):
        def reset(self, truth, belief):
            super().reset(truth, belief)
            self._old_cache = None

        def row(self):
            truth = self._truth
            ctwd, lateral, work, travel, speed = self._metrics(truth, with_speed=True)
            self._s = self._s_now
            if self._times and math.isfinite(speed):
                self._ds = max(speed, 0.0) * max(truth.record_time - self._times[-1], 0.0)
            t = truth.record_time
            heat = self._old_heat_input(t, speed)
            if self.arc_on_time is not None and self.procedure.weave.active:
                lateral -= float(self.procedure.weave.offset(t - self.arc_on_time))
            self._speed_ok = self._in_band("travel_speed", speed) and self._in_band("heat_input", heat)
            return (self._s, ctwd, lateral, work, travel, speed, heat)

        def _metrics(self, truth, *, with_speed):
            state = truth.state
            rotation, tip = state.torch_views()
            if self._old_cache is not None and np.array_equal(self._old_cache[0], state.q):
                s, g = self._old_cache[1], self._old_cache[2]
            else:
                s, g = closest_geometry(truth.seam, tip, self._s + self._ds)
                self._old_cache = (state.q.copy(), s, g)
            self._s_now = s
            velocity = None
            if with_speed:
                jacobian = state.jacobian()
                velocity = tuple((jacobian[:3] @ truth.velocity).tolist())
            return sample_metrics(
                tuple(tip.tolist()),
                tuple(rotation[:, 2].tolist()),
                velocity,
                tuple(g.position[0].tolist()),
                tuple(g.tangent[0].tolist()),
                tuple(g.tangent_rate[0].tolist()),
                torch_side=self._side,
            )

        def _old_heat_input(self, t, speed):
            times, speeds, integral = self._times, self._speeds, self._integral
            if times and t <= times[-1]:
                times.pop(), speeds.pop(), integral.pop()
            integral.append(integral[-1] + 0.5 * (speed + speeds[-1]) * (t - times[-1]) if times else 0.0)
            times.append(t)
            speeds.append(speed)
            start = max(t - self.procedure.heat_input_window, times[0])
            span = t - start
            if span <= 0.0:
                mean = speed
            else:
                k = max(bisect_left(times, start), 1)
                weight = (start - times[k - 1]) / (times[k] - times[k - 1])
                before = integral[k - 1] + weight * (integral[k] - integral[k - 1])
                mean = (integral[-1] - before) / span
            return self._power / mean if mean > 0.0 else math.inf

    return SlowWeldStage(procedure, planned_duration=planned_duration)
