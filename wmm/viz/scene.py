"""What the viewer draws besides the robot: the terrain, the seam, the reference point, the trace, the error.

Each function returns a meshcat object (geometry and material) ready for
``set_object``; none sends anything. Colours stay clear of the robot's own
(orange platform, blue arm, red torch) so that each reads at a glance.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from wmm.exceptions import ParameterError, check_positive
from wmm.viz._backend import import_meshcat

TERRAIN_COLOR = 0xB8B8B0  # light grey
SEAM_COLOR = 0x1A1A1A  # near black
TRACE_COLOR = 0xCC00CC  # magenta
REFERENCE_COLOR = 0x00A040  # green
ERROR_COLOR = 0xE0C000  # yellow

HeightFunction = Callable[[np.ndarray], Any]


def _height_function(profile: object) -> HeightFunction:
    """``profile.height`` (a wmm terrain profile) or the callable itself."""
    height = getattr(profile, "height", profile)
    if not callable(height):
        raise ParameterError("terrain", profile, "None, a callable f(s) [m] or an object with height(s)")
    return height


def _points(name: str, points: object) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3 or len(array) < 1 or not np.all(np.isfinite(array)):
        raise ParameterError(name, f"array of shape {array.shape}", "finite points of shape (n, 3) [m]")
    return array


def terrain_surface(
    profile: object = None,
    *,
    path_xy: np.ndarray | None = None,
    width: float = 1.0,
    margin: float = 0.5,
    step: float = 0.02,
) -> Any:
    """The floor: a flat plane, or a height field ``f(s)`` laid along the platform's path.

    Args:
        profile: None for flat ground at z = 0; else the floor height over the travelled
            distance, a callable ``f(s)`` [m] of s [m] or an object with ``height(s)`` (a
            :class:`~wmm.terrain.profile.TerrainProfile`, vectorised).
        path_xy: world (x, y) of the platform centre C along the run [m], shape (n, 2);
            s is the distance travelled along it. None: a single point at the origin.
        width: width of the height-field strip across the path [m].
        margin: extra flat ground around the path [m], and strip length before and after it.
        step: spacing of the height field's samples along the path [m].

    Returns:
        A meshcat ``Mesh`` (a triangulated surface in world coordinates).
    """
    meshcat = import_meshcat()
    geometry = meshcat.geometry
    width, margin, step = (
        check_positive(n, v) for n, v in (("width", width), ("margin", margin), ("step", step))
    )
    path = np.zeros((1, 2)) if path_xy is None else np.asarray(path_xy, dtype=float).reshape(-1, 2)
    if profile is None:
        border = 4 * margin + width / 2  # flat ground reaches further
        low, high = path.min(axis=0) - border, path.max(axis=0) + border
        vertices = np.array(
            [[low[0], low[1], 0], [high[0], low[1], 0], [high[0], high[1], 0], [low[0], high[1], 0]]
        )
        faces = np.array([[0, 1, 2], [0, 2, 3]])
    else:
        vertices, faces = _strip(_height_function(profile), path, width, margin, step)
    material = geometry.MeshLambertMaterial(color=TERRAIN_COLOR)
    return geometry.Mesh(geometry.TriangularMeshGeometry(vertices, faces), material)


def _strip(
    height: HeightFunction, path: np.ndarray, width: float, margin: float, step: float
) -> tuple[np.ndarray, np.ndarray]:
    """A strip of quads along ``path``, its height f(s) constant across it."""
    segments = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate(([True], segments > 1e-9))
    path = path[keep]
    if len(path) < 2:  # no motion: a strip along the world x axis
        path = np.vstack((path[0] - (margin, 0.0), path[0] + (margin, 0.0)))
        s_path = np.array([-margin, margin])
    else:
        s_path = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
        start_dir = (path[1] - path[0]) / np.linalg.norm(path[1] - path[0])
        end_dir = (path[-1] - path[-2]) / np.linalg.norm(path[-1] - path[-2])
        path = np.vstack((path[0] - margin * start_dir, path, path[-1] + margin * end_dir))
        s_path = np.concatenate(([-margin], s_path, [s_path[-1] + margin]))
    s = np.arange(s_path[0], s_path[-1] + step / 2, step)
    centre = np.column_stack([np.interp(s, s_path, path[:, k]) for k in range(2)])
    tangent = np.gradient(centre, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    normal = np.column_stack((-tangent[:, 1], tangent[:, 0]))
    z = np.asarray(height(s), dtype=float).reshape(-1) * np.ones(len(s))
    left, right = centre + normal * width / 2, centre - normal * width / 2
    vertices = np.vstack((np.column_stack((left, z)), np.column_stack((right, z))))
    n = len(s)
    k = np.arange(n - 1)
    faces = np.vstack((np.column_stack((k, k + n, k + 1)), np.column_stack((k + 1, k + n, k + n + 1))))
    return vertices, faces


def polyline(points: np.ndarray, color: int) -> Any:
    """A line through ``points`` (shape (n, 3), world [m]) in ``color`` (0xRRGGBB)."""
    geometry = import_meshcat().geometry
    array = _points("points", points).astype(np.float32)
    return geometry.Line(geometry.PointsGeometry(array.T), geometry.LineBasicMaterial(color=color))


def seam_line(points: np.ndarray) -> Any:
    """The seam, through its reference points (shape (n, 3), world [m])."""
    return polyline(points, SEAM_COLOR)


def trace_chunks(points: np.ndarray, *, chunk: int) -> list[tuple[int, Any]]:
    """The torch's trace cut into lines of ``chunk`` samples that the animation reveals in turn.

    Args:
        points: torch tip positions at successive frames, shape (n, 3), world [m].
        chunk: samples per line (consecutive lines share an end point).

    Returns:
        (index of the last sample of the line, the line), in order.
    """
    array = _points("points", points)
    if chunk < 1:
        raise ParameterError("chunk", chunk, "an integer >= 1")
    out = []
    for first in range(0, max(len(array) - 1, 1), chunk):
        last = min(first + chunk, len(array) - 1)
        out.append((last, polyline(array[first : last + 1], TRACE_COLOR)))
    return out


def reference_marker(radius: float = 0.008) -> Any:
    """The reference point on the seam: a small sphere [m] centred on its node's origin."""
    geometry = import_meshcat().geometry
    return geometry.Mesh(
        geometry.Sphere(check_positive("radius", radius)), geometry.MeshLambertMaterial(color=REFERENCE_COLOR)
    )


def error_segment() -> Any:
    """The error vector: a unit segment along its node's x axis, placed and scaled by the animation."""
    geometry = import_meshcat().geometry
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], dtype=np.float32).T
    return geometry.LineSegments(
        geometry.PointsGeometry(points), geometry.LineBasicMaterial(color=ERROR_COLOR)
    )
