"""Where server/editor/meshes.py looks for a robot's mesh files: the roots in
KICK_DESIGNER_MESHES, then only the project's own ``<repository root>/../shared/meshes``; a file
counts only as a regular file inside its root (no link out of it, no FIFO)."""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

from designer.robot.platform import DEFAULT_ROBOTS_DIR, load_robot
from server.editor import meshes
from server.editor.meshes import (
    ENV_VAR,
    MANIFEST,
    MeshSet,
    find_mesh_set,
    mesh_roots,
    read_manifest,
)

from ...conftest import ROOT

PARTS = read_manifest(DEFAULT_ROBOTS_DIR / "op3" / MANIFEST)


def plant_set(root: Path) -> Path:
    """An op3 mesh set (empty files: the lookup reads none) in ``root/op3``."""
    folder = root / "op3"
    folder.mkdir(parents=True)
    for part in PARTS:
        (folder / part.file).write_bytes(b"")
    return folder


@pytest.fixture
def no_shared(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """No environment roots and no shared folder: each test names its own roots."""
    monkeypatch.delenv(ENV_VAR, raising=False)
    monkeypatch.setattr(meshes, "SHARED_MESHES", tmp_path / "no_shared_meshes")


def test_the_shared_root_is_the_repositorys_sibling() -> None:
    assert ROOT.parent / "shared" / "meshes" == meshes.SHARED_MESHES


def test_roots_are_the_environments_then_the_shared_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_shared: None
) -> None:
    a, b, shared = tmp_path / "a", tmp_path / "b", tmp_path / "shared"
    monkeypatch.setenv(ENV_VAR, os.pathsep.join([str(a), "", str(b)]))
    assert mesh_roots() == [a, b]  # the shared folder is missing: not listed
    shared.mkdir()
    monkeypatch.setattr(meshes, "SHARED_MESHES", shared)
    assert mesh_roots() == [a, b, shared]
    plant_set(b)
    found = find_mesh_set(load_robot("op3"))
    assert found == MeshSet("op3", b / "op3", PARTS)


def test_no_folder_above_the_robots_is_searched(tmp_path: Path, no_shared: None) -> None:
    # robots in tmp/project/robots and a complete set in tmp/shared/meshes and
    # tmp/project/shared/meshes: beside and above the robots folder, neither is a root
    robots = tmp_path / "project" / "robots"
    shutil.copytree(DEFAULT_ROBOTS_DIR / "op3", robots / "op3")
    plant_set(tmp_path / "shared" / "meshes")
    plant_set(tmp_path / "project" / "shared" / "meshes")
    assert mesh_roots() == []
    assert find_mesh_set(load_robot("op3", robots)) is None


def test_a_link_out_of_the_root_is_not_a_mesh_file(tmp_path: Path, no_shared: None) -> None:
    root = tmp_path / "root"
    folder = plant_set(root)
    robot = load_robot("op3")
    assert find_mesh_set(robot, (root,)) is not None
    outside = tmp_path / "elsewhere.stl"
    outside.write_bytes(b"")
    victim = folder / PARTS[0].file
    victim.unlink()
    victim.symlink_to(outside)
    assert find_mesh_set(robot, (root,)) is None
    # a link that stays inside the root is followed
    victim.unlink()
    (root / "spare.stl").write_bytes(b"")
    victim.symlink_to(root / "spare.stl")
    assert find_mesh_set(robot, (root,)) is not None


def test_a_robot_folder_linked_out_of_the_root_is_not_used(tmp_path: Path, no_shared: None):
    real = plant_set(tmp_path / "real")
    root = tmp_path / "root"
    root.mkdir()
    (root / "op3").symlink_to(real, target_is_directory=True)
    assert find_mesh_set(load_robot("op3"), (root,)) is None
    assert find_mesh_set(load_robot("op3"), (tmp_path / "real",)) is not None


def test_a_fifo_in_a_set_is_refused_without_blocking(tmp_path: Path, no_shared: None) -> None:
    root = tmp_path / "root"
    folder = plant_set(root)
    (folder / PARTS[-1].file).unlink()
    os.mkfifo(folder / PARTS[-1].file)
    robot = load_robot("op3")
    found: list[MeshSet | None] = []
    worker = threading.Thread(target=lambda: found.append(find_mesh_set(robot, (root,))))
    worker.daemon = True
    worker.start()
    worker.join(timeout=30)  # hang guard: opening a FIFO would never return
    assert found == [None]
