"""A seam sampled densely for the sensors' fast look-ups: :class:`SampledSeam`.

A sensor asks, every control period, where a seam crosses a line or which seam point
is closest to a measured one. Newton's method on a seam's exact geometry costs tens of
microseconds a step; a table of points every 0.5 mm, searched from the last answer
and interpolated linearly, costs a few, and is exact to the chord's sagitta
h^2 kappa / 8: 0.2 um on the 150 mm arc. The table covers the seam's parameter (the
drawing's arc length u for a :class:`~wmm.paths.DeviatedSeam`, the arc length s
otherwise) and grows by chunks as the look-ups move along a seam without end.
"""

from __future__ import annotations

import math

import numpy as np

from wmm.exceptions import check_positive
from wmm.paths.deviation import DeviatedSeam, Frame, drawing_frame, seam_frame, tangent_rate3
from wmm.paths.displaced_point import FRAME_SIZE
from wmm.paths.frames import Vec, components, stacked
from wmm.paths.seam import FloatArray, Seam

STEP = 5e-4  # [m] between samples
CHUNK = 1.0  # [m] of parameter added at a time
_DERIVATIVES = [2, 3, 5, 6, 7, 9, 10, 11]  # the derivatives' rows in a drawing's frame


class SampledSeam:
    """Points of ``seam`` every ``step`` of its parameter, with its frame (T, N, U) and features.

    Attributes:
        seam: the seam sampled.
        step: spacing of the samples [m of parameter].
        end: the parameter's end [m] (``math.inf`` for a seam without end).
        straight: for a seam that is not deviated, whether its frame (:meth:`frame_at`)
            is the same in every sample so far but for the position, its derivatives
            zero (a straight seam).
    """

    def __init__(self, seam: Seam, *, step: float = STEP, chunk: float = CHUNK) -> None:
        self.seam = seam
        self.step = check_positive("step", step)
        self._chunk = max(check_positive("chunk", chunk), 4.0 * step)
        self._deviated = isinstance(seam, DeviatedSeam)
        self.end = seam.extent if isinstance(seam, DeviatedSeam) else seam.length
        self.parameters: FloatArray = np.empty(0)
        self.positions: FloatArray = np.empty((0, 3))
        self.tangents: FloatArray = np.empty((0, 3))
        self.normals: FloatArray = np.empty((0, 3))
        self.ups: FloatArray = np.empty((0, 3))
        self.visible = np.empty(0, dtype=bool)
        self.tack: FloatArray = np.empty(0)
        self.frames: FloatArray = np.empty((0, 12, 3))  # a drawing's Frame (deviation.drawing_frame)
        self._frame_buffer: FloatArray = self.frames  # frames is its first rows
        self.headings: FloatArray = np.empty(0)
        # the samples again for the per-period look-ups: flat lists of floats (3 a sample for vectors)
        self._points: list[float] = []
        self._tangents: list[float] = []
        self._normals: list[float] = []
        self._ups: list[float] = []
        self._values: list[float] = []
        self._visible: list[bool] = []
        self._tack: list[float] = []
        self._flat_frames: FloatArray = np.empty((0, FRAME_SIZE))
        self._headings: list[float] = []
        self.straight = not self._deviated  # no derivative of the frame in any sample so far
        self._constant: list[float] = []
        self._extend(0.0)

    @property
    def size(self) -> int:
        """Number of samples so far."""
        return int(self.parameters.size)

    def _extend(self, upto: float) -> bool:
        """Sample up to parameter ``upto`` [m] (or the end); False when nothing could be added."""
        added = False
        while self.size == 0 or (self.parameters[-1] < min(upto, self.end) - 1e-15):
            first = self.size
            top = min((first + round(self._chunk / self.step)) * self.step, self.end)
            count = int(math.floor(top / self.step + 1e-9)) + 1 - first
            new = np.asarray((first + np.arange(max(count, 0))) * self.step, dtype=float)
            if new.size and new[-1] < top - 1e-12:
                new = np.append(new, top)
            if self.size and new.size and new[0] <= self.parameters[-1]:
                new = new[new > self.parameters[-1] + 1e-15]
            if new.size == 0:
                break
            self._append(new)
            added = True
        return added

    def _append(self, parameters: FloatArray) -> None:
        seam = self.seam
        if isinstance(seam, DeviatedSeam):
            g = seam.nominal._geometry(parameters)
            positions = seam.curve(parameters)[0]
            visible, tack = seam.visible(parameters), seam.tack_height(parameters)
        else:
            g = seam._geometry(parameters)
            positions = g.position
            visible, tack = np.ones(parameters.size, dtype=bool), np.zeros(parameters.size)
            drawing = (components(g.position), components(g.tangent), components(g.tangent_rate),
                       components(g.tangent_rate2), components(tangent_rate3(seam, parameters)))  # fmt: skip
            frames = np.stack([stacked(v) for v in drawing_frame(drawing, np)], axis=1)  # (n, 12, 3)
            size, count = self.frames.shape[0], frames.shape[0]
            if size + count > self._frame_buffer.shape[0]:  # room for twice as many: no copy a chunk
                buffer = np.empty((2 * (size + count), 12, 3))
                buffer[:size] = self.frames
                self._frame_buffer = buffer
            self._frame_buffer[size : size + count] = frames
            self.frames = self._frame_buffer[: size + count]
            self.headings = np.concatenate([self.headings, g.heading])
            self._flat_frames = self.frames.reshape(-1, FRAME_SIZE)
            first = self._flat_frames[0, 3:]
            self.straight = self.straight and not np.any(frames[:, _DERIVATIVES])
            self.straight = self.straight and bool(np.all(frames.reshape(-1, FRAME_SIZE)[:, 3:] == first))
            self._constant = first.tolist()  # the frame but for the position, when straight
            self._headings += g.heading.tolist()
        normals, ups = seam_frame(g)
        self.parameters = np.concatenate([self.parameters, parameters])
        self.positions = np.vstack([self.positions, positions])
        self.tangents = np.vstack([self.tangents, g.tangent])  # the drawing's, for a deviated seam
        self.normals = np.vstack([self.normals, normals])
        self.ups = np.vstack([self.ups, ups])
        self.visible = np.concatenate([self.visible, visible])
        self.tack = np.concatenate([self.tack, tack])
        self._points += positions.reshape(-1).tolist()  # plain floats for the scalar look-ups, x y z x ...
        self._tangents += g.tangent.reshape(-1).tolist()
        self._normals += normals.reshape(-1).tolist()
        self._ups += ups.reshape(-1).tolist()
        self._values += parameters.tolist()
        self._visible += visible.tolist()
        self._tack += tack.tolist()

    def index_near(self, parameter: float) -> int:
        """Index of the sample at or before ``parameter`` [m], sampling further if needed."""
        if parameter > self._values[-1]:
            self._extend(parameter + self.step)
        return min(max(int(parameter / self.step), 0), len(self._values) - 2)

    def crossing(self, centre: Vec, direction: Vec | None, guess: int) -> tuple[float, int]:
        """Where the seam crosses the plane through ``centre`` normal to ``direction``.

        With ``direction`` None the plane is normal to the seam's own (drawing's)
        tangent: the closest point of the seam to ``centre`` (a projection).

        Args:
            centre: a point (3,) [m].
            direction: the plane's unit normal (3,), or None.
            guess: index of a sample near the answer (the last answer).

        Returns:
            The parameter [m] (interpolated linearly between samples) and the index of
            the sample before it. At an end of the seam, the end.
        """
        xs, values = self._points, self._values  # extended in place by _extend
        cx, cy, cz = centre
        j = min(max(int(guess), 0), len(values) - 2)
        i = 3 * j  # sample k is xs[3 k : 3 k + 3]
        # f(k), the signed distance of sample k from the plane, as (x_k - centre) . n_k with
        # n_k the sample's tangent (a projection) or the plane's normal: the two loops alike
        if direction is None:
            ns = self._tangents
            f0 = (xs[i] - cx) * ns[i] + (xs[i + 1] - cy) * ns[i + 1] + (xs[i + 2] - cz) * ns[i + 2]
            i += 3
            f1 = (xs[i] - cx) * ns[i] + (xs[i + 1] - cy) * ns[i + 1] + (xs[i + 2] - cz) * ns[i + 2]
            for _ in range(100000):
                if f0 > 0.0 and j > 0:  # the crossing is behind sample j
                    j -= 1
                    i = 3 * j
                    f0, f1 = (
                        (xs[i] - cx) * ns[i] + (xs[i + 1] - cy) * ns[i + 1] + (xs[i + 2] - cz) * ns[i + 2],
                        f0,
                    )
                elif f1 < 0.0:  # beyond sample j + 1
                    if j + 2 >= len(values) and not self._extend(values[-1] + self._chunk):
                        return float(values[-1]), len(values) - 2
                    j += 1
                    i = 3 * j + 3
                    f0, f1 = (
                        f1,
                        (xs[i] - cx) * ns[i] + (xs[i + 1] - cy) * ns[i + 1] + (xs[i + 2] - cz) * ns[i + 2],
                    )
                else:
                    break
        else:
            nx, ny, nz = direction
            f0 = (xs[i] - cx) * nx + (xs[i + 1] - cy) * ny + (xs[i + 2] - cz) * nz
            i += 3
            f1 = (xs[i] - cx) * nx + (xs[i + 1] - cy) * ny + (xs[i + 2] - cz) * nz
            for _ in range(100000):
                if f0 > 0.0 and j > 0:
                    j -= 1
                    i = 3 * j
                    f0, f1 = (xs[i] - cx) * nx + (xs[i + 1] - cy) * ny + (xs[i + 2] - cz) * nz, f0
                elif f1 < 0.0:
                    if j + 2 >= len(values) and not self._extend(values[-1] + self._chunk):
                        return float(values[-1]), len(values) - 2
                    j += 1
                    i = 3 * j + 3
                    f0, f1 = f1, (xs[i] - cx) * nx + (xs[i + 1] - cy) * ny + (xs[i + 2] - cz) * nz
                else:
                    break
        if f0 > 0.0:  # before the start
            return float(values[0]), 0
        fraction = f0 / (f0 - f1) if f0 != f1 else 0.0
        p0, p1 = values[j], values[j + 1]
        return float(p0 + fraction * (p1 - p0)), j

    def interpolate(self, parameter: float, index: int) -> tuple[Vec, Vec, Vec]:
        """Position, N and U (float triples) at ``parameter`` [m], from samples index and index + 1."""
        p0, p1 = self._values[index], self._values[index + 1]
        w = (parameter - p0) / (p1 - p0)
        i = 3 * index
        return _lerp(self._points, i, w), _lerp(self._normals, i, w), _lerp(self._ups, i, w)

    def position_at(self, parameter: float, index: int) -> Vec:
        """The position of :meth:`interpolate` alone."""
        p0, p1 = self._values[index], self._values[index + 1]
        w = (parameter - p0) / (p1 - p0)
        points, i = self._points, 3 * index
        x, y, z = points[i], points[i + 1], points[i + 2]
        return x + w * (points[i + 3] - x), y + w * (points[i + 4] - y), z + w * (points[i + 5] - z)

    def features(self, parameter: float, index: int) -> tuple[bool, float]:
        """Whether the groove is visible, and the tack's height [m], at ``parameter`` (nearer sample)."""
        p0 = self._values[index]
        k = index if parameter - p0 < 0.5 * self.step else index + 1
        return self._visible[k], self._tack[k]

    def frame_at(self, parameter: float, index: int) -> tuple[Frame, float]:
        """A drawing's moving frame (float triples, see ``drawing_frame``) and heading [rad] at ``parameter``.

        Interpolated linearly from the samples ``index`` and ``index + 1`` (errors of
        h^2 / 8 times the next derivative: 3e-8 relative on the 150 mm arc).
        """
        p0, p1 = self.parameters[index], self.parameters[index + 1]
        w = (parameter - p0) / (p1 - p0)
        a, b = self.frames[index], self.frames[index + 1]
        rows = (a + w * (b - a)).tolist()
        heading = self.headings[index] + w * (self.headings[index + 1] - self.headings[index])
        frame = tuple((row[0], row[1], row[2]) for row in rows)
        return frame, float(heading)  # type: ignore[return-value]

    def flat_frame_at(self, parameter: float, index: int) -> tuple[list[float], float]:
        """:meth:`frame_at` as one flat list of floats (the vectors one after the other), faster."""
        p0, p1 = self._values[index], self._values[index + 1]
        w = (parameter - p0) / (p1 - p0)
        h0, h1 = self._headings[index], self._headings[index + 1]
        if self.straight:  # the rest of the frame is the same in both samples: x + w (x - x) = x
            return [*_lerp(self._points, 3 * index, w), *self._constant], h0 + w * (h1 - h0)
        a = self._flat_frames[index]
        return (a + w * (self._flat_frames[index + 1] - a)).tolist(), h0 + w * (h1 - h0)


def _lerp(values: list[float], i: int, w: float) -> Vec:
    """The vector at flat offset i, moved a fraction w towards the next sample's (offset i + 3)."""
    x, y, z = values[i], values[i + 1], values[i + 2]
    return x + w * (values[i + 3] - x), y + w * (values[i + 4] - y), z + w * (values[i + 5] - z)
