"""The kernel's pluggable stages: sensing and estimation before the controller, actuation after it.

:class:`Stage` and :class:`Actuation` are the base classes (:mod:`wmm.sim.stages.stage`);
:class:`TerrainStage` says what the controller is told of the floor;
:class:`IdealActuation` applies the command exactly; :class:`PrototypeSensing` and
:class:`ServoActuation` are the emulated prototype's sensors and servo loops;
:class:`WeldStage` strikes the arc, weaves and measures the weld (:mod:`wmm.weld`);
:func:`seam_stages` is a scenario's seam sensing stage (:mod:`wmm.sim.stages.seam`).
"""

from wmm.sim.stages.actuation import IdealActuation
from wmm.sim.stages.prototype import PrototypeSensing, ServoActuation
from wmm.sim.stages.seam import seam_stages
from wmm.sim.stages.stage import Actuation, Stage
from wmm.sim.stages.terrain import TerrainStage
from wmm.sim.stages.weld import WeldStage, weld_stage

__all__ = [
    "Actuation",
    "IdealActuation",
    "PrototypeSensing",
    "ServoActuation",
    "Stage",
    "TerrainStage",
    "WeldStage",
    "seam_stages",
    "weld_stage",
]
