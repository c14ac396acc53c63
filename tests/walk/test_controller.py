"""The walk controller: joint targets that put the feet where the steps say (open loop)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from designer import load_robot
from designer.frames import pose_to_transform
from designer.motion.trajectory import base_configuration
from designer.walk import WalkController
from designer.walk.controller import joint_targets
from designer.walk.sample import walk_poses


@pytest.fixture(scope="module")
def darwin():
    return load_robot("darwin_op")


def _run(robot, command, seconds, compensate=False, stop_after=None):
    c = WalkController(robot, compensate=compensate)
    c.set_command(*command)
    c.start()
    qs, poses = [], []
    n = int(seconds / c.dt)
    for k in range(n):
        if stop_after is not None and k == int(stop_after / c.dt):
            c.stop()
        qs.append(c.step())
        poses.append(c.last_poses)
    return c, np.array(qs), poses


def _soles_by_fk(robot, torso_poses, q):
    """Sole transforms (n, 2, 4, 4) by pinocchio for torso poses (n, 6) and joints (n, nj)."""
    model = robot.pin_model
    data = model.createData()
    Q = robot.pin_configuration(base_configuration(pose_to_transform(torso_poses)), q)
    ids = [model.getFrameId(f"{s}_sole", pin.FrameType.OP_FRAME) for s in ("left", "right")]
    out = np.empty((len(q), 2, 4, 4))
    for i, qi in enumerate(Q):
        pin.framesForwardKinematics(model, data, qi)
        out[i] = [data.oMf[f].homogeneous for f in ids]
    return out


@pytest.mark.parametrize(
    "command", [(0.25, 0.0, 0.0), (0.0, 0.0, 1.2), (0.0, 0.1, 0.0), (0.0, -0.1, 0.5)]
)
def test_joint_targets_put_the_feet_where_the_steps_say(darwin, command):
    """Forward, turning, sidestepping: forward kinematics of the targets (torso at its planned
    pose) gives the planned soles to 1e-6 m and 1e-6 rad, on every tick."""
    c, q, poses = _run(darwin, command, 3.0)
    t = np.array([p.t[0] for p in poses])
    torso = np.concatenate([p.torso for p in poses])
    planned = {
        "left": np.concatenate([p.left for p in poses]),
        "right": np.concatenate([p.right for p in poses]),
    }
    fk = _soles_by_fk(darwin, torso, q)
    for k, side in enumerate(("left", "right")):
        T = pose_to_transform(planned[side])
        np.testing.assert_allclose(fk[:, k, :3, 3], T[:, :3, 3], atol=1e-6)
        np.testing.assert_allclose(fk[:, k, :3, :3], T[:, :3, :3], atol=1e-6)
    # ... and the planned soles are the steps': feet at the steps' start poses at each step's
    # start, swing foot at its end pose at the end, support foot still in between
    played = c.queue.played()
    assert len(played) >= 10
    for p in played[:-1]:
        k0 = int(np.argmin(np.abs(t - p.time)))
        assert t[k0] == pytest.approx(p.time, abs=1e-9)
        for side in ("left", "right"):
            T = pose_to_transform(planned[side])
            np.testing.assert_allclose(
                fk[k0, ("left", "right").index(side), :2, 3], p.step.foot_start(side)[:2], atol=1e-6
            )
            assert planned[side][k0, 2] == 0.0
            yaw = np.arctan2(
                fk[k0, ("left", "right").index(side), 1, 0],
                fk[k0, ("left", "right").index(side), 0, 0],
            )
            assert yaw == pytest.approx(p.step.foot_start(side)[2], abs=1e-6)
        end = walk_poses(c.spec, [p], [p.time + p.step.period])
        np.testing.assert_allclose(
            getattr(end, p.step.swing)[0, [0, 1, 5]], p.step.foot_end(p.step.swing), atol=1e-12
        )
    # every target is reachable and the feet really moved as commanded
    assert np.isfinite(q).all()
    moved = (
        pose_to_transform(planned["left"][-1:])[0, :3, 3]
        - pose_to_transform(planned["left"][:1])[0, :3, 3]
    )
    if command[0] > 0:
        assert moved[0] > 0.5
    if command[1]:
        assert np.sign(moved[1]) == np.sign(command[1]) and abs(moved[1]) > 0.15


def test_targets_are_reachable_and_within_joint_limits(darwin):

    c, _, _ = _run(darwin, (0.25, 0.05, 0.4), 3.0)
    t = np.arange(0, c.time - 1e-9, 0.005)
    sample = walk_poses(c.spec, c.queue.played(), t)
    q2, legs = joint_targets(darwin, sample, compensate=False)
    assert all(sol.reachable.all() for sol in legs.values())
    assert np.all(q2 >= darwin.lower - 1e-9) and np.all(q2 <= darwin.upper + 1e-9)


def test_controller_shape_start_stop_and_rest(darwin):
    c, q, poses = _run(darwin, (0.2, 0.05, 0.3), 5.0, stop_after=2.0)
    assert q.shape == (500, len(darwin.joint_names)) and q.dtype == float
    assert not c.active and not c.queue.walking
    last = poses[-1]
    # feet together, COM at rest over the torso point between them
    left, right = last.left[0], last.right[0]
    rel = np.linalg.norm(left[:2] - right[:2])
    assert rel == pytest.approx(2 * c.spec.foot_y_m, abs=1e-9)
    assert np.linalg.norm(last.com_velocity) < 1e-3
    # the stance: the first tick stands in the walk's stance
    first = poses[0]
    np.testing.assert_allclose(first.left[0, :3], [0, c.spec.foot_y_m, 0], atol=1e-12)
    np.testing.assert_allclose(first.torso[0, 2], c.spec.body_height_m)
    # reset puts it back
    c.reset()
    assert c.time == 0.0 and not c.queue.walking


def test_hip_roll_compensation_is_added_to_the_support_hip_only(darwin):
    _, q_open, poses = _run(darwin, (0.2, 0.0, 0.0), 1.5)
    _, q_comp, _ = _run(darwin, (0.2, 0.0, 0.0), 1.5, compensate=True)
    diff = q_comp - q_open
    comp = np.radians(darwin.spec.walk.hip_roll_compensation_deg)
    support = np.array([p.support[0] for p in poses])
    l_roll, r_roll = darwin.leg_index["left"][1], darwin.leg_index["right"][1]
    others = np.ones(diff.shape[1], dtype=bool)
    others[[l_roll, r_roll]] = False
    assert np.all(diff[:, others] == 0.0)
    assert np.max(diff[support == 1, l_roll]) == pytest.approx(comp)
    assert np.min(diff[support == 2, r_roll]) == pytest.approx(-comp)
    assert np.all(diff[support == 0] == 0.0)


def test_com_match_puts_the_full_body_com_over_the_analytic_com(darwin):
    from designer.motion.trajectory import center_of_mass
    from designer.walk.controller import match_com

    c, _, _ = _run(darwin, (0.15, 0.03, 0.3), 2.0)
    t = np.arange(0.0, c.time - 1e-9, 0.02)
    planned = walk_poses(c.spec, c.queue.played(), t)
    before = center_of_mass(
        darwin, pose_to_transform(planned.torso), joint_targets(darwin, planned, False)[0]
    )
    matched = match_com(darwin, planned)
    q, legs = joint_targets(darwin, matched, compensate=False)
    com = center_of_mass(darwin, pose_to_transform(matched.torso), q)
    assert np.max(np.linalg.norm(before[:, :2] - planned.com, axis=1)) > 0.005  # foot_x is off
    assert np.max(np.linalg.norm(com[:, :2] - planned.com, axis=1)) < 1e-5
    assert all(sol.reachable.all() for sol in legs.values())
    np.testing.assert_array_equal(matched.left, planned.left)
    np.testing.assert_array_equal(matched.torso[:, 2:], planned.torso[:, 2:])
    # the controller with com_match plays the same feet, through the same IK
    c2 = WalkController(darwin, compensate=False, com_match=True)
    c2.set_command(0.15, 0.0, 0.0)
    c2.start()
    qs, torso, left = [], [], []
    for _ in range(150):
        qs.append(c2.step())
        last = c2.last_poses
        assert last is not None
        torso.append(last.torso[0])
        left.append(last.left[0])
    fk = _soles_by_fk(darwin, np.array(torso), np.array(qs))
    np.testing.assert_allclose(
        fk[:, 0, :3, 3], pose_to_transform(np.array(left))[:, :3, 3], atol=1e-6
    )
