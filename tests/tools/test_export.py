import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from designer import load_kick
from designer.cli import main
from designer.errors import OptionError
from designer.frames import pose_to_transform
from designer.kick.io import Kick, save_kick
from designer.motion.trajectory import Trajectory, generate
from designer.robot.ik import sole_in_torso
from designer.robot.joint_map import JointMapError
from designer.robot.platform import DEFAULT_ROBOTS_DIR, Robot
from designer.tools.export import export_bytes

from ..conftest import KICKS
from ..kick.via_helpers import with_via
from ..motion.test_interpolate import on_grid


def test_csv_header_and_rows(darwin, front_right):
    traj = generate(front_right, darwin, rate=50)
    text = export_bytes(front_right, traj, "csv").decode()
    lines = text.splitlines()
    assert lines[0] == "time," + ",".join(darwin.joint_names)
    assert len(lines) == len(traj.t) + 1
    data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 0], traj.t, atol=1e-9)
    np.testing.assert_allclose(data[:, 1:], traj.q, atol=1e-8)
    assert "-0," not in text and ",-0\n" not in text


def test_json_and_npz_carry_com_zmp_and_metadata(darwin, front_right):
    traj = generate(front_right, darwin, rate=100)
    doc = json.loads(export_bytes(front_right, traj, "json"))
    assert doc["format"] == "kick-designer.trajectory/1" and doc["robot"] == "darwin_op"
    assert doc["joint_names"] == list(darwin.joint_names) and doc["rate_hz"] == 100
    np.testing.assert_allclose(doc["q_rad"], traj.q, atol=1e-8)
    np.testing.assert_allclose(doc["com_m"], traj.com, atol=1e-8)
    npz = np.load(io.BytesIO(export_bytes(front_right, traj, "npz")))
    np.testing.assert_allclose(npz["zmp_m"], traj.zmp)
    assert json.loads(str(npz["meta"]))["kick"] == "front_right"
    assert list(npz["joint_names"]) == list(darwin.joint_names)


# --- exports in the robot's own units (the platform's [joint_map]) -----------------------------


def _front_right(robot: Robot) -> tuple[Kick, Trajectory]:
    kick = load_kick(KICKS / robot.id / "front_right.json")
    return kick, generate(kick, robot)


def test_every_platform_round_trips_through_its_robot_units(robot: Robot) -> None:
    """Export in robot units (csv), map back with the joint map: the model-units export, to the
    unit's resolution (half a tick; 9 significant digits for radians)."""
    kick, traj = _front_right(robot)
    joint_map = robot.joint_map
    assert joint_map is not None, f"{robot.id} has no [joint_map]"
    model = np.loadtxt(
        io.StringIO(export_bytes(kick, traj, "csv").decode()), delimiter=",", skiprows=1
    )
    text = export_bytes(kick, traj, "csv", "robot", joint_map).decode()
    header = text.splitlines()[0].split(",")
    assert header == ["time", *joint_map.names]
    if robot.id == "darwin_op":
        assert "L_KNEE" in header and "l_knee" not in header
    values = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    np.testing.assert_array_equal(values[:, 0], model[:, 0])
    if joint_map.units == "ticks":
        np.testing.assert_array_equal(values[:, 1:], np.rint(values[:, 1:]))  # integers
        assert joint_map.resolution_rad == pytest.approx(np.pi / 4096)
    back = joint_map.to_model(values[:, 1:])
    np.testing.assert_allclose(back, model[:, 1:], rtol=0, atol=joint_map.resolution_rad + 1e-8)
    assert np.abs(back - traj.q).max() <= joint_map.resolution_rad + 1e-8


def test_robot_units_json_and_npz_describe_their_map(robot: Robot) -> None:
    """A JSON or NPZ export in robot units carries what maps it back without the platform."""
    kick, traj = _front_right(robot)
    doc = json.loads(export_bytes(kick, traj, "json", "robot", robot.joint_map))
    assert doc["joint_units"] == "robot" and "q_rad" not in doc
    jm = doc["joint_map"]
    assert jm["model_joint_names"] == list(robot.joint_names)
    v = np.asarray(doc["q_robot"], dtype=float)
    if jm["units"] == "ticks":
        v = (v - jm["tick_centre"]) * 2 * np.pi / jm["ticks_per_turn"]
    back = (v - np.asarray(jm["offset_rad"])) * np.asarray(jm["sign"])
    assert robot.joint_map is not None
    np.testing.assert_allclose(back, traj.q, rtol=0, atol=robot.joint_map.resolution_rad + 1e-8)
    with np.load(io.BytesIO(export_bytes(kick, traj, "npz", "robot", robot.joint_map))) as npz:
        np.testing.assert_array_equal(npz["q_robot"], robot.joint_map.to_robot(traj.q))
        assert list(npz["model_joint_names"]) == list(robot.joint_names)
        assert list(npz["joint_names"]) == list(robot.joint_map.names)
        assert json.loads(str(npz["meta"]))["units"]["q"] == robot.joint_map.units


def test_darwin_ticks_follow_the_mx28_table(darwin: Robot) -> None:
    """4096 ticks a turn about 2048; the knees' servos mirrored (UPennalizers' dirReverse)."""
    jm = darwin.joint_map
    assert jm is not None and jm.units == "ticks"
    q = np.zeros((1, len(darwin.joint_names)))
    col = {n: i for i, n in enumerate(darwin.joint_names)}
    q[0, col["l_knee"]] = q[0, col["r_knee"]] = np.pi / 2
    q[0, col["l_ankle_roll"]] = np.radians(0.088)  # one tick
    ticks = jm.to_robot(q)[0]
    assert ticks.dtype == np.int64
    assert ticks[col["l_knee"]] == 1024 and ticks[col["r_knee"]] == 3072
    assert ticks[col["l_ankle_roll"]] == 2049
    assert jm.ids[col["l_knee"]] == 14 and jm.names[col["r_knee"]] == "R_KNEE"


def test_a_tick_beyond_the_servo_range_is_refused_by_name(darwin: Robot) -> None:
    jm = darwin.joint_map
    assert jm is not None
    q = np.zeros((3, len(darwin.joint_names)))
    q[2, darwin.joint_names.index("r_sho_pitch")] = -3.2  # past -180 deg: beyond tick 4095
    with pytest.raises(JointMapError) as info:
        jm.to_robot(q, np.array([0.0, 0.01, 0.02]))
    message = info.value.message
    assert "r_sho_pitch (R_SHOULDER_PITCH) at sample 2 (t = 0.020 s)" in message
    assert "0..4095" in message and info.value.field == "units"


def test_robot_units_need_a_joint_map(darwin: Robot, front_right: Kick) -> None:
    traj = generate(front_right, darwin)
    with pytest.raises(JointMapError) as info:
        export_bytes(front_right, traj, "csv", "robot", None)
    assert "[joint_map]" in info.value.message
    with pytest.raises(OptionError):
        export_bytes(front_right, traj, "csv", "robots", darwin.joint_map)  # type: ignore[arg-type]


def test_ros2_joint_trajectory_yaml(robot: Robot) -> None:
    """trajectory_msgs/msg/JointTrajectory fields: joint_names, points with positions (rad),
    velocities (rad/s) and time_from_start {sec, nanosec}; robot units give the robot's names,
    signs and zeros, still in radians."""
    kick, traj = _front_right(robot)
    jm = robot.joint_map
    assert jm is not None
    for units, names in (("model", robot.joint_names), ("robot", jm.names)):
        text = export_bytes(kick, traj, "ros2", units, jm).decode()  # type: ignore[arg-type]
        assert text.startswith("# trajectory_msgs/msg/JointTrajectory")
        msg = yaml.safe_load(text)
        assert set(msg) == {"header", "joint_names", "points"}
        assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
        assert msg["joint_names"] == list(names)
        points = msg["points"]
        assert len(points) == len(traj.t)
        assert set(points[0]) == {
            "positions",
            "velocities",
            "accelerations",
            "effort",
            "time_from_start",
        }
        stamps = np.array(
            [p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in points]
        )
        np.testing.assert_allclose(stamps, traj.t, rtol=0, atol=1e-9)
        assert all(0 <= p["time_from_start"]["nanosec"] < 10**9 for p in points)
        pos = np.array([p["positions"] for p in points])
        vel = np.array([p["velocities"] for p in points])
        if units == "robot":
            pos = (pos - jm.offset) * jm.sign
            vel = vel * jm.sign
        np.testing.assert_allclose(pos, traj.q, rtol=0, atol=1e-8)
        qd = np.gradient(traj.q, traj.t, axis=0, edge_order=2)
        np.testing.assert_allclose(vel, qd, rtol=0, atol=1e-8)


def _platforms_without_joint_map(tmp_path: Path) -> Path:
    root = tmp_path / "robots"
    shutil.copytree(DEFAULT_ROBOTS_DIR / "darwin_op", root / "darwin_op")
    toml = root / "darwin_op" / "platform.toml"
    text = toml.read_text()
    toml.write_text(text[: text.index("[joint_map]")])
    return root


def test_export_command_in_robot_units(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kick = str(KICKS / "darwin_op" / "front_right.json")
    out = tmp_path / "fr.yaml"
    assert main(["export", kick, "--format", "ros2", "--units", "robot", "-o", str(out)]) == 0
    msg = yaml.safe_load(out.read_text())
    assert msg["joint_names"][0] == "HEAD_PAN" and len(msg["points"]) > 10
    csv_out = tmp_path / "fr.csv"
    assert main(["export", kick, "--units", "robot", "--rate", "50", "-o", str(csv_out)]) == 0
    assert csv_out.read_text().startswith("time,HEAD_PAN,HEAD_TILT,L_SHOULDER_PITCH")
    # a platform without a joint map: exit 1, one line naming the field, nothing written
    robots = _platforms_without_joint_map(tmp_path)
    missing = tmp_path / "missing.csv"
    code = main(["export", kick, "--units", "robot", "--robots", str(robots), "-o", str(missing)])
    assert code == 1 and not missing.exists()
    err = capsys.readouterr().err
    assert "units: robot darwin_op has no [joint_map]" in err and "Traceback" not in err
    assert main(["export", kick, "--robots", str(robots), "-o", str(missing)]) == 0


def test_export_samples_pass_through_a_via_pose(tmp_path: Path, darwin: Robot) -> None:
    """A via pose's kick file, exported by the CLI at 1 kHz: the exported joint angles at the via
    time put the foot (forward kinematics, pinocchio) on the via pose."""
    plain = on_grid(load_kick(KICKS / "darwin_op" / "front_right.json"))
    kick = with_via(plain, 4, "right_foot", 0.5, z=0.02, x=-0.01)
    path = tmp_path / "via.json"
    save_kick(kick, path)
    out = tmp_path / "via_export.json"
    assert main(["export", str(path), "--format", "json", "--rate", "1000", "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    t = np.asarray(doc["time_s"])
    q = np.asarray(doc["q_rad"])
    t_via = float(np.sum([e.duration for e in kick.elements[:4]])) + 0.5 * kick.elements[4].duration
    s = int(np.argmin(np.abs(t - t_via)))
    assert abs(t[s] - t_via) < 1e-9
    traj = generate(kick, darwin, rate=1000)
    torso = pose_to_transform(traj.torso[s])
    sole = torso @ sole_in_torso(darwin, "right", q[s : s + 1, darwin.leg_index["right"]])[0]
    want = kick.elements[4].via[0].pose
    np.testing.assert_allclose(sole[:3, 3], [want.x, want.y, want.z], atol=1e-5)
    before = generate(plain, darwin, rate=1000)
    assert np.abs(q[s] - before.q[s]).max() > np.radians(1.0)  # the via changed the export


def test_exports_carry_the_arm_targets_in_robot_units(darwin: Robot, front_right: Kick) -> None:
    """An arm target shows in the export's arm column: radians in the CSV, the servo's ticks in
    robot units (the joint map's conversion of the same angle)."""
    from ..motion.test_trajectory import with_arms

    kick = with_arms(front_right, {1: {"l_sho_pitch": -45.0}})
    traj = generate(kick, darwin, rate=100)
    end = int(np.flatnonzero(traj.element == 1)[-1])
    j = darwin.joint_names.index("l_sho_pitch")
    text = export_bytes(kick, traj, "csv").decode()
    csv = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    assert np.degrees(csv[end, 1 + j]) == pytest.approx(-45.0, abs=0.5)
    assert jm_ticks(darwin, csv[end, 1:])[j] != jm_ticks(darwin, darwin.q_stance)[j]
    robot_csv = export_bytes(kick, traj, "csv", "robot", darwin.joint_map).decode()
    ticks = np.loadtxt(io.StringIO(robot_csv), delimiter=",", skiprows=1)
    assert ticks[end, 1 + j] == jm_ticks(darwin, traj.q[end])[j]


def jm_ticks(robot: Robot, q: np.ndarray) -> np.ndarray:
    assert robot.joint_map is not None
    return robot.joint_map.to_robot(q[None])[0]
