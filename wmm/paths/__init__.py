"""Weld seams: curves in the world frame, welded at constant speed.

Every seam is a :class:`Seam`; :meth:`Seam.reference` gives the controller's
reference (position, velocity, heading phi_r, horizontal speed v_r, turn rate w_r,
...) at any time, vectorised. Exact seams: :class:`StraightSeam`, :class:`ArcSeam`,
:class:`PolylineSeam` (straight legs with circular fillets, see :func:`corner_seam`);
a smooth seam through measured points: :class:`SplineSeam`.
"""

from wmm.paths.arc import ArcSeam
from wmm.paths.polyline import PolylineSeam, corner_seam
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam, SeamGeometry
from wmm.paths.spline import SplineSeam
from wmm.paths.straight import StraightSeam

__all__ = [
    "ArcSeam",
    "PolylineSeam",
    "Seam",
    "SeamGeometry",
    "SeamReference",
    "SplineSeam",
    "StraightSeam",
    "corner_seam",
]
