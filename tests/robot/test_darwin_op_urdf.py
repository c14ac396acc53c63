"""darwin_op's model.xml held to ROBOTIS' DARwIn-OP description (``robot.urdf``, BSD, beside the
real meshes; skipped when that folder is not found, as the other real-mesh tests are).

The two models are put one over the other at the hips at this model's q = 0 (the URDF at the
angles of :data:`URDF_AT_MODEL_ZERO_DEG`), as ``tests/server/editor/test_meshes.py`` does for the
meshes; then every URDF link's mass and centre of mass, and every joint's position, are compared
with the MJCF body and joint they match (pinocchio for the URDF's kinematics). What the model
does not take from the URDF, and why, is :data:`KEPT` (robots/darwin_op/README.md, "Mass
properties")."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import fields
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from designer.frames import pose_to_transform
from designer.motion.trajectory import center_of_mass
from designer.robot.platform import Robot, load_robot
from designer.walk.controller import joint_targets
from designer.walk.sample import WalkPoses
from server.editor.meshes import find_mesh_set

URDF_AT_MODEL_ZERO_DEG = {
    "LShoulderRoll": 45.0,
    "RShoulderRoll": -45.0,
    "LElbow": 90.0,
    "RElbow": -90.0,
}
"""robot.urdf's joint angles at this model's q = 0 (the joint map's offsets)."""

SIDES = (("l", "L"), ("r", "R"))
LINKS = {"MP_BODY": "torso", "MP_NECK": "neck", "MP_HEAD": "head"} | {
    f"MP_{urdf}_{S}": f"{s}_{body}"
    for s, S in SIDES
    for urdf, body in (
        ("SHOULDER", "shoulder"), ("ARM_HIGH", "upper_arm"), ("ARM_LOW", "lower_arm"),
        ("PELVIS", "hip_yaw_link"), ("THIGH1", "hip_roll_link"), ("THIGH2", "thigh"),
        ("TIBIA", "shank"), ("ANKLE1", "ankle_link"), ("ANKLE2", "foot"),
    )
}  # fmt: skip
"""URDF link -> MJCF body."""

JOINTS = {"HeadPan": "head_pan", "HeadTilt": "head_tilt"} | {
    f"{S}{urdf}": f"{s}_{mj}"
    for s, S in SIDES
    for urdf, mj in (
        ("ShoulderPitch", "sho_pitch"), ("ShoulderRoll", "sho_roll"), ("Elbow", "el"),
        ("HipYaw", "hip_yaw"), ("HipRoll", "hip_roll"), ("HipPitch", "hip_pitch"),
        ("Knee", "knee"), ("AnklePitch", "ankle_pitch"), ("AnkleRoll", "ankle_roll"),
    )
}  # fmt: skip
"""URDF joint -> MJCF joint."""

BODY_COM_AXES = (2, 0, 1)
"""MP_BODY's COM as the URDF writes it, (-0.0031, -0.0387, -0.0193), is in another axis order
(a y-up frame): read as (z, x, y) it lies 4 mm from the centre of MP_BODY's own collision box
(-0.0235, 0, -0.0353); as written it lies 3.9 cm right of the mid-plane."""

KEPT: dict[str, tuple[str, str]] = {
    "neck": ("com", "URDF's lies outside the neck's collision box"),
    "l_lower_arm": ("com", "URDF's is the joint origin (a placeholder)"),
    "r_lower_arm": ("com", "URDF's is the joint origin (a placeholder)"),
}
for _s in "lr":
    KEPT[f"{_s}_hip_yaw_link"] = ("mass", "URDF 0.167 / 0.197 kg (left / right): a servo pair")
    KEPT[f"{_s}_hip_roll_link"] = ("mass", "URDF 0.119 kg, the thigh's figure repeated")
"""What the model keeps of its own (body -> (figure, why)); robots/darwin_op/README.md."""

LATERAL_ZEROED = {"torso", "head", "ankle_link", "upper_arm"}
"""Bodies whose URDF COM is off the mid-plane (or off mirror symmetry between the sides) by a few
mm with left and right disagreeing: the model keeps them symmetric (README.md)."""


def urdf_path() -> Path:
    robot = load_robot("darwin_op")
    meshes = find_mesh_set(robot)
    if meshes is None or not (meshes.folder / "robot.urdf").is_file():
        pytest.skip("no darwin_op mesh set with robot.urdf (KICK_DESIGNER_MESHES or shared/meshes)")
    return meshes.folder / "robot.urdf"


def urdf_inertials(urdf: Path) -> dict[str, tuple[float, np.ndarray]]:
    """Each URDF link's (mass kg, COM m in the link frame), MP_BODY's axes put right."""
    out = {}
    for link in ET.parse(urdf).getroot().iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass_el, origin = inertial.find("mass"), inertial.find("origin")
        assert mass_el is not None and origin is not None, link.get("name")
        mass = float(mass_el.attrib["value"])
        com = np.array([float(v) for v in origin.attrib["xyz"].split()])
        if link.get("name") == "MP_BODY":
            com = com[list(BODY_COM_AXES)]
        out[str(link.get("name"))] = (mass, com)
    return out


class Overlay:
    """Both models at this model's q = 0, the URDF moved onto the MJCF at the hip pitch axes."""

    def __init__(self, robot: Robot, urdf: Path) -> None:
        self.m = robot.mj_model
        self.d = mujoco.MjData(self.m)
        self.d.qpos[3] = 1.0
        mujoco.mj_kinematics(self.m, self.d)
        self.pm = pin.buildModelFromUrdf(str(urdf))
        self.pd = self.pm.createData()
        q = pin.neutral(self.pm)
        for name, deg in URDF_AT_MODEL_ZERO_DEG.items():
            q[self.pm.joints[self.pm.getJointId(name)].idx_q] = np.radians(deg)
        pin.forwardKinematics(self.pm, self.pd, q)
        pin.updateFramePlacements(self.pm, self.pd)
        hips = ("l_hip_pitch", "r_hip_pitch")
        mj = np.mean([self.anchor(j)[0] for j in hips], axis=0)
        ur = np.mean([self.urdf_joint(j)[0] for j in ("LHipPitch", "RHipPitch")], axis=0)
        self.shift = mj - ur

    def anchor(self, joint: str) -> tuple[np.ndarray, np.ndarray]:
        j = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, joint)
        return self.d.xanchor[j].copy(), self.d.xaxis[j].copy()

    def urdf_joint(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        placement = self.pd.oMi[self.pm.getJointId(name)]
        return placement.translation.copy(), placement.rotation[:, 2].copy()

    def urdf_com_local(self, link: str, com: np.ndarray) -> np.ndarray:
        """A URDF link's COM in its MJCF body's frame (m)."""
        world = self.pd.oMf[self.pm.getFrameId(link)].act(com) + self.shift
        b = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, LINKS[link])
        return np.asarray(self.d.xmat[b].reshape(3, 3).T @ (world - self.d.xpos[b]))

    def sign(self, urdf: str, mjcf: str) -> float:
        """+1 or -1: the URDF joint's axis along or against the MJCF joint's."""
        dot = float(self.urdf_joint(urdf)[1] @ self.anchor(mjcf)[1])
        assert abs(abs(dot) - 1.0) < 1e-6, (urdf, mjcf, dot)  # parallel axes
        return 1.0 if dot > 0 else -1.0


@pytest.fixture(scope="module")
def overlay() -> Overlay:
    return Overlay(load_robot("darwin_op"), urdf_path())


def test_every_joint_sits_where_the_urdf_puts_it(overlay: Overlay) -> None:
    """Neck and shoulders included (they stood 19-35 mm higher); the hip yaw axis is the one
    exception: the URDF's lies 28.7 mm above the hip roll/pitch point, the model's (the authors'
    leg kinematics, solved by the analytic IK) at it: a vertical axis, so only the yaw link's
    COM would move, and that is taken from the URDF."""
    for urdf, mj in JOINTS.items():
        want = overlay.urdf_joint(urdf)[0] + overlay.shift
        got = overlay.anchor(mj)[0]
        if mj.endswith("hip_yaw"):
            np.testing.assert_allclose(want - got, [0, 0, 0.028652], atol=2e-4, err_msg=urdf)
        else:
            np.testing.assert_allclose(got, want, atol=2e-4, err_msg=urdf)
        overlay.sign(urdf, mj)


def test_link_masses_and_coms_are_robotis(overlay: Overlay) -> None:
    inertials = urdf_inertials(urdf_path())
    m = overlay.m
    for link, body in LINKS.items():
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        mass, com = inertials[link]
        kept = KEPT.get(body, ("", ""))[0]
        if kept != "mass":
            assert m.body_mass[b] == pytest.approx(mass, abs=6e-4), body
        if kept == "com":
            continue
        want = overlay.urdf_com_local(link, com)
        got = m.body_ipos[b]
        if body.removeprefix("l_").removeprefix("r_") in LATERAL_ZEROED:
            assert got[1] == 0.0 and abs(want[1]) < 0.015, body
            want[1] = 0.0
        if body.endswith("_shoulder"):  # left and right COMs in x are copies, not mirrors
            assert got[0] == 0.0 and abs(want[0]) < 0.011, body
            want[0] = 0.0
        np.testing.assert_allclose(got, want, atol=1e-3, err_msg=body)


def test_total_mass_is_robotis_published_figure() -> None:
    """2.9 kg (ROBOTIS' specification); the URDF's 3.22 kg carries eight 10 g placeholder links
    and the hip links of :data:`KEPT`."""
    assert load_robot("darwin_op").mj_model.body_mass.sum() == pytest.approx(2.9, rel=0.01)


AUTHORS_STANCE = (0.295, 20.0, -0.020)
"""The authors' walk stance: bodyHeight m, bodyTilt deg, footX m (Config_OP_Walk.lua)."""


def stance_q(
    robot: Robot, height: float, tilt_deg: float, foot_x: float
) -> tuple[np.ndarray, np.ndarray]:
    """(torso pose (6,), joint angles (nj,)) at a walk stance: torso at ``height`` m pitched
    ``tilt_deg``, the feet ``foot_y_m`` either side under the point ``foot_x`` m from it."""
    w = robot.spec.walk
    torso = np.array([[0.0, 0.0, height, 0.0, np.radians(tilt_deg), 0.0]])
    feet = {s: np.array([[foot_x, k * w.foot_y_m, 0, 0, 0, 0]]) for s, k in (("l", 1), ("r", -1))}
    given = {"t": np.zeros(1), "left": feet["l"], "right": feet["r"], "torso": torso}
    rest = {f.name: np.zeros((1, 2)) for f in fields(WalkPoses) if f.name not in given}
    poses = WalkPoses(**given | rest)  # type: ignore[arg-type]
    q, _ = joint_targets(robot, poses, compensate=False)
    return torso[0], q[0]


def test_whole_body_com_at_the_authors_stance_matches_the_urdf(overlay: Overlay) -> None:
    """At the authors' stance (bodyHeight 0.295, bodyTilt 20 deg) the model's COM (pinocchio on
    the MJCF) and the URDF's (same joint angles, its masses and COMs, MP_BODY's axes put right,
    the placeholder links left out, the model's kept figures in) agree within 0.5 mm forward and
    2 mm sideways and up (the symmetric COMs and the neck kept), and lie over the soles' midpoint
    within 3.5 mm: the authors' footX = -0.020 is the COM's offset (4.8 mm with the former
    guessed COMs)."""
    robot = load_robot("darwin_op")
    torso, q = stance_q(robot, *AUTHORS_STANCE)
    com = center_of_mass(robot, pose_to_transform(torso[None]), q[None])[0]
    T = pose_to_transform(torso)
    pm, pd = overlay.pm, overlay.pd
    qu = pin.neutral(pm)
    for urdf, mj in JOINTS.items():
        offset = np.radians(URDF_AT_MODEL_ZERO_DEG.get(urdf, 0.0))
        qu[pm.joints[pm.getJointId(urdf)].idx_q] = (
            offset + overlay.sign(urdf, mj) * q[robot.joint_names.index(mj)]
        )
    pin.forwardKinematics(pm, pd, qu)
    pin.updateFramePlacements(pm, pd)
    torso_urdf = overlay.d.xpos[mujoco.mj_name2id(overlay.m, mujoco.mjtObj.mjOBJ_BODY, "torso")]
    total, moment = 0.0, np.zeros(3)
    for link, (mass, com_link) in urdf_inertials(urdf_path()).items():
        if link not in LINKS:
            continue  # the placeholders
        kept = KEPT.get(LINKS[link], ("", ""))[0]
        b = mujoco.mj_name2id(overlay.m, mujoco.mjtObj.mjOBJ_BODY, LINKS[link])
        mass = float(overlay.m.body_mass[b]) if kept == "mass" else mass
        where = pd.oMf[pm.getFrameId(link)].act(com_link) + overlay.shift - torso_urdf
        total += mass
        moment += mass * where
    com_urdf = (T[:3, :3] @ (moment / total)) + T[:3, 3]
    assert abs(com[0] - com_urdf[0]) < 5e-4, (com, com_urdf)
    np.testing.assert_allclose(com[1:], com_urdf[1:], atol=2e-3)
    assert abs(com[0] - AUTHORS_STANCE[2]) < 0.0035, com


def test_foot_x_is_the_com_offset_at_the_shipped_stance() -> None:
    """``[walk]`` ``foot_x_m`` is measured, not fitted: the COM's offset from the torso site
    (within 1 mm) at the shipped body height and tilt, the feet under the torso site."""
    robot = load_robot("darwin_op")
    w = robot.spec.walk
    torso, q = stance_q(robot, w.body_height_m, w.body_tilt_deg, 0.0)
    com = center_of_mass(robot, pose_to_transform(torso[None]), q[None])[0]
    assert abs(com[0] - w.foot_x_m) < 0.001, (com, w.foot_x_m)
    assert abs(com[1]) < 1e-3


FOOT_BOX_SIZE_M = (0.008, 0.066, 0.104)
"""robot.urdf's MP_ANKLE2 collision box (thickness, width, length in its link frame)."""
URDF_SOLE_GAP_M = 0.0035
"""robot.urdf's foot box ends 30 mm below the ankle roll axis, its own l_sole frame 33 mm and the
authors' footHeight (this model's sole site, the IK's) 33.5 mm: the model's box keeps ROBOTIS'
size and its place in the sole plane, its bottom on the sole site."""


@pytest.mark.parametrize("side", ["left", "right"])
def test_foot_box_and_sole_polygon_are_robotis(side: str) -> None:
    """The sole's collision box (model.xml) and outline ([foot] polygon) are robot.urdf's
    MP_ANKLE2 box: 0.104 x 0.066 x 0.008 m, centred 9.5 mm outboard of the ankle and 0.5 mm
    behind it (within 0.2 mm), its bottom on the sole plane 33.5 mm below the ankle."""
    overlay = Overlay(load_robot("darwin_op"), urdf_path())  # at q = 0 (the module's is moved)
    s, S = side[0], side[0].upper()
    m, d = overlay.m, overlay.d
    g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{s}_foot")
    link = pin.SE3(overlay.pd.oMf[overlay.pm.getFrameId(f"MP_ANKLE2_{S}")])
    collision = ET.parse(urdf_path()).getroot().find(f"link[@name='MP_ANKLE2_{S}']/collision")
    assert collision is not None
    origin, box = collision.find("origin"), collision.find("geometry/box")
    assert origin is not None and box is not None
    size = np.array([float(v) for v in box.attrib["size"].split()])
    np.testing.assert_allclose(size, FOOT_BOX_SIZE_M)
    centre = link.act(np.array([float(v) for v in origin.attrib["xyz"].split()])) + overlay.shift
    world_size = np.abs(link.rotation) @ size  # the box's extents along world x, y, z
    np.testing.assert_allclose(2 * m.geom_size[g], world_size, atol=1e-6)
    got = d.geom_xpos[g]
    np.testing.assert_allclose(got[:2], centre[:2], atol=2e-4)
    ankle = overlay.anchor(f"{s}_ankle_roll")[0]
    assert abs(ankle[1] - got[1]) == pytest.approx(0.0095, abs=2e-4)
    sole = d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{side}_sole")]
    assert got[2] - m.geom_size[g][2] == pytest.approx(sole[2], abs=1e-9)
    assert (centre[2] - world_size[2] / 2) - sole[2] == pytest.approx(URDF_SOLE_GAP_M, abs=2e-4)
    poly = load_robot("darwin_op").foot_polygon(side)
    lo, hi = got[:2] - sole[:2] - m.geom_size[g][:2], got[:2] - sole[:2] + m.geom_size[g][:2]
    np.testing.assert_allclose(poly.min(axis=0), lo, atol=1e-9)
    np.testing.assert_allclose(poly.max(axis=0), hi, atol=1e-9)
