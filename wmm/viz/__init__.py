"""The meshcat viewer: the robot, the floor, the seam, the trace and the error, live or as HTML.

meshcat is imported only when a viewer is made (``import wmm`` does not load it);
without it, the functions here raise :class:`MeshcatNotFound` with the command that
installs it.

- :class:`Viewer`: a scene of the robot through Pinocchio's ``MeshcatVisualizer``.
- :func:`show_replays`: simulation results on meshcat's timeline (:class:`Replay` for
  names and ghosts).
- :func:`export_html`: a self-contained HTML file that replays offline.
- :class:`ViewerServer`: the live server, on 127.0.0.1 only.
"""

from wmm.viz._backend import MeshcatNotFound, ViewerError
from wmm.viz.animation import Replay, show_replays
from wmm.viz.html import export_html
from wmm.viz.server import ViewerServer
from wmm.viz.viewer import Viewer

__all__ = [
    "MeshcatNotFound",
    "Replay",
    "Viewer",
    "ViewerError",
    "ViewerServer",
    "export_html",
    "show_replays",
]
