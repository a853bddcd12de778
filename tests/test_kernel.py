"""The one closed loop: every configuration stops alike, records alike, and calls the law module.

The kernel (wmm.sim.kernel) runs the simulation and the emulated experiment;
the vectorised batch path shares its law functions and stop policy. These tests
hold the three together where they must agree.
"""

from __future__ import annotations

import ast
import inspect
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import wmm
from wmm import law
from wmm.control.qp import QPController, QPSettings
from wmm.exceptions import SimulationError
from wmm.paths import StraightSeam
from wmm.sim import preset, simulate
from wmm.sim.batch import simulate_batch
from wmm.sim.experiment import run_experiment
from wmm.sim.experiment_settings import ExperimentSettings

PACKAGE = Path(wmm.__file__).resolve().parent


def _raised_seam(excursion: float, duration: float = 3.0):
    """The straight preset with its seam 0.1 m higher: the arm must stretch, joint3 runs to 0."""
    base = preset("straight", duration=duration)
    seam = StraightSeam(
        start=base.seam.start + np.array([0.0, 0.0, 0.1]), heading=base.seam.heading, speed=0.1
    )
    return base.with_changes(seam=seam, max_joint_excursion=excursion)


@pytest.mark.parametrize(
    ("excursion", "reason"), [(0.0, "joint3 = "), (3.0, "the arm is singular")], ids=["limit", "singular"]
)
def test_one_start_stops_every_path_at_the_same_time_for_the_same_reason(excursion, reason):
    scenario = _raised_seam(excursion)
    stops = {}
    for name, run in (
        ("simulate", lambda: simulate(scenario)),
        ("experiment", lambda: run_experiment(scenario, settings=ExperimentSettings.ideal())),
    ):
        with pytest.raises(SimulationError) as caught:
            run()
        stops[name] = (round(caught.value.time, 9), caught.value.reason)
        assert caught.value.partial is not None and len(caught.value.partial) > 1
    batch = simulate_batch([scenario])
    assert batch.summaries[0] is None
    time, reason_batch = stops["simulate"]
    assert batch.errors[0] == f"SimulationError: at t = {time:.3f} s: {reason_batch}"
    assert stops["experiment"] == stops["simulate"]
    assert reason_batch.startswith(reason)


@pytest.mark.parametrize("compensation", ["true", "estimated", "off"])
def test_summary_and_metadata_have_the_same_keys_in_every_configuration(compensation):
    scenario = preset("terrain", duration=0.5, compensation=compensation)
    simulated = simulate(scenario)
    emulated = run_experiment(scenario)
    assert list(simulated.summary) == list(emulated.summary)
    assert list(simulated.metadata) == list(emulated.metadata)
    assert simulated.metadata["experiment"] is None and emulated.metadata["experiment"] is not None
    if compensation == "estimated":
        assert emulated.metadata["tilt_sensor"] is not None and emulated.metadata["estimator"] == "observer"
    else:
        assert simulated.metadata["estimator"] is None
    flat = preset("straight", duration=0.5)
    batch = simulate_batch([flat])
    assert list(batch.summaries[0]) == list(simulate(flat).summary)


def test_the_seam_is_stored_as_structured_data():
    metadata = simulate(preset("arc", duration=0.2)).metadata
    seam = metadata["seam"]
    assert seam["type"] == "ArcSeam" and seam["radius"] == pytest.approx(0.15)
    assert seam["turn"] == "right" and len(seam["start"]) == 3
    assert preset("straight").seam.length == math.inf
    assert simulate(preset("straight", duration=0.2)).metadata["seam"]["length"] is None  # unbounded


# -- every caller of every law function ----------------------------------------------------


def _call_sites() -> dict[str, set[str]]:
    """law function -> the wmm modules whose source calls ``law.<function>(``."""
    names = [
        name
        for name, value in vars(law).items()
        if inspect.isfunction(value) and value.__module__ == law.__name__
    ]
    sites: dict[str, set[str]] = {name: set() for name in names}
    for path in PACKAGE.rglob("*.py"):
        if path.name == "law.py":
            continue
        module = "wmm." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts)
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and isinstance(node.func.value, ast.Name)
                and node.func.value.id == "law"
                and node.func.attr in sites
            ):
                sites[node.func.attr].add(module.removesuffix(".__init__"))
    return sites


def _workload() -> None:
    """Runs that reach every caller: both controllers, the experiment, the batch, the helpers."""
    from wmm.control.errors import lyapunov_function, tracking_errors, wrap_angle
    from wmm.kinematics import platform_from_wheels, unicycle_step, wheel_rates
    from wmm.robot import RobotState, load_robot

    straight = preset("straight", duration=0.05)
    simulate(straight)
    simulate(straight.with_changes(seam_sensor="laser"))  # the laser's odometry
    simulate(preset("arc", duration=0.05), QPController(QPSettings.lever_arm_aware()))
    run_experiment(straight)
    simulate_batch([straight])
    robot = load_robot()
    state = RobotState(robot)
    state.wheel_rates(0.1, 0.2)
    state.platform_from_wheels(1.0, 2.0)
    tracking_errors(state, straight.seam.reference(0.0))
    lyapunov_function(0.1, 0.1, 0.1, 0.1, 0.1, k2=100.0, k5=1.0)
    wrap_angle(4.0)
    wheel_rates(0.1, 0.2, 0.025, 0.105)
    platform_from_wheels(1.0, 2.0, 0.025, 0.105)
    unicycle_step(0.0, 0.0, 0.0, 0.1, 0.2, 0.01)
    _believed_floor_state(robot, straight)


def _believed_floor_state(robot, scenario):
    """The controller's state on a believed floor, with an ideal seam sensor: (true state, its state)."""
    from wmm.robot import RobotState
    from wmm.sim.belief import Belief
    from wmm.sim.belief_state import BeliefStateBuilder
    from wmm.sim.plant import Plant
    from wmm.sim.truth import Truth

    q = robot.configuration(x=0.1, y=-0.05, phi=0.4, d0=0.003, theta1=0.02)
    true_state = RobotState(robot, q)
    reference = scenario.seam.reference(0.3)
    truth = Truth(true_state, scenario.seam, Plant(robot), reference, 0.01)
    belief = Belief(reference, true_state)
    belief.terrain_joints = (-0.002, -0.01)
    return true_state, BeliefStateBuilder(robot).build(truth, belief), reference


def test_a_believed_floor_changes_the_controllers_e3_and_not_its_e1_e2_e4():
    from wmm.control.errors import tracking_errors
    from wmm.robot import load_robot

    true_state, believed, reference = _believed_floor_state(load_robot(), preset("straight"))
    assert believed is not true_state
    true, seen = tracking_errors(true_state, reference), tracking_errors(believed, reference)
    for name in ("e1", "e2", "e4"):
        assert getattr(seen, name) == pytest.approx(getattr(true, name), abs=1e-12), name
    assert abs(seen.e3 - true.e3) > 1e-3  # 5 mm and 0.03 rad of floor: millimetres of height
    q = believed.q
    assert q[believed.robot.q_index("terrain_z")] == -0.002
    assert q[believed.robot.q_index("terrain_pitch")] == -0.01


def test_replacing_a_law_function_reaches_every_caller(monkeypatch):
    """Each function of wmm.law is the only copy: a replacement is called from every module that uses it."""
    sites = _call_sites()
    assert sites["tracking_errors"] and sites["wheel_rates"] and sites["unicycle_chord"]
    seen: dict[str, set[str]] = {name: set() for name in sites}
    for name in sites:
        original = getattr(law, name)

        def spy(*args, _name=name, _original=original, **kwargs):
            caller = sys._getframe(1).f_globals.get("__name__", "?")
            seen[_name].add(caller.removesuffix(".__init__"))
            return _original(*args, **kwargs)

        monkeypatch.setattr(law, name, spy)
    _workload()
    for name, modules in sites.items():
        missing = modules - seen[name]
        assert not missing, (
            f"law.{name} is called in {sorted(missing)} but the replacement never reached them"
        )


@pytest.mark.parametrize(
    ("args", "kwargs", "named"),
    [
        (("straight",), {}, "scenario"),
        ((3,), {}, "scenario"),
        ((preset("straight", duration=0.1), 3), {}, "controller"),
        ((preset("straight", duration=0.1),), {"robot": 3}, "robot"),
    ],
)
@pytest.mark.parametrize("run", [simulate, run_experiment], ids=["simulate", "experiment"])
def test_arguments_of_the_wrong_type_are_a_type_error_naming_them(run, args, kwargs, named):
    with pytest.raises(TypeError, match=named):
        run(*args, **kwargs)


@pytest.mark.parametrize(
    ("make", "named"),
    [
        (lambda: QPController(3), "settings"),
        (lambda: __import__("wmm").LyapunovController(3), "gains"),
    ],
)
def test_controllers_refuse_settings_of_the_wrong_type(make, named):
    with pytest.raises(TypeError, match=named):
        make()


def test_robot_state_velocity_names_a_wrong_type():
    from wmm.robot import RobotState, load_robot

    state = RobotState(load_robot())
    with pytest.raises(TypeError, match="v must be a number"):
        state.velocity("a", 0.0)
    assert state.velocity(0.1, 0.0).shape == (state.robot.nv,)
