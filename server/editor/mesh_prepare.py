"""A robot's mesh set built from the user's own copies of its sources (``kick-designer meshes
prepare``).

The robot's ``meshes.toml`` says what the set holds (:mod:`server.editor.meshes`) and, for this,
where each file comes from: ``source_units`` (``"m"`` or ``"mm"``: the sources' length unit),
optional ``faces`` (the most triangles a mesh keeps, default :data:`DEFAULT_FACES`),
``licences`` (the licence files to copy with the set, by the names the set keeps them under),
and per ``[[mesh]]`` an optional ``source`` (the source file's path in SOURCE_DIR, default
``file``). Each source is found in SOURCE_DIR (its name case aside: ``body.STL`` is
``body.stl``), read with
trimesh, scaled to metres, reduced by quadric decimation (fast-simplification, through trimesh)
where it has more than ``faces`` triangles, and written as binary STL. The set appears in
``OUT/<robot id>/`` whole or not at all.

Server-side, not in :mod:`designer`: the sets are drawn by the editor only (physics never uses
them), the manifest and the lookup roots are :mod:`server.editor.meshes`' and trimesh comes with the
``web`` extra; ``import designer`` stays free of it.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from designer.errors import KickDesignerError
from designer.robot.platform import Robot

from .meshes import MANIFEST, MeshManifestError, read_manifest

UNITS = {"m": 1.0, "mm": 0.001}
"""Source length units and their scale to metres."""
DEFAULT_FACES = 2000
LINK_SIZE_M = (0.001, 1.0)
"""The range (m) a robot link's largest extent lies in: outside it, the units are wrong."""


class MeshPrepareError(KickDesignerError):
    """A mesh set that cannot be built: the message names the file or field, the value and
    the rule."""


@dataclass(frozen=True)
class SourceFile:
    """One file of the set and the source file it is made from (a name in SOURCE_DIR)."""

    file: str
    source: str


@dataclass(frozen=True)
class PreparePlan:
    """What ``meshes prepare`` reads from a manifest: the files, the sources' scale to metres,
    the face budget per mesh and the licence files."""

    files: tuple[SourceFile, ...]
    units: str
    scale: float
    faces: int
    licences: tuple[str, ...]


@dataclass(frozen=True)
class PreparedMesh:
    """One mesh written: its faces before and after decimation, the budget, its extent (m)."""

    file: str
    source_faces: int
    faces: int
    budget: int
    extent_m: float


def _relative_name(value: object, where: str, key: str) -> str:
    """``value`` if it is a relative path inside SOURCE_DIR (``/``-separated, no ``..``)."""
    parts = value.split("/") if isinstance(value, str) else []
    if not parts or "\\" in str(value) or any(p in {"", ".", ".."} for p in parts):
        raise MeshPrepareError(
            f"{where}: '{key}' must be a file name or a relative path inside SOURCE_DIR "
            f"(no '..'), got {value!r}"
        )
    return str(value)


def read_plan(manifest: Path) -> PreparePlan:
    """The build plan in ``manifest`` (see the module docstring); :class:`MeshPrepareError`
    naming the field, value and rule when a field is missing or wrong."""
    try:
        parts = read_manifest(manifest)
        data = tomllib.loads(manifest.read_text(encoding="utf-8"))
    except MeshManifestError as exc:
        raise MeshPrepareError(str(exc)) from None
    name = manifest.name
    units = data.get("source_units")
    if units not in UNITS:
        raise MeshPrepareError(
            f"{name}: 'source_units' must be one of {sorted(UNITS)}, got {units!r}"
        )
    faces = data.get("faces", DEFAULT_FACES)
    if not isinstance(faces, int) or isinstance(faces, bool) or not 4 <= faces <= 1_000_000:
        raise MeshPrepareError(f"{name}: 'faces' must be an integer in [4, 1000000], got {faces!r}")
    licences = data.get("licences")
    if not isinstance(licences, list) or not licences:
        raise MeshPrepareError(
            f"{name}: 'licences' must list the licence files kept with the set, got {licences!r}"
        )
    files: dict[str, SourceFile] = {}
    for i, (part, entry) in enumerate(zip(parts, data["mesh"], strict=True)):
        source = _relative_name(entry.get("source", part.file), f"{name} mesh {i}", "source")
        files.setdefault(part.file, SourceFile(part.file, source))
    return PreparePlan(
        files=tuple(files.values()),
        units=str(units),
        scale=UNITS[str(units)],
        faces=faces,
        licences=tuple(_relative_name(v, name, "licences") for v in licences),
    )


def find_source(source_dir: Path, name: str) -> Path:
    """The file ``name`` (a relative path) in ``source_dir``, its last part matched case aside
    (``body.STL`` is ``body.stl``); :class:`MeshPrepareError` when there is none, or more
    than one."""
    exact = source_dir / name
    if exact.is_file():
        return exact
    folder, base = exact.parent, exact.name
    found = (
        [p for p in folder.iterdir() if p.name.lower() == base.lower() and p.is_file()]
        if folder.is_dir()
        else []
    )
    if len(found) == 1:
        return found[0]
    if found:
        names = ", ".join(sorted(p.name for p in found))
        raise MeshPrepareError(f"{source_dir}: {name}: more than one file by that name ({names})")
    raise MeshPrepareError(f"{source_dir}: no source file {name!r} (the manifest names it)")


def convert(source: Path, scale: float, units: str, faces: int) -> tuple[trimesh.Trimesh, int]:
    """The mesh in ``source`` in metres, decimated towards ``faces`` triangles, and its number
    of faces before; :class:`MeshPrepareError` for a file that is not a mesh or whose size says
    its units are not ``units``. The decimation stops above the budget on a mesh of many small
    open parts (ROBOTIS' DARwIn-OP body.STL keeps about 4200): the caller reports it."""
    try:
        mesh = trimesh.load(source, force="mesh", process=True)  # vertices merged
    except (ValueError, NotImplementedError, OSError, KeyError, IndexError) as exc:
        raise MeshPrepareError(f"{source}: not a mesh file trimesh can read ({exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshPrepareError(f"{source}: not a mesh (no triangles read)")
    mesh.apply_scale(scale)
    extent = float(np.max(mesh.extents))
    low, high = LINK_SIZE_M
    if not low <= extent <= high:
        raise MeshPrepareError(
            f"{source}: {extent:.4g} m across in metres from source_units = {units!r}; a robot "
            f"link is {low} to {high} m: the file's units are not {units!r}"
        )
    # degenerate and repeated faces dropped: what lets the decimation reach its budget on CAD
    # exports (trimesh's validate, without its normal repair)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    before = len(mesh.faces)
    if len(mesh.faces) > faces:
        mesh = mesh.simplify_quadric_decimation(face_count=faces)
    return mesh, before


def prepare(robot: Robot, source_dir: Path, out_root: Path) -> tuple[Path, list[PreparedMesh]]:
    """Build ``robot``'s mesh set from ``source_dir`` into ``out_root/<robot id>/`` (replacing
    one there, whole or not at all); the folder and what was written per mesh."""
    manifest = robot.folder / MANIFEST
    if not manifest.is_file():
        raise MeshPrepareError(f"{robot.id}: no {MANIFEST} (this robot has no mesh set)")
    if not source_dir.is_dir():
        raise MeshPrepareError(f"{source_dir}: no such folder (SOURCE_DIR)")
    plan = read_plan(manifest)
    sources = {f.file: find_source(source_dir, f.source) for f in plan.files}
    licences = {name: find_source(source_dir, name) for name in plan.licences}
    out_root.mkdir(parents=True, exist_ok=True)
    target = out_root / robot.id
    work = Path(tempfile.mkdtemp(prefix=f".{robot.id}.new-", dir=out_root))
    try:
        written = []
        for f in plan.files:
            mesh, before = convert(sources[f.file], plan.scale, plan.units, plan.faces)
            mesh.export(work / f.file, file_type="stl")
            extent = float(np.max(mesh.extents))
            written.append(PreparedMesh(f.file, before, len(mesh.faces), plan.faces, extent))
        for name, path in licences.items():
            shutil.copyfile(path, work / Path(name).name)
        _replace_folder(work, target)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return target, written


def _replace_folder(new: Path, target: Path) -> None:
    """Put the folder ``new`` at ``target`` by renames in one parent folder: a reader finds
    the old set, the new one or (between two renames) none, never a part of one; the old set
    is removed afterwards."""
    os.chmod(new, 0o755)  # mkdtemp's 0700
    if not target.exists() and not target.is_symlink():
        os.replace(new, target)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    os.replace(target, old / target.name)
    os.replace(new, target)
    shutil.rmtree(old, ignore_errors=True)
