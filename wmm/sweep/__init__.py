"""Sweeps at scale: grids and random samples of runs, on one core, all cores or a Dask cluster.

- :class:`Sweep`: a grid (:meth:`Sweep.grid`) or a seeded sample (:meth:`Sweep.sample`)
  over :data:`PARAMETERS` (start deviations, gains, floor, speed, controller, ...);
  each run a picklable :class:`RunSpec`;
- :func:`run_sweep`: the runs on an engine (:class:`SerialEngine`, :class:`ProcessEngine`,
  :class:`DaskEngine`, or any ``concurrent.futures.Executor``), per run or through the
  closed-form batch path (:func:`simulate_batch`), into a :class:`SweepTable`;
- studies: :func:`convergence_region`, :func:`gain_sensitivity`, :func:`terrain_sweep`,
  :func:`lever_arm_study`, the terrain observer's (:func:`floor_points`, :func:`drift_points`,
  :func:`floor_run`, :func:`drift_run`, :func:`judge`); their figures are in :mod:`wmm.plots`.
"""

from wmm.sweep.batch import BATCH_COLUMNS, BatchResult, batch_unsupported, simulate_batch
from wmm.sweep.dask_engine import DaskEngine
from wmm.sweep.engine import Engine, TaskFailure
from wmm.sweep.factory import ENGINES, make_engine
from wmm.sweep.floors import FLOOR_KINDS, build_floor, floor_label, floor_spec
from wmm.sweep.lever_study import LeverArmStudy, lever_arm_study
from wmm.sweep.local import ExecutorEngine, ProcessEngine, SerialEngine
from wmm.sweep.observer_study import (
    DRIFT_METRICS,
    FLOOR_METRICS,
    JUDGEMENT,
    drift_points,
    drift_run,
    drift_windows,
    floor_points,
    floor_run,
    judge,
)
from wmm.sweep.observer_summary import describe_drift, describe_floors
from wmm.sweep.parameters import PARAMETERS, SweepParameter, build_scenario, full_values
from wmm.sweep.progress import Progress
from wmm.sweep.runner import run_batch, run_sweep
from wmm.sweep.seam_study import seam_study
from wmm.sweep.seam_study import table as seam_study_table
from wmm.sweep.seam_study import write_rows as write_seam_study_rows
from wmm.sweep.space import Sweep
from wmm.sweep.spec import METRICS, RunRecord, RunSpec, run_spec
from wmm.sweep.studies import ConvergenceRegion, convergence_region, gain_sensitivity, terrain_sweep
from wmm.sweep.table import SweepTable, TableFileError

__all__ = [
    "BATCH_COLUMNS",
    "BatchResult",
    "ConvergenceRegion",
    "DRIFT_METRICS",
    "DaskEngine",
    "ENGINES",
    "Engine",
    "ExecutorEngine",
    "FLOOR_KINDS",
    "FLOOR_METRICS",
    "JUDGEMENT",
    "LeverArmStudy",
    "METRICS",
    "PARAMETERS",
    "ProcessEngine",
    "Progress",
    "RunRecord",
    "RunSpec",
    "SerialEngine",
    "Sweep",
    "SweepParameter",
    "SweepTable",
    "TableFileError",
    "TaskFailure",
    "batch_unsupported",
    "build_floor",
    "build_scenario",
    "convergence_region",
    "describe_drift",
    "describe_floors",
    "drift_points",
    "drift_run",
    "drift_windows",
    "floor_label",
    "floor_points",
    "floor_run",
    "floor_spec",
    "full_values",
    "gain_sensitivity",
    "judge",
    "lever_arm_study",
    "make_engine",
    "run_batch",
    "run_spec",
    "run_sweep",
    "seam_study",
    "seam_study_table",
    "simulate_batch",
    "terrain_sweep",
    "write_seam_study_rows",
]
