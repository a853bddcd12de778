"""The septic smoothstep, a C3 blend from 0 to 1, and its integral and derivatives.

``S(x) = 35 x^4 - 84 x^5 + 70 x^6 - 20 x^7`` on [0, 1], 0 before and 1 after: its
first three derivatives vanish at both ends, so a floor built from it has a
continuous slope, curvature and third derivative (the pitch acceleration stays
continuous under the point-slope model). The largest slope of S is 35/16 at 1/2.
"""

from __future__ import annotations

import numpy as np

from wmm.terrain.profile import FloatArray

#: Coefficients of S, highest power first, for numpy.polyval.
_STEP = np.array([-20.0, 70.0, -84.0, 35.0, 0.0, 0.0, 0.0, 0.0])
#: Integral of S from 0, then S, S', S'', S''' (orders -1 .. 3).
_POLYNOMIALS = {-1: np.polyint(_STEP), 0: _STEP} | {order: np.polyder(_STEP, order) for order in (1, 2, 3)}

#: Largest value of S' (at x = 1/2).
MAX_SLOPE = 35.0 / 16.0


def smoothstep(x: FloatArray, order: int) -> FloatArray:
    """Return the ``order``-th derivative of S at ``x``; order -1 is the integral from 0.

    Args:
        x: blend coordinate [-], 0 at the start of the blend and 1 at its end.
        order: -1 (integral, which is ``x - 1/2`` after the blend), 0 .. 3.
    """
    inside = np.polyval(_POLYNOMIALS[order], np.clip(x, 0.0, 1.0))
    if order == -1:
        return np.where(x > 1.0, x - 0.5, np.where(x < 0.0, 0.0, inside))
    if order == 0:
        return np.where(x > 1.0, 1.0, np.where(x < 0.0, 0.0, inside))
    return np.where((x < 0.0) | (x > 1.0), 0.0, inside)
