"""designer.validate.trajectory_checks: the legs' collision check on the robot's kept data."""

from __future__ import annotations

import threading

import mujoco
import numpy as np

from designer.cache import thread_scratch
from designer.kick.io import Kick, load_kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from designer.validate import trajectory_checks
from designer.validate.trajectory_checks import _across, _leg_geoms, check_collisions

from ..kick.test_io import BAD


def _fresh_collisions(robot: Robot, kick: Kick) -> list[tuple[int, bool, float]]:
    """Per sample of ``kick``: whether a left-leg geom touches a right-leg geom and how deep,
    from a new MjData and the legs' geoms found again (the check before its data was kept)."""
    model = robot.mj_model
    data = mujoco.MjData(model)
    left = _leg_geoms(model, robot.spec.legs.left[0])
    right = _leg_geoms(model, robot.spec.legs.right[0])
    out = []
    data.qpos[:7] = (0, 0, 0, 1, 0, 0, 0)
    for s, q in enumerate(generate(kick, robot).q):
        data.qpos[7:] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        pairs = data.contact.geom[: data.ncon].tolist()
        dist = data.contact.dist[: data.ncon].tolist()
        deep = [
            -d for (a, b), d in zip(pairs, dist, strict=True) if {a, b} & left and {a, b} & right
        ]
        out.append((s, bool(deep), max(deep, default=0.0)))
    return out


def test_the_kept_data_finds_the_collisions_a_new_one_finds(
    darwin: Robot, front_right: Kick
) -> None:
    colliding = load_kick(BAD / "feet_collide.json")
    fresh = _fresh_collisions(darwin, colliding)
    assert any(hit for _, hit, _ in fresh)  # the corpus kick's legs do collide
    assert not any(hit for _, hit, _ in _fresh_collisions(darwin, front_right))
    traj = generate(colliding, darwin)
    first = check_collisions(darwin, traj)
    check_collisions(darwin, generate(front_right, darwin))  # the kept data used in between
    again = check_collisions(darwin, traj)
    assert [p.format() for p in first] == [p.format() for p in again]
    assert len(first) == len({int(traj.element[s]) for s, hit, _ in fresh if hit})
    for problem in first:  # the depth each problem gives is the fresh data's deepest
        i = problem.element
        deepest = max(d for s, _, d in fresh if traj.element[s] == i)
        assert f"{deepest * 1000:.1f} mm deep" in problem.message
    assert check_collisions(darwin, generate(front_right, darwin)) == []


def test_the_legs_geom_pairs_and_the_data_are_kept_per_robot_and_thread(
    darwin: Robot, front_right: Kick
) -> None:
    check_collisions(darwin, generate(front_right, darwin))
    across = _across(darwin)
    assert _across(darwin) is across and not across.flags.writeable
    assert np.array_equal(across, across.T) and not across.diagonal().any()
    keep = trajectory_checks.MJ_DATA_ROBOTS
    mine = thread_scratch("collision data", darwin.key, lambda: None, keep)
    assert mine is not None and mine[0] is darwin.mj_model  # built by a check above
    other: list[object] = []
    worker = threading.Thread(
        target=lambda: other.append(
            thread_scratch("collision data", darwin.key, lambda: None, keep)
        )
    )
    worker.start()
    worker.join()
    assert other == [None]  # another thread has its own
