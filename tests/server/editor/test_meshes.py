"""The robots' visual meshes (server/editor/meshes.py): manifests, the view model, and placement.

The mesh files are not in the repository: placement is checked on the real sets when they are
found (``KICK_DESIGNER_MESHES`` or ``shared/meshes``), and the plumbing on small sets made here,
with the lookup confined to the test's own folder (:func:`isolated`): these pass with the shared
folder present and without it."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh

import server.editor.meshes
from designer.robot.platform import Robot, list_robots, load_robot
from server.editor.meshes import (
    ENV_VAR,
    MANIFEST,
    MESH_GROUP,
    PRIMITIVE_GROUP,
    MeshManifestError,
    MeshSet,
    find_mesh_set,
    read_manifest,
    read_primitive_bodies,
    view_model,
)

from ...conftest import ROOT

ROBOTS = ROOT / "robots"
WITH_MESHES = ("op3", "darwin_op")


def isolate(monkeypatch: pytest.MonkeyPatch, where: Path) -> None:
    """Confine the mesh lookup to ``$KICK_DESIGNER_MESHES`` (unset here): the shared folder,
    present or not, is not seen (``server.editor.meshes.SHARED_MESHES`` pointed at ``where``, which
    does not exist)."""
    monkeypatch.delenv(ENV_VAR, raising=False)
    monkeypatch.setattr(server.editor.meshes, "SHARED_MESHES", where / "no_shared_meshes")


@pytest.fixture
def isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Iterator[None]:
    """The lookup confined to the test's own folders (:func:`isolate`)."""
    isolate(monkeypatch, tmp_path)
    yield


def write_small_set(robot_id: str, root: Path) -> Path:
    """A mesh set of 2 cm cubes, one per manifest file (the real files are not shipped)."""
    folder = root / robot_id
    folder.mkdir(parents=True)
    for part in read_manifest(ROBOTS / robot_id / MANIFEST):
        trimesh.creation.box(extents=(0.02, 0.02, 0.02)).export(folder / part.file)
    return folder


@pytest.fixture
def small_op3(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, isolated: None) -> Path:
    folder = write_small_set("op3", tmp_path)
    monkeypatch.setenv(ENV_VAR, str(tmp_path))
    return folder


def test_the_isolation_hides_the_shared_folder(isolated: None) -> None:
    for robot_id in WITH_MESHES:
        assert find_mesh_set(load_robot(robot_id)) is None


def test_every_manifest_names_bodies_of_its_model() -> None:
    found = 0
    for robot_id in list_robots():
        manifest = ROBOTS / robot_id / MANIFEST
        if not manifest.exists():
            continue
        found += 1
        model = load_robot(robot_id).mj_model
        for part in read_manifest(manifest):
            assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, part.body) >= 0, part
    assert found == len(WITH_MESHES)


@pytest.mark.parametrize("robot_id", WITH_MESHES)
def test_every_moving_body_is_drawn(robot_id: str) -> None:
    """A body with primitive geoms and no mesh would vanish when the meshes are shown."""
    manifest = ROBOTS / robot_id / MANIFEST
    drawn = {p.body for p in read_manifest(manifest)} | set(read_primitive_bodies(manifest))
    model = load_robot(robot_id).mj_model
    shaped = {model.body(int(b)).name for b in model.geom_bodyid if b > 0}
    assert shaped - drawn == set()


@pytest.mark.parametrize("robot_id", WITH_MESHES)
def test_view_model_adds_meshes_without_changing_the_physics(
    robot_id: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, isolated: None
) -> None:
    folder = write_small_set(robot_id, tmp_path)
    monkeypatch.setenv(ENV_VAR, str(tmp_path))
    robot = load_robot(robot_id)
    meshes = find_mesh_set(robot)
    assert meshes is not None and meshes.folder == folder
    m, base = view_model(robot, meshes), robot.mj_model
    # one mesh geom per part, and a copy of each geom of the `primitives` bodies
    kept = read_primitive_bodies(robot.folder / MANIFEST)
    copies = sum(1 for g in range(base.ngeom) if base.body(int(base.geom_bodyid[g])).name in kept)
    assert m.ngeom == base.ngeom + len(meshes.parts) + copies
    added = m.geom_group == MESH_GROUP
    assert added.sum() == len(meshes.parts) + copies
    assert (m.geom_type[added] == mujoco.mjtGeom.mjGEOM_MESH).sum() == len(meshes.parts)
    for name in kept:  # the copies: the same shapes where the primitives are
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        mine = np.flatnonzero(m.geom_bodyid == b)
        own, shown = mine[m.geom_group[mine] == PRIMITIVE_GROUP], mine[added[mine]]
        assert len(own) == len(shown) >= 1
        np.testing.assert_allclose(m.geom_size[shown], m.geom_size[own])
        np.testing.assert_allclose(m.geom_pos[shown], m.geom_pos[own], atol=1e-12)
    assert not m.geom_contype[added].any() and not m.geom_conaffinity[added].any()
    # masses, inertias and centres of mass are the physics model's
    np.testing.assert_array_equal(m.body_mass, base.body_mass)
    np.testing.assert_allclose(m.body_inertia, base.body_inertia, rtol=1e-12)
    np.testing.assert_allclose(m.body_ipos, base.body_ipos, atol=1e-12)
    assert m.nq == base.nq and m.nbody == base.nbody
    # the robot's own model is untouched
    assert robot.mj_model.ngeom == base.ngeom and robot.mj_model.nmesh == 0


def test_an_incomplete_set_leaves_the_primitives(small_op3: Path) -> None:
    assert find_mesh_set(load_robot("op3")) is not None
    next(small_op3.glob("*.stl")).unlink()
    assert find_mesh_set(load_robot("op3")) is None
    assert find_mesh_set(load_robot("nao")) is None  # no manifest


def test_a_broken_mesh_file_leaves_the_primitives(
    small_op3: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from server.editor.meshes import model_to_draw

    robot = load_robot("op3")
    assert model_to_draw(robot)[1]
    other = tmp_path / "broken"  # a new root: not the model cached for the first
    shutil.copytree(small_op3, other / "op3")
    next((other / "op3").glob("*.stl")).write_bytes(b"not an STL")
    monkeypatch.setenv(ENV_VAR, str(other))
    model, has_meshes = model_to_draw(robot)
    assert not has_meshes and model.ngeom == robot.mj_model.ngeom


def test_a_malformed_manifest_names_field_and_rule(tmp_path: Path) -> None:
    bad = tmp_path / MANIFEST
    bad.write_text('[[mesh]]\nfile = "../x.stl"\nbody = "torso"\n')
    with pytest.raises(MeshManifestError, match="'file' must be a bare name"):
        read_manifest(bad)
    bad.write_text('[[mesh]]\nfile = "x.stl"\nbody = "torso"\npos = [0, 0]\n')
    with pytest.raises(MeshManifestError, match="'pos' must be a list of 3 numbers"):
        read_manifest(bad)
    bad.write_text('[[mesh]]\nfile = "x.stl"\nbody = "torso"\nquat = [1, 1, 0, 0]\n')
    with pytest.raises(MeshManifestError, match="unit quaternion"):
        read_manifest(bad)
    bad.write_text('primitives = "l_lower_arm"\n[[mesh]]\nfile = "x.stl"\nbody = "torso"\n')
    with pytest.raises(MeshManifestError, match="'primitives' must be a list of MJCF body names"):
        read_primitive_bodies(bad)


# ---------------------------------------------------------------------- the real mesh set


def real_set(robot_id: str) -> tuple[Robot, MeshSet]:
    robot = load_robot(robot_id)
    meshes = find_mesh_set(robot)
    if meshes is None:
        pytest.skip(f"no {robot_id} mesh set found ({ENV_VAR} or shared/meshes/{robot_id})")
    return robot, meshes


def world_vertices(m: mujoco.MjModel, d: mujoco.MjData, geom: int | np.integer) -> np.ndarray:
    """A mesh geom's vertices in the world (MuJoCo recentres meshes: through geom_xpos/xmat)."""
    mesh = m.geom_dataid[geom]
    a, n = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
    return d.geom_xpos[geom] + m.mesh_vert[a : a + n] @ d.geom_xmat[geom].reshape(3, 3).T


FEET = {"op3": ("l_foot", "r_foot"), "darwin_op": ("l_foot", "r_foot")}
FOOT_CENTRE_MM = {"op3": 3.0, "darwin_op": 3.0}
"""How far (mm) the foot mesh's outline centre may lie from the model's sole box (DARwIn-OP's:
robot.urdf's, 9.5 mm outboard of the ankle)."""


def posed(robot: Robot, m: mujoco.MjModel, pose: str) -> mujoco.MjData:
    d = mujoco.MjData(m)
    d.qpos[3] = 1.0
    if pose == "stance":
        d.qpos[m.jnt_qposadr[1:]] = robot.q_stance
    mujoco.mj_kinematics(m, d)
    return d


@pytest.mark.parametrize("robot_id", WITH_MESHES)
@pytest.mark.parametrize("pose", ["zero", "stance"])
def test_foot_meshes_rest_on_the_sole_plane(robot_id: str, pose: str) -> None:
    robot, meshes = real_set(robot_id)
    m = view_model(robot, meshes)
    d = posed(robot, m, pose)
    for side, body in zip(("left", "right"), FEET[robot_id], strict=True):
        sole = d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{side}_sole")]
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        geoms = [g for g in np.flatnonzero(m.geom_bodyid == b) if m.geom_group[g] == MESH_GROUP]
        assert geoms, body
        v = np.concatenate([world_vertices(m, d, g) for g in geoms])
        normal = d.xmat[b].reshape(3, 3)[:, 2]
        heights = (v - sole) @ normal
        assert abs(heights.min()) < 0.002  # the mesh's lowest point on the sole plane, ±2 mm
        # and the sole's outline: the mesh spans the collision box's length and width (±3 mm)
        box = next(g for g in np.flatnonzero(m.geom_bodyid == b) if m.geom_group[g] == 0)
        R = d.geom_xmat[box].reshape(3, 3)
        local = ((v - d.geom_xpos[box]) @ R)[:, :2]
        lo, hi = local.min(axis=0), local.max(axis=0)
        np.testing.assert_allclose(hi - lo, 2 * m.geom_size[box][:2], atol=0.003)
        assert np.abs((hi + lo) / 2).max() < FOOT_CENTRE_MM[robot_id] / 1000, (body, lo, hi)


@pytest.mark.parametrize("robot_id", WITH_MESHES)
def test_meshes_overlap_their_primitives_and_stay_near_their_bodies(robot_id: str) -> None:
    robot, meshes = real_set(robot_id)
    m = view_model(robot, meshes)
    d = posed(robot, m, "zero")
    for b in range(1, m.nbody):
        mesh_geoms = [
            g
            for g in np.flatnonzero(m.geom_bodyid == b)
            if m.geom_group[g] == MESH_GROUP and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
        ]
        if not mesh_geoms:
            continue
        v = np.concatenate([world_vertices(m, d, g) for g in mesh_geoms])
        lo, hi = v.min(axis=0), v.max(axis=0)
        # the body's origin (its joint) lies within 3 cm of the mesh's box
        origin = d.xpos[b]
        assert (origin > lo - 0.03).all() and (origin < hi + 0.03).all(), m.body(b).name
        # the body's primitives (centre of each) lie inside the mesh's box, 1 cm slack
        for g in np.flatnonzero(m.geom_bodyid == b):
            if m.geom_group[g] == PRIMITIVE_GROUP:
                c = d.geom_xpos[g]
                assert (c > lo - 0.01).all() and (c < hi + 0.01).all(), m.geom(g).name
        # and the mesh's centre lies within the box of the body's primitives, 1 cm slack
        own = [g for g in np.flatnonzero(m.geom_bodyid == b) if m.geom_group[g] == 0]
        if own:
            rbound = np.array([m.geom_rbound[g] for g in own])[:, None]
            centres = np.array([d.geom_xpos[g] for g in own])
            plo, phi = (centres - rbound).min(axis=0), (centres + rbound).max(axis=0)
            c = v.mean(axis=0)
            assert (c > plo - 0.01).all() and (c < phi + 0.01).all(), m.body(b).name


# ----------------------------------------------------- darwin_op's poses, from its URDF

URDF_AT_MODEL_ZERO_DEG = {
    "LShoulderRoll": 45.0,
    "RShoulderRoll": -45.0,
    "LElbow": 90.0,
    "RElbow": -90.0,
}
"""robot.urdf's joint angles at this model's q = 0 (arms down, elbows straight): the joint map's
offsets (``platform.toml`` ``[joint_map]``; the URDF's zero is the servo centre)."""


def urdf_poses(robot: Robot, urdf: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each link's pose (pos m, quat w x y z) in its MJCF body's frame, derived from the URDF
    as ``robots/darwin_op/meshes.toml`` says: the two models put one over the other at the
    hips, then each link moved perpendicular to its joint axis onto the MJCF joint's axis."""
    import tomllib

    import pinocchio as pin

    pm = pin.buildModelFromUrdf(str(urdf))
    pd = pm.createData()
    q = pin.neutral(pm)
    mj = robot.joint_map
    assert mj is not None
    for name, deg in URDF_AT_MODEL_ZERO_DEG.items():
        q[pm.joints[pm.getJointId(name)].idx_q] = np.radians(deg)
    pin.forwardKinematics(pm, pd, q)
    pin.updateFramePlacements(pm, pd)
    m = robot.mj_model
    d = posed(robot, m, "zero")

    def anchor(body: str) -> tuple[np.ndarray, np.ndarray]:
        j = m.body_jntadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)]
        return d.xanchor[j], d.xaxis[j]

    hips_mj = np.mean([anchor(b)[0] for b in ("l_thigh", "r_thigh")], axis=0)
    hips_urdf = np.mean(
        [pd.oMi[pm.getJointId(j)].translation for j in ("LHipPitch", "RHipPitch")], axis=0
    )
    shift = hips_mj - hips_urdf
    entries = tomllib.loads((robot.folder / MANIFEST).read_text())["mesh"]
    out = {}
    for entry in entries:
        frame = pm.frames[pm.getFrameId(entry["link"])]
        link = pd.oMf[pm.getFrameId(entry["link"])]
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, entry["body"])
        move = np.zeros(3)
        if frame.parentJoint > 0:  # a moving link: onto the MJCF joint's axis
            joint = pd.oMi[frame.parentJoint]
            where, axis = anchor(entry["body"])
            assert abs(abs(joint.rotation[:, 2] @ axis) - 1) < 1e-6, entry["link"]  # parallel
            gap = where - (joint.translation + shift)
            move = gap - (gap @ axis) * axis
        Rb = d.xmat[b].reshape(3, 3)
        pos = Rb.T @ (link.translation + shift + move - d.xpos[b])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (Rb.T @ link.rotation).flatten())
        out[entry["file"]] = (pos, quat)
    return out


def test_darwin_op_poses_are_the_urdf_link_frames() -> None:
    robot, meshes = real_set("darwin_op")
    urdf = meshes.folder / "robot.urdf"
    if not urdf.is_file():
        pytest.skip(f"no {urdf}")
    want = urdf_poses(robot, urdf)
    parts = {p.file: p for p in meshes.parts}
    assert set(want) == set(parts)
    for file, (pos, quat) in want.items():
        np.testing.assert_allclose(parts[file].pos, pos, atol=2e-6, err_msg=file)
        same = min(
            np.abs(np.subtract(parts[file].quat, quat)).max(),
            np.abs(np.add(parts[file].quat, quat)).max(),
        )  # q and -q: one rotation
        assert same < 2e-6, (file, parts[file].quat, quat)


def test_darwin_op_arms_hang_straight_down_at_the_urdf_angles() -> None:
    """The URDF angles used for this model's zero pose put the arms where this model's are."""
    robot, meshes = real_set("darwin_op")
    m = view_model(robot, meshes)
    d = posed(robot, m, "zero")
    for side in "lr":
        upper = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{side}_upper_arm")
        g = next(
            g
            for g in np.flatnonzero(m.geom_bodyid == upper)
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
        )
        v = world_vertices(m, d, g)
        extent = v.max(axis=0) - v.min(axis=0)
        assert extent[2] > 2 * max(extent[0], extent[1]) * 0.9, extent  # long along z: down
        assert v[:, 2].mean() < d.xpos[upper][2]  # below the shoulder
