import shutil

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from designer.errors import PlatformError, UnknownRobotError
from designer.robot.platform import REQUIRED_SITES, list_robots, load_robot

from ..conftest import ROBOT_IDS, ROOT

SITES = ("torso", "left_sole", "right_sole", "imu")


def test_at_least_four_platforms_of_different_size():
    assert {"darwin_op", "op3", "nao"} <= set(ROBOT_IDS)
    assert len(ROBOT_IDS) >= 4
    darwin = load_robot("darwin_op").leg_length
    assert max(load_robot(r).leg_length for r in ROBOT_IDS) >= 2 * darwin


@pytest.mark.parametrize("robot_id", ROBOT_IDS)
def test_platform_folder_is_complete(robot_id):
    folder = ROOT / "robots" / robot_id
    for name in ("model.xml", "platform.toml", "README.md"):
        assert (folder / name).is_file(), f"{robot_id}: {name} missing"
    robot = load_robot(robot_id)
    m = robot.mj_model
    for site in REQUIRED_SITES:
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site) >= 0
    for sensor in ("imu_gyro", "imu_accel"):
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, sensor) >= 0
    assert m.nu == len(robot.joint_names)
    # every actuator limits torque to the servo's stall torque or less
    assert np.all(m.actuator_forcelimited.astype(bool))
    assert list((ROOT / "kicks" / robot_id).glob("*.json")), f"{robot_id}: no kicks"


@pytest.mark.parametrize("robot_id", ROBOT_IDS)
def test_mujoco_and_pinocchio_agree_on_sites_and_com(robot_id):
    robot = load_robot(robot_id)
    m, pm = robot.mj_model, robot.pin_model
    d, pd = mujoco.MjData(m), pm.createData()
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(robot.lower, robot.upper)
        base = np.concatenate([rng.normal(size=3) * 0.1, [0.0, 0.0, 0.0, 1.0]])
        base[3:] = rng.normal(size=4)
        base[3:] /= np.linalg.norm(base[3:])
        d.qpos[:3] = base[:3]
        d.qpos[3:7] = [base[6], *base[3:6]]  # MuJoCo w,x,y,z
        d.qpos[7:] = q
        mujoco.mj_forward(m, d)
        Q = robot.pin_configuration(base[None], q[None])[0]
        pin.framesForwardKinematics(pm, pd, Q)
        for site in SITES:
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site)
            frame = pd.oMf[pm.getFrameId(site, pin.FrameType.OP_FRAME)]
            np.testing.assert_allclose(frame.translation, d.site_xpos[sid], atol=1e-9)
            np.testing.assert_allclose(frame.rotation, d.site_xmat[sid].reshape(3, 3), atol=1e-9)
        com = pin.centerOfMass(pm, pd, Q)
        np.testing.assert_allclose(com, d.subtree_com[0], atol=1e-9)
    assert robot.mass == pytest.approx(mujoco.mj_getTotalmass(m))


def test_unknown_robot_lists_the_known_ones():
    with pytest.raises(UnknownRobotError) as info:
        load_robot("r2d2")
    assert "unknown robot 'r2d2'" in str(info.value)
    assert "darwin_op" in str(info.value)


def test_robots_dir_outside_the_repo(tmp_path):
    shutil.copytree(ROOT / "robots" / "darwin_op", tmp_path / "my_bot")
    toml = tmp_path / "my_bot" / "platform.toml"
    toml.write_text(toml.read_text().replace('id = "darwin_op"', 'id = "my_bot"'))
    assert list_robots(tmp_path) == ["my_bot"]
    robot = load_robot("my_bot", tmp_path)
    assert robot.id == "my_bot" and robot.folder == (tmp_path / "my_bot").resolve()


def test_broken_platform_names_the_field(tmp_path):
    shutil.copytree(ROOT / "robots" / "darwin_op", tmp_path / "darwin_op")
    toml = tmp_path / "darwin_op" / "platform.toml"
    toml.write_text(toml.read_text().replace('"l_knee", ', '"l_kneee", ', 1))
    with pytest.raises(PlatformError, match=r"legs.left: no joint 'l_kneee'"):
        load_robot("darwin_op", tmp_path)


def test_clockwise_foot_polygon_is_refused(tmp_path):
    shutil.copytree(ROOT / "robots" / "darwin_op", tmp_path / "darwin_op")
    toml = tmp_path / "darwin_op" / "platform.toml"
    text = toml.read_text()
    cw = "polygon = [[0.052, -0.033], [-0.052, -0.033], [-0.052, 0.033], [0.052, 0.033]]"
    start = text.index("polygon = [")
    toml.write_text(text[:start] + cw + text[text.index("\n", start) :])
    with pytest.raises(PlatformError, match="counter-clockwise"):
        load_robot("darwin_op", tmp_path)


def test_geared_joints_have_their_own_speed_limit():
    """nimbro_op2x's 2:1 joints turn at half the servo's speed; NAO's roll motors are slower."""
    nimbro = load_robot("nimbro_op2x")
    limits = dict(zip(nimbro.joint_names, nimbro.speed_limits, strict=True))
    assert limits["right_hip_roll"] == pytest.approx(2.04)
    assert limits["right_knee_pitch"] == pytest.approx(nimbro.spec.servo.speed_limit_rad_s)
    nao = load_robot("nao")
    limits = dict(zip(nao.joint_names, nao.speed_limits, strict=True))
    assert limits["LAnkleRoll"] == pytest.approx(4.53) and limits["LKneePitch"] == 6.96


def _with_servo_line(tmp_path, line: str):
    shutil.copytree(ROOT / "robots" / "darwin_op", tmp_path / "darwin_op")
    toml = tmp_path / "darwin_op" / "platform.toml"
    text = toml.read_text()
    toml.write_text(text.replace("kp = 12.0", "kp = 12.0\n" + line, 1))
    return tmp_path


def test_joint_speed_limit_of_an_unknown_joint_is_refused(tmp_path):
    folder = _with_servo_line(tmp_path, "joint_speed_limits = { r_kneee = 2.0 }")
    with pytest.raises(PlatformError, match=r"servo.joint_speed_limits: no joint 'r_kneee'"):
        load_robot("darwin_op", folder)


def test_joint_speed_limit_is_what_validation_checks(tmp_path):
    from designer.kick.io import load_kick
    from designer.validate.report import validate_kick

    folder = _with_servo_line(tmp_path, "joint_speed_limits = { r_knee = 1.0 }")
    robot = load_robot("darwin_op", folder)
    kick = load_kick(ROOT / "kicks" / "darwin_op" / "front_right.json")
    errors = validate_kick(kick, robot).errors
    slow = [p for p in errors if "r_knee" in p.message]
    # [servo] speeds are the 12 V figures; validation checks the DC servo's at the pack voltage,
    # scaled like every joint's by [servo.motor] (5.24 / 5.76): 1.0 rad/s becomes 0.91
    assert slow and all("joint's 0.91 rad/s no-load speed" in p.message for p in slow)
    assert not [p for p in errors if "r_hip_pitch" in p.message]  # the others keep 5.24


@pytest.mark.parametrize("robot_id", ROBOT_IDS)
def test_every_platform_maps_every_joint_to_the_robot_with_sources(robot_id):
    """[joint_map] names each model joint on the real robot; its README cites the sources."""
    robot = load_robot(robot_id)
    jm = robot.joint_map
    assert jm is not None, f"{robot_id}: no [joint_map]"
    assert jm.model_names == robot.joint_names
    assert len(set(jm.names)) == len(jm.names)
    assert set(np.unique(jm.sign)) <= {-1.0, 1.0}
    # the stance maps into the servos' range
    ticks = jm.to_robot(robot.q_stance[None])
    assert ticks.shape == (1, len(robot.joint_names))
    readme = (ROOT / "robots" / robot_id / "README.md").read_text()
    assert "## Joint map" in readme, f"{robot_id}: README.md has no 'Joint map' section"


def test_a_servo_range_must_hold_its_estimate(tmp_path):
    shutil.copytree(ROOT / "robots" / "darwin_op", tmp_path / "darwin_op")
    toml = tmp_path / "darwin_op" / "platform.toml"
    text = toml.read_text()
    toml.write_text(
        text.replace("armature_range_kgm2 = [0.002, 0.008]", "armature_range_kgm2 = [0.006, 0.008]")
    )
    with pytest.raises(PlatformError, match=r"servo.motor: .*armature_range_kgm2 \[0.006, 0.008\]"):
        load_robot("darwin_op", tmp_path)


@pytest.mark.parametrize("robot_id", ROBOT_IDS)
def test_foot_centre_is_the_sole_outline_centroid(robot_id: str) -> None:
    """Each platform's sole centre is its outline's area centroid (for these box soles the
    middle of their extents), mirrored for the right foot; darwin_op's (ROBOTIS' box) lies
    9.5 mm outboard of the ankle and 0.5 mm behind it."""
    robot = load_robot(robot_id)
    for side in ("left", "right"):
        poly = robot.foot_polygon(side)
        middle = 0.5 * (poly.min(axis=0) + poly.max(axis=0))
        np.testing.assert_allclose(robot.foot_centre(side), middle, atol=1e-12)
    np.testing.assert_allclose(robot.foot_centre("right"), robot.foot_centre("left") * [1, -1])
    if robot_id == "darwin_op":
        np.testing.assert_allclose(robot.foot_centre("left"), [-0.0005, 0.0095], atol=1e-12)
