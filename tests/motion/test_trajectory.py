import mujoco
import numpy as np
import pytest

from designer import generate, load_kick, load_robot
from designer.frames import pose_to_transform
from designer.kick.io import Kick
from designer.motion.zmp import cart_table_zmp

from ..conftest import KICKS


def test_public_api_from_the_readme():
    kick = load_kick(KICKS / "darwin_op" / "front_right.json")
    robot = load_robot(kick.robot)
    traj = generate(kick, robot, rate=100)
    n = len(traj.t)
    assert traj.q.shape == (n, len(traj.joint_names)) and traj.com.shape == (n, 3)
    assert traj.zmp.shape == (n, 2) and traj.torso.shape == (n, 6)
    assert traj.t[1] - traj.t[0] == pytest.approx(0.01)
    assert traj.t[-1] == pytest.approx(kick.duration)
    assert traj.reachable.all()


def test_joint_angles_put_the_soles_where_the_kick_says(darwin, front_right):
    traj = generate(front_right, darwin, rate=50)
    m = darwin.mj_model
    d = mujoco.MjData(m)
    T = pose_to_transform(traj.torso)
    for s in range(0, len(traj.t), 7):
        d.qpos[:3] = T[s, :3, 3]
        mujoco.mju_mat2Quat(d.qpos[3:7], T[s, :3, :3].flatten())
        d.qpos[7:] = traj.q[s]
        mujoco.mj_kinematics(m, d)
        for site, pose in (("left_sole", traj.left_foot), ("right_sole", traj.right_foot)):
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site)
            np.testing.assert_allclose(d.site_xpos[sid], pose[s, :3], atol=1e-9)
        mujoco.mj_comPos(m, d)
        np.testing.assert_allclose(d.subtree_com[0], traj.com[s], atol=1e-9)


def test_static_com_gives_zmp_under_the_com():
    t = np.linspace(0, 1, 101)
    com = np.tile([0.01, -0.02, 0.2], (101, 1))
    np.testing.assert_allclose(cart_table_zmp(t, com), com[:, :2], atol=1e-12)


def test_accelerating_com_moves_zmp_backwards():
    t = np.linspace(0, 1, 1001)
    com = np.stack([0.5 * 1.0 * t**2, 0 * t, 0.2 + 0 * t], axis=1)  # 1 m/s² forward
    zmp = cart_table_zmp(t, com)
    np.testing.assert_allclose(zmp[:, 0], com[:, 0] - 0.2 / 9.81, atol=1e-6)


def test_every_platform_generates_its_kicks(robot):
    for path in (KICKS / robot.id).glob("*.json"):
        kick = load_kick(path)
        if kick.is_walk_kick:  # a step sequence, played in the walk (tests/walk/test_kick_spec.py)
            continue
        traj = generate(kick, robot)
        if kick.type == "preview":  # its torso is the walk's posture plus the file's change,
            continue  # reachable along the hybrid motion (tests/preview/test_standing_motion.py)
        assert traj.reachable.all(), path
        assert traj.rate == robot.control_rate
        assert isinstance(kick, Kick)


def _with_profile(kick, profile):
    elements = [
        e.model_copy(update={"profile": profile}) if e.profile != "smooth" else e
        for e in kick.elements
    ]
    return kick.model_copy(update={"elements": elements})


def test_joint_swing_moves_the_kick_leg_in_joint_space(darwin, front_right):
    from .test_interpolate import on_grid

    kick = on_grid(_with_profile(front_right, "joint_swing"))
    i = next(k for k, e in enumerate(kick.elements) if e.profile == "joint_swing")
    d = kick.elements[i].duration
    traj = generate(kick, darwin, rate=1000)
    cols = darwin.leg_index["right"]
    sel = np.flatnonzero(traj.element == i)
    q = traj.q[:, cols]
    q0, q1 = q[sel[0]], q[sel[-1] + 1]
    tau = (traj.t[sel] - traj.boundaries[i]) / d
    expected = q0 + (q1 - q0) * (2 * tau**3 - tau**4)[:, None]
    np.testing.assert_allclose(q[sel], expected, atol=1e-9)
    # every joint peaks at the end at twice its mean speed, and velocity stays continuous
    qd = np.gradient(q, traj.t, axis=0)
    np.testing.assert_allclose(qd[sel[-1] + 1], 2 * (q1 - q0) / d, rtol=0.02, atol=0.02)
    b = sel[-1] + 1  # first sample of the follow-through
    assert np.abs(qd[b + 1] - qd[b - 1]).max() < 0.02  # no jump at the boundaries
    assert np.abs(qd[sel[0] + 1] - qd[sel[0] - 1]).max() < 0.02
    # the element still ends exactly at the kick file's pose, and the foot poses are the FK
    end = kick.elements[i].right_foot
    np.testing.assert_allclose(traj.right_foot[sel[-1] + 1, :3], [end.x, end.y, end.z], atol=1e-9)
    assert traj.reachable.all()


def test_joint_swing_foot_poses_are_forward_kinematics(darwin, front_right):
    kick = _with_profile(front_right, "joint_swing")
    traj = generate(kick, darwin, rate=100)
    m = darwin.mj_model
    d = mujoco.MjData(m)
    T = pose_to_transform(traj.torso)
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "right_sole")
    for s in np.flatnonzero(np.isin(traj.element, [3, 4])):
        d.qpos[:3] = T[s, :3, 3]
        mujoco.mju_mat2Quat(d.qpos[3:7], T[s, :3, :3].flatten())
        d.qpos[7:] = traj.q[s]
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(d.site_xpos[sid], traj.right_foot[s, :3], atol=1e-9)


def test_unreachable_joint_swing_end_marks_the_swing_element(darwin, front_right):
    i = next(k for k, e in enumerate(front_right.elements) if e.profile == "joint_swing")
    e = front_right.elements[i]
    far = e.model_copy(update={"right_foot": e.right_foot.model_copy(update={"x": 0.3})})
    elements = list(front_right.elements)
    elements[i] = far
    traj = generate(front_right.model_copy(update={"elements": elements}), darwin)
    assert not traj.legs["right"].reachable[traj.element == i].any()


def _reference_com(robot, torso_poses, q):
    """The COM straight from pinocchio: the free flyer at each torso pose (scipy's Euler
    rotation and quaternion), one ``pin.centerOfMass`` a sample on a fresh data object."""
    import pinocchio as pin
    from scipy.spatial.transform import Rotation

    model = robot.pin_model
    data = model.createData()
    xyzw = Rotation.from_euler("ZYX", torso_poses[:, :2:-1]).as_quat()
    out = []
    for pose, quat, qi in zip(torso_poses, xyzw, q, strict=True):
        config = pin.neutral(model)
        config[:3], config[3:7] = pose[:3], quat
        config[robot.pin_q_index] = qi
        out.append(pin.centerOfMass(model, data, config, False).copy())
    return np.array(out)


def test_generated_com_equals_pinocchio_with_the_free_flyer_to_1e12(robot):
    """generate's COM (computed in the torso frame, carried out by the closed-form torso
    rotations) against pinocchio with the base at each torso pose, rotations from scipy."""
    kick = load_kick(KICKS / robot.id / "front_right.json")
    traj = generate(kick, robot, rate=100)
    np.testing.assert_allclose(
        traj.com, _reference_com(robot, traj.torso, traj.q), rtol=0, atol=1e-12
    )


def test_center_of_mass_at_random_configurations_equals_pinocchio(darwin):
    from designer.motion.trajectory import center_of_mass

    rng = np.random.default_rng(5)
    n = 60
    poses = np.concatenate([rng.normal(size=(n, 3)), rng.uniform(-3, 3, (n, 3))], axis=1)
    q = rng.uniform(darwin.lower, darwin.upper, size=(n, len(darwin.joint_names)))
    got = center_of_mass(darwin, pose_to_transform(poses), q)
    np.testing.assert_allclose(got, _reference_com(darwin, poses, q), rtol=0, atol=1e-12)


def test_legs_only_model_gives_the_full_com_at_stance_arms(robot):
    """With every joint but the legs' at its stance angle, center_of_mass runs on the reduced
    model (12 leg joints after the free flyer): the COM is pinocchio's full-model one."""
    from designer.motion.legs_model import legs_model
    from designer.motion.trajectory import center_of_mass

    legs = legs_model(robot)
    assert legs.model.nq == 7 + 12
    assert sorted(np.concatenate([legs.joints, legs.others])) == list(range(len(robot.q_stance)))
    rng = np.random.default_rng(9)
    n = 40
    q = np.repeat(robot.q_stance[None], n, axis=0)
    cols = np.concatenate([robot.leg_index["left"], robot.leg_index["right"]])
    q[:, cols] = rng.uniform(robot.lower[cols], robot.upper[cols], size=(n, len(cols)))
    poses = np.concatenate([rng.normal(size=(n, 3)), rng.uniform(-3, 3, (n, 3))], axis=1)
    got = center_of_mass(robot, pose_to_transform(poses), q)
    np.testing.assert_allclose(got, _reference_com(robot, poses, q), rtol=0, atol=1e-12)


def _format_3(kick: Kick, profiles: dict[int, str], offsets: dict[int, dict[str, float]]) -> Kick:
    elements = [
        e.model_copy(
            update={"profile": profiles.get(i, e.profile), "joint_offsets": offsets.get(i, {})}
        )
        for i, e in enumerate(kick.elements)
    ]
    return kick.model_copy(update={"format": "kick-designer.kick/3", "elements": elements})


def test_a_step_element_holds_its_targets_and_a_linear_one_moves_at_constant_speed(
    darwin, front_right
):
    kick = _format_3(front_right, {1: "step", 2: "linear"}, {})
    traj = generate(kick, darwin, rate=100)
    body = kick.kick_foot + "_foot"
    step = traj.element == 1
    target = np.array(kick.elements[1].pose(body).as_tuple()[:3])
    assert np.allclose(traj.pose(body)[step, :3], target, atol=1e-12)
    before = np.flatnonzero(step)[0] - 1  # the last sample of element 0: still at its end
    assert np.allclose(
        traj.pose(body)[before, :3], kick.elements[0].pose(body).as_tuple()[:3], atol=1e-3
    )
    linear = np.flatnonzero(traj.element == 2)
    v = np.diff(traj.pose(body)[linear, :3], axis=0)
    assert np.allclose(v, v[0], atol=1e-12) and np.abs(v[0]).max() > 0


def test_joint_offsets_are_added_after_the_ik_on_the_element_profile(darwin, front_right):
    plain = generate(_format_3(front_right, {1: "linear"}, {}), darwin, rate=100)
    kick = _format_3(front_right, {1: "linear"}, {1: {"l_hip_roll": 4.0}, 2: {"l_hip_roll": 4.0}})
    traj = generate(kick, darwin, rate=100)
    j = darwin.joint_names.index("l_hip_roll")
    extra = np.degrees(traj.q[:, j] - plain.q[:, j])
    assert np.allclose(extra[traj.element == 0], 0.0) and np.allclose(extra[traj.element == 2], 4.0)
    ramp = extra[traj.element == 1]
    assert np.allclose(np.diff(ramp), np.diff(ramp)[0]) and 0.0 <= ramp[0] < ramp[-1] <= 4.0
    others = [k for k in range(len(darwin.joint_names)) if k != j]
    assert np.allclose(traj.q[:, others], plain.q[:, others])


def with_arms(kick: Kick, targets: dict[int, dict[str, float]]) -> Kick:
    """``kick`` as format 4 with ``targets`` (element → joint → degrees) as joint_targets."""
    elements = [
        e.model_copy(update={"joint_targets": targets.get(i, {})})
        for i, e in enumerate(kick.elements)
    ]
    return kick.model_copy(update={"format": "kick-designer.kick/4", "elements": elements})


def test_arm_targets_drive_the_arm_joints_and_move_the_com(darwin, front_right):
    """The arms reach their targets at their elements' ends (from the stance before, on the
    element's profile, back to the stance where an element names none); the legs are the IK's as
    without arms; the COM is pinocchio's full-model one with the arm angles, and it moves."""
    plain = generate(front_right, darwin, rate=100)
    kick = with_arms(front_right, {1: {"l_sho_pitch": -60.0, "r_sho_pitch": 60.0}})
    traj = generate(kick, darwin, rate=100)
    lj, rj = darwin.joint_names.index("l_sho_pitch"), darwin.joint_names.index("r_sho_pitch")
    end_1 = np.flatnonzero(traj.element == 1)[-1]
    assert np.degrees(traj.q[end_1, [lj, rj]]) == pytest.approx([-60.0, 60.0], abs=0.5)
    assert np.allclose(traj.q[traj.element == 0][:, [lj, rj]], darwin.q_stance[[lj, rj]])
    assert np.allclose(traj.q[-1, [lj, rj]], darwin.q_stance[[lj, rj]])
    legs = np.concatenate([darwin.leg_index["left"], darwin.leg_index["right"]])
    assert np.array_equal(traj.q[:, legs], plain.q[:, legs])
    np.testing.assert_allclose(
        traj.com, _reference_com(darwin, traj.torso, traj.q), rtol=0, atol=1e-12
    )
    moved = np.abs(traj.com[end_1] - plain.com[end_1])
    assert moved.max() > 1e-3  # m: the arms' swing moves the whole-body COM
    assert not np.allclose(traj.zmp, plain.zmp)
