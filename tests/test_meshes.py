"""The robots' visual meshes (server/meshes.py): manifests, the view model, and placement.

The mesh files are not in the repository: placement is checked on the real set when one is found
(``KICK_DESIGNER_MESHES`` or ``shared/meshes``), and the plumbing on a small set made here."""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh

from designer.platform import Robot, list_robots, load_robot
from server.meshes import (
    ENV_VAR,
    MANIFEST,
    MESH_GROUP,
    MeshManifestError,
    MeshSet,
    find_mesh_set,
    read_manifest,
    view_model,
)

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def write_small_set(robot_id: str, root: Path) -> Path:
    """A mesh set of 2 cm cubes, one per manifest file (the real files are not shipped)."""
    folder = root / robot_id
    folder.mkdir(parents=True)
    for part in read_manifest(ROBOTS / robot_id / MANIFEST):
        trimesh.creation.box(extents=(0.02, 0.02, 0.02)).export(folder / part.file)
    return folder


@pytest.fixture
def small_op3(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = write_small_set("op3", tmp_path)
    monkeypatch.setenv(ENV_VAR, str(tmp_path))
    return folder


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
    assert found >= 1  # op3


def test_view_model_adds_meshes_without_changing_the_physics(small_op3: Path) -> None:
    robot = load_robot("op3")
    meshes = find_mesh_set(robot)
    assert meshes is not None and meshes.folder == small_op3
    m, base = view_model(robot, meshes), robot.mj_model
    assert m.ngeom == base.ngeom + len(meshes.parts)
    added = m.geom_group == MESH_GROUP
    assert added.sum() == len(meshes.parts)
    assert (m.geom_type[added] == mujoco.mjtGeom.mjGEOM_MESH).all()
    assert not m.geom_contype[added].any() and not m.geom_conaffinity[added].any()
    # masses, inertias and centres of mass are the physics model's
    np.testing.assert_array_equal(m.body_mass, base.body_mass)
    np.testing.assert_allclose(m.body_inertia, base.body_inertia, rtol=1e-12)
    np.testing.assert_allclose(m.body_ipos, base.body_ipos, atol=1e-12)
    assert m.nq == base.nq and m.nbody == base.nbody
    # the robot's own model is untouched
    assert robot.mj_model.ngeom == base.ngeom and robot.mj_model.nmesh == 0


def test_an_incomplete_set_leaves_the_primitives(small_op3: Path) -> None:
    next(small_op3.glob("*.stl")).unlink()
    assert find_mesh_set(load_robot("op3")) is None
    assert find_mesh_set(load_robot("darwin_op")) is None  # no manifest


def test_a_broken_mesh_file_leaves_the_primitives(
    small_op3: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from server.meshes import model_to_draw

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


@pytest.mark.parametrize("pose", ["zero", "stance"])
def test_op3_foot_meshes_rest_on_the_sole_plane(pose: str) -> None:
    robot, meshes = real_set("op3")
    m = view_model(robot, meshes)
    d = mujoco.MjData(m)
    d.qpos[3] = 1.0
    if pose == "stance":
        d.qpos[m.jnt_qposadr[1:]] = robot.q_stance
    mujoco.mj_kinematics(m, d)
    for side, body in (("left", "l_foot"), ("right", "r_foot")):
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
        local = (v - d.geom_xpos[box]) @ R
        half = m.geom_size[box][:2]
        np.testing.assert_allclose(local[:, 0].min(), -half[0], atol=0.003)
        np.testing.assert_allclose(local[:, 0].max(), half[0], atol=0.003)
        np.testing.assert_allclose(local[:, 1].min(), -half[1], atol=0.003)
        np.testing.assert_allclose(local[:, 1].max(), half[1], atol=0.003)


def test_op3_meshes_overlap_their_primitives_and_stay_near_their_bodies() -> None:
    robot, meshes = real_set("op3")
    m = view_model(robot, meshes)
    d = mujoco.MjData(m)
    d.qpos[3] = 1.0
    mujoco.mj_kinematics(m, d)
    for b in range(1, m.nbody):
        mesh_geoms = [g for g in np.flatnonzero(m.geom_bodyid == b) if m.geom_group[g] == 1]
        if not mesh_geoms:
            continue
        v = np.concatenate([world_vertices(m, d, g) for g in mesh_geoms])
        lo, hi = v.min(axis=0), v.max(axis=0)
        # the body's origin (its joint) lies within 3 cm of the mesh's box
        origin = d.xpos[b]
        assert (origin > lo - 0.03).all() and (origin < hi + 0.03).all(), m.body(b).name
        # the body's primitives (centre of each) lie inside the mesh's box, 1 cm slack
        for g in np.flatnonzero(m.geom_bodyid == b):
            if m.geom_group[g] == 0:
                c = d.geom_xpos[g]
                assert (c > lo - 0.01).all() and (c < hi + 0.01).all(), m.geom(g).name
