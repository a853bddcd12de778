"""Weld seams: curves in the world frame, welded at constant speed.

Every seam is a :class:`Seam`; :meth:`Seam.reference` gives the controller's
reference (position, velocity, heading phi_r, horizontal speed v_r, turn rate w_r,
...) at any time, vectorised. Exact seams: :class:`StraightSeam`, :class:`ArcSeam`,
:class:`PolylineSeam` (straight legs with circular fillets, see :func:`corner_seam`);
a smooth seam through measured points: :class:`SplineSeam`. The seam as it is, not as
it was drawn: :class:`DeviatedSeam` (a drawing displaced across and up by deviation
profiles, :func:`parse_seam_deviation`, :func:`fitup_profile`), with the :class:`Gap`
and :class:`TackWeld` a sensor sees on it. :meth:`Seam.closest` follows the point of a
seam closest to a moving point (a torch tip), sample after sample (:class:`SeamPoint`);
:meth:`Seam.closest_all` a whole path at once where the seam (or a deviated seam's
drawing) has a closed form (:class:`SeamPoints`).
"""

from wmm.paths.arc import ArcSeam
from wmm.paths.closest import SeamPoint, SeamPoints
from wmm.paths.deviation import DeviatedSeam
from wmm.paths.deviation_spec import SeamDeviation, parse_seam_deviation
from wmm.paths.features import Gap, TackWeld
from wmm.paths.fitup import fitup_profile
from wmm.paths.polyline import PolylineSeam, corner_seam
from wmm.paths.reference import SeamReference
from wmm.paths.seam import Seam, SeamGeometry
from wmm.paths.spline import SplineSeam
from wmm.paths.straight import StraightSeam

__all__ = [
    "ArcSeam",
    "DeviatedSeam",
    "Gap",
    "PolylineSeam",
    "Seam",
    "SeamDeviation",
    "SeamGeometry",
    "SeamPoint",
    "SeamPoints",
    "SeamReference",
    "SplineSeam",
    "StraightSeam",
    "TackWeld",
    "corner_seam",
    "fitup_profile",
    "parse_seam_deviation",
]
