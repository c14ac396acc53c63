"""``kick-designer meshes prepare`` (server/editor/mesh_prepare.py): a mesh set built from sources.

The sources are made here: trimesh primitives written as STL in millimetres with a licence file,
for a copy of darwin_op's folder whose manifest names them."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from designer.cli import main
from designer.robot.platform import load_robot
from server.editor.mesh_prepare import MeshPrepareError, prepare
from server.editor.meshes import ENV_VAR, find_mesh_set, view_model

from .test_meshes import ROBOTS, isolate

LICENCE = "LICENSE.test"
FACES = 1000
MANIFEST = f"""
source_units = "mm"
faces = {FACES}
licences = ["{LICENCE}"]

[[mesh]]
file = "ball.stl"
source = "Ball.STL"
body = "torso"

[[mesh]]
file = "box.stl"
source = "parts/box.stl"
body = "l_foot"
pos = [0, 0, -0.02]
"""


def load(path: Path) -> trimesh.Trimesh:
    mesh = trimesh.load(path, force="mesh")
    assert isinstance(mesh, trimesh.Trimesh)
    return mesh


def ball_mm() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=4, radius=30.0)  # 5120 faces, mm


def box_mm() -> trimesh.Trimesh:
    return trimesh.creation.box(extents=(100.0, 60.0, 8.0))  # 12 faces, mm


@pytest.fixture
def robots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A robots folder whose darwin_op names the two sources above (lookup confined to the
    test's folders)."""
    isolate(monkeypatch, tmp_path)
    root = tmp_path / "robots"
    shutil.copytree(ROBOTS / "darwin_op", root / "darwin_op")
    (root / "darwin_op" / "meshes.toml").write_text(MANIFEST)
    return root


@pytest.fixture
def sources(tmp_path: Path) -> Path:
    src = tmp_path / "sources"
    (src / "parts").mkdir(parents=True)
    ball_mm().export(src / "Ball.STL")
    box_mm().export(src / "parts" / "box.stl")
    (src / LICENCE).write_text("Licence of the test's meshes\n")
    return src


def test_prepare_scales_decimates_and_copies_the_licence(
    robots: Path, sources: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    robot = load_robot("darwin_op", str(robots))
    out = tmp_path / "meshes"
    folder, written = prepare(robot, sources, out)
    assert folder == out / "darwin_op"
    assert sorted(p.name for p in folder.iterdir()) == [LICENCE, "ball.stl", "box.stl"]
    assert (folder / LICENCE).read_bytes() == (sources / LICENCE).read_bytes()
    ball, box = load(folder / "ball.stl"), load(folder / "box.stl")
    # metres, the shape kept: bounds within 0.6 mm (1 % of 60 mm) of the source's / 1000
    np.testing.assert_allclose(ball.bounds, ball_mm().bounds / 1000, atol=0.0006)
    np.testing.assert_allclose(box.bounds, box_mm().bounds / 1000, atol=1e-9)
    radii = np.linalg.norm(ball.vertices, axis=1)  # every vertex on the sphere, ±0.6 mm
    assert np.abs(radii - 0.030).max() < 0.0006
    # decimated to the budget where it had more, untouched where not
    assert len(ball_mm().faces) > FACES >= len(ball.faces) > FACES // 2
    assert len(box.faces) == 12
    assert ball.is_watertight
    assert {m.file: (m.source_faces, m.faces) for m in written} == {
        "ball.stl": (5120, len(ball.faces)),
        "box.stl": (12, 12),
    }
    # the set is the one the editor then finds and draws
    monkeypatch.setenv(ENV_VAR, str(out))
    meshes = find_mesh_set(robot)
    assert meshes is not None and meshes.folder == folder
    assert view_model(robot, meshes).nmesh == 2
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no work folders left


def test_the_command_writes_to_the_first_lookup_root(
    robots: Path, sources: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    first, second = tmp_path / "first", tmp_path / "second"
    monkeypatch.setenv(ENV_VAR, os.pathsep.join([str(first), str(second)]))
    args = ["meshes", "prepare", "--robots", str(robots), "--robot", "darwin_op", str(sources)]
    assert main(args) == 0
    assert (first / "darwin_op" / "ball.stl").is_file() and not second.exists()
    out = capsys.readouterr().out
    assert "ball.stl: 5120 -> " in out and f"wrote 2 meshes to {first / 'darwin_op'}" in out
    # -o: elsewhere; and a second run replaces the set
    assert main([*args, "-o", str(second)]) == 0
    assert main([*args, "-o", str(second)]) == 0
    assert sorted(p.name for p in (second / "darwin_op").iterdir()) == [
        LICENCE,
        "ball.stl",
        "box.stl",
    ]


def run_failing(robots: Path, sources: Path, out: Path, capsys) -> str:
    args = ["meshes", "prepare", "--robots", str(robots), "--robot", "darwin_op", str(sources)]
    assert main([*args, "-o", str(out)]) == 2
    return capsys.readouterr().err


def test_bad_sources_are_refused_by_name_and_leave_the_set(
    robots: Path, sources: Path, tmp_path: Path, capsys
) -> None:
    out = tmp_path / "meshes"
    robot = load_robot("darwin_op", str(robots))
    folder, _ = prepare(robot, sources, out)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    manifest = robots / "darwin_op" / "meshes.toml"

    (sources / "parts" / "box.stl").unlink()  # a missing source file
    err = run_failing(robots, sources, out, capsys)
    assert "no source file 'parts/box.stl'" in err and "Traceback" not in err
    (sources / "parts" / "box.stl").write_bytes(b"solid nothing here\n")  # not a mesh
    assert "parts/box.stl: not a mesh" in run_failing(robots, sources, out, capsys)
    (sources / "parts" / "box.stl").write_text("a text file")
    assert "box.stl: not a mesh" in run_failing(robots, sources, out, capsys)
    box_mm().export(sources / "parts" / "box.stl")

    manifest.write_text(MANIFEST.replace('source_units = "mm"', 'source_units = "m"'))
    err = run_failing(robots, sources, out, capsys)  # millimetres read as metres
    assert "Ball.STL: 60 m across" in err and "units are not 'm'" in err
    manifest.write_text(MANIFEST.replace('source_units = "mm"', 'source_units = "inch"'))
    err = run_failing(robots, sources, out, capsys)
    assert "'source_units' must be one of ['m', 'mm'], got 'inch'" in err
    manifest.write_text(MANIFEST.replace('source = "Ball.STL"', 'source = "../Ball.STL"'))
    assert "'source' must be a file name or a relative path" in run_failing(
        robots, sources, out, capsys
    )
    manifest.write_text(MANIFEST.replace(f'licences = ["{LICENCE}"]', ""))
    assert "'licences' must list the licence files" in run_failing(robots, sources, out, capsys)
    manifest.write_text(MANIFEST)
    (sources / LICENCE).unlink()
    assert f"no source file '{LICENCE}'" in run_failing(robots, sources, out, capsys)

    # every refusal left the set as it was, and no work folder behind
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert [p.name for p in out.iterdir()] == ["darwin_op"]


def test_a_robot_without_a_manifest_is_refused(tmp_path: Path) -> None:
    with pytest.raises(MeshPrepareError, match=r"nao: no meshes\.toml"):
        prepare(load_robot("nao"), tmp_path, tmp_path / "out")


def test_the_shipped_manifests_hold_a_build_plan() -> None:
    from server.editor.mesh_prepare import read_plan

    for robot_id in ("op3", "darwin_op"):
        plan = read_plan(ROBOTS / robot_id / "meshes.toml")
        assert plan.licences and plan.files
    assert read_plan(ROBOTS / "op3" / "meshes.toml").scale == 0.001
    assert read_plan(ROBOTS / "darwin_op" / "meshes.toml").scale == 1.0


def test_the_core_library_does_not_import_the_mesh_tools() -> None:
    code = (
        "import sys, designer, designer.cli, designer.commands.meshes; "
        "print(sorted(m for m in ('trimesh', 'server', 'fast_simplification') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
