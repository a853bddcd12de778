"""Dynamics: the torques the terrain's motion asks of the arm, and their study.

- :func:`terrain_motion`: q, v and a of the robot travelling over a floor at
  constant speed (:class:`TerrainMotion`);
- :func:`disturbance_torques`, :func:`terrain_disturbance`: Pinocchio's RNEA along
  a motion, split into static (gravity at the tilt) and dynamic parts, the
  dynamic part into what the height, the pitch, the travel and the arm cause
  (:class:`DisturbanceTorques`);
- :func:`disturbance_study`: peak torques on a sinusoidal floor over a grid of
  periods and speeds (:class:`DisturbanceStudy`), with :func:`disturbance_figure`.
"""

from wmm.dynamics.disturbance import (
    GROUPS,
    PARTS,
    DisturbanceTorques,
    disturbance_torques,
    terrain_disturbance,
    velocity_names,
)
from wmm.dynamics.figure import disturbance_figure, write_disturbance_figure
from wmm.dynamics.motion import TerrainMotion, terrain_motion
from wmm.dynamics.study import DisturbanceStudy, disturbance_study, power_law_exponent

__all__ = [
    "DisturbanceStudy",
    "DisturbanceTorques",
    "GROUPS",
    "PARTS",
    "TerrainMotion",
    "disturbance_figure",
    "disturbance_study",
    "disturbance_torques",
    "power_law_exponent",
    "terrain_disturbance",
    "terrain_motion",
    "velocity_names",
    "write_disturbance_figure",
]
