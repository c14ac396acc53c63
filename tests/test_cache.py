"""Caches of what is derived from a robot: keyed by its identity, bounded, thread-safe, and
holding read-only arrays (designer.cache and its users)."""

from __future__ import annotations

import dataclasses
import gc
import os
import shutil
import threading
import weakref
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from designer.cache import RobotCache
from designer.controllers.stationary import prepare
from designer.kick.io import Kick, dump_kick
from designer.motion.trajectory import generate
from designer.robot import ik
from designer.robot.platform import ROBOT_CACHE_SIZE, Robot, load_robot
from designer.sim import run as sim_run
from designer.sim import trials as sim_trials
from designer.sim import world
from designer.sim.run import SimOptions, simulate
from designer.sim.world import scene_for

from .conftest import ROOT

SHORT = SimOptions(time_limit_s=0.02, roll_out=False)  # settle, then one control tick


def _copy_platform(tmp_path: Path, robot_id: str = "darwin_op") -> Path:
    root = tmp_path / "robots"
    shutil.copytree(ROOT / "robots" / robot_id, root / robot_id)
    return root


def _with_arm(robot: Robot, joint: str, angle: float) -> Robot:
    """Another Robot object: ``robot`` with one non-leg joint's stance angle changed (rad)."""
    q = robot.q_stance.copy()
    q[robot.joint_names.index(joint)] = angle
    return dataclasses.replace(robot, q_stance=q)


def test_plan_cache_is_not_fooled_by_an_id_reused_after_a_robot_is_freed(
    darwin: Robot, front_right: Kick
) -> None:
    """CPython hands a freed object's id() to the next object of its size: a cache keyed by
    id() then serves the old robot's plan for the new one."""
    kick_json = dump_kick(front_right)
    col = darwin.joint_names.index("l_el")
    a = _with_arm(darwin, "l_el", -0.2)
    freed_id = id(a)
    assert sim_trials.cached_plan(a, kick_json).trajectory.q[0, col] == pytest.approx(-0.2)
    ik._SOLVERS.clear()  # nothing else holds robot a
    del a  # freed now (reference counting): its memory is the next robot's
    others = [_with_arm(darwin, "l_el", -0.9) for _ in range(20)]
    b = next((r for r in others if id(r) == freed_id), None)
    if b is None:
        pytest.skip("the allocator did not reuse the freed robot's id")
    assert sim_trials.cached_plan(b, kick_json).trajectory.q[0, col] == pytest.approx(-0.9)


def test_an_edited_platform_frees_the_robot_it_replaces_from_every_cache(
    tmp_path: Path, front_right: Kick
) -> None:
    """Reloading an edited platform again and again keeps a bounded number of robots (and their
    solvers, scenes, settled stances and plans) alive: the first one is freed."""
    root = _copy_platform(tmp_path)
    toml = root / "darwin_op" / "platform.toml"
    kick_json = dump_kick(front_right)
    first: weakref.ref[Robot] | None = None
    caches = (ik._SOLVERS, world._SCENES, sim_run._SETTLED, sim_trials._PLANS)
    for i in range(max(c.robots for c in caches) + 1):
        toml.write_text(toml.read_text() + f"# edit {i}\n")
        robot = load_robot("darwin_op", root)
        if first is None:
            first = weakref.ref(robot)
        else:
            assert robot is not first()  # the edit was seen
        plan = sim_trials.cached_plan(robot, kick_json)
        simulate(plan.kick, robot, SHORT, plan=plan)
        del robot, plan
    gc.collect()
    assert first is not None and first() is None
    assert len(ik._SOLVERS) <= ik.SOLVER_CACHE_ROBOTS
    assert len(sim_run._SETTLED) <= sim_run._SETTLED.robots * sim_run.SETTLED_PER_ROBOT
    assert len(sim_trials._PLANS) <= sim_trials._PLANS.robots * sim_trials.PLANS_PER_ROBOT


def test_an_edit_that_keeps_the_modification_time_is_seen(tmp_path: Path) -> None:
    """An editor or a copy that preserves timestamps: the file's size and inode change."""
    root = _copy_platform(tmp_path)
    toml = root / "darwin_op" / "platform.toml"
    before = load_robot("darwin_op", root)
    st = toml.stat()
    toml.write_text(toml.read_text().replace("z = 0.27,", "z = 0.265,"))
    os.utime(toml, ns=(st.st_atime_ns, st.st_mtime_ns))
    after = load_robot("darwin_op", root)
    assert after.stance_pose("torso").z == pytest.approx(0.265)
    assert before.stance_pose("torso").z == pytest.approx(0.27)


def test_the_robot_cache_keeps_the_last_folders(tmp_path: Path) -> None:
    root = _copy_platform(tmp_path)
    for i in range(ROBOT_CACHE_SIZE):
        shutil.copytree(root / "darwin_op", tmp_path / f"r{i}" / "darwin_op")
    first = weakref.ref(load_robot("darwin_op", root))
    for i in range(ROBOT_CACHE_SIZE):
        load_robot("darwin_op", tmp_path / f"r{i}")
    gc.collect()
    assert first() is None


def test_concurrent_first_use_builds_one_scene_and_one_solver(darwin: Robot) -> None:
    robot = _with_arm(darwin, "head_pan", 0.1)  # a robot no cache has seen
    barrier = threading.Barrier(8)
    scenes: list[object] = []
    solvers: list[object] = []

    def use() -> None:
        barrier.wait()
        scenes.append(scene_for(robot))
        solvers.append(ik.solver_for(robot))

    threads = [threading.Thread(target=use) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(scenes) == len(solvers) == 8
    assert len({id(s) for s in scenes}) == 1
    assert len({id(s) for s in solvers}) == 1


def test_robot_cache_is_least_recently_used_per_robot_and_over_robots(darwin: Robot) -> None:
    cache: RobotCache[str] = RobotCache("test", per_robot=2, robots=2)
    r1, r2, r3 = (_with_arm(darwin, "head_pan", a) for a in (0.1, 0.2, 0.3))
    built: list[str] = []

    def make(v: str) -> Callable[[], str]:
        def build() -> str:
            built.append(v)
            return v

        return build

    assert cache.get(r1, make("a"), "a") == "a"
    assert cache.get(r1, make("b"), "b") == "b"
    assert cache.get(r1, make("a"), "a") == "a"  # hit: "a" is now the most recent
    cache.get(r1, make("c"), "c")  # evicts "b"
    assert cache.peek(r1, "b") is None and cache.peek(r1, "a") == "a"
    cache.get(r2, make("x"))
    cache.get(r3, make("y"))  # evicts r1
    assert cache.peek(r1, "a") is None and len(cache) == 2
    assert built == ["a", "b", "c", "x", "y"]


def test_a_failed_build_is_not_cached(darwin: Robot) -> None:
    cache: RobotCache[int] = RobotCache("test")

    def fail() -> int:
        raise ZeroDivisionError

    with pytest.raises(ZeroDivisionError):
        cache.get(darwin, fail)
    assert cache.get(darwin, lambda: 7) == 7


# ------------------------------------------------------------------ read-only shared arrays


def _assert_read_only(array: np.ndarray) -> None:
    with pytest.raises(ValueError, match="read-only"):
        array.flat[0] = 1.0


def test_robot_arrays_are_read_only(robot: Robot) -> None:
    for name in ("lower", "upper", "speed_limits", "q_stance", "pin_q_index"):
        _assert_read_only(getattr(robot, name))
    for side in ("left", "right"):
        _assert_read_only(robot.leg_index[side])
    with pytest.raises(TypeError):
        robot.leg_index["left"] = np.arange(6)  # type: ignore[index]


def test_cached_ik_solver_data_is_read_only(robot: Robot) -> None:
    solver = ik.solver_for(robot)
    if isinstance(solver, ik.AnalyticLegIK):
        for g in solver.geometry.values():
            _assert_read_only(g.hip)
            _assert_read_only(g.ankle_to_sole)
    else:
        for array in (solver.lower, solver.upper, solver.q_base, solver.seeds[0]):
            _assert_read_only(array)
        _assert_read_only(solver.groups[0][1])
        _assert_read_only(solver.hips["left"])


def test_cached_scene_index_is_read_only(darwin: Robot) -> None:
    ix = scene_for(darwin).index
    for array in (ix.joint_qpos, ix.joint_dof, ix.act_of_joint, ix.robot_geoms):
        _assert_read_only(array)
    _assert_read_only(ix.foot_geoms["left"])


def test_generated_trajectories_are_read_only(darwin: Robot, front_right: Kick) -> None:
    """front_right strikes with a joint_swing: generate() replaces the kick foot's poses
    without writing into the interpolated (frozen) pose trajectory."""
    assert any(e.profile == "joint_swing" for e in front_right.elements)
    traj = generate(front_right, darwin)
    for array in (traj.q, traj.t, traj.right_foot, traj.torso, traj.com, traj.zmp):
        _assert_read_only(array)
    _assert_read_only(traj.legs["right"].q)
    again = generate(front_right, darwin)
    assert np.array_equal(traj.right_foot, again.right_foot)


def test_cached_plans_and_settled_stances_are_read_only(darwin: Robot, front_right: Kick) -> None:
    plan = sim_trials.cached_plan(darwin, dump_kick(front_right))
    for array in (plan.targets, plan.jacobian, plan.trajectory.q, plan.mode):
        _assert_read_only(array)
    sim_run.forget_settled_stances()
    simulate(front_right, darwin, SHORT, plan=prepare(darwin, front_right))
    (state,) = sim_run._SETTLED.values()
    _assert_read_only(state)
