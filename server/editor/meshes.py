"""A robot's visual meshes: where they come from, where they go, and the view model that draws them.

A platform folder may hold ``meshes.toml``: the source of a mesh set (repository, commit,
licence) and, for each mesh file, the MJCF body it is drawn on and its pose in that body's frame
(``pos`` m, ``quat`` w x y z; the mesh's vertices are in metres in its own frame), and
(``primitives``) the bodies the set has no mesh for, drawn among the meshes by their own
primitive geoms. The mesh
files themselves are not in this repository (data taken from other repositories is kept out of
its commits): they are looked for in ``<root>/<robot id>/``, the roots being the folders named in
``KICK_DESIGNER_MESHES`` (``os.pathsep``-separated), then the project's shared data,
:data:`SHARED_MESHES` (``shared/meshes`` beside the repository's folder), and no other folder. A
mesh file counts only if it is a regular file inside its root once links are resolved
(:func:`designer.files.regular_file_inside`: no link out of the root, no FIFO). A robot whose
manifest is missing, or whose files are not all found, is drawn with its primitive geoms only.

:func:`view_model` builds the model the editor draws: the robot's own ``model.xml`` plus one
mesh geom per manifest entry in :data:`MESH_GROUP`, with no contact (``contype``/``conaffinity``
0) and no mass (the bodies' explicit inertials are kept, so masses and inertias are those of the
physics model; tested). Physics never uses it.
"""

from __future__ import annotations

import copy
import logging
import os
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np

from designer.errors import PlatformError
from designer.files import FileAccessError, regular_file_inside
from designer.robot.platform import Robot

log = logging.getLogger(__name__)

MANIFEST = "meshes.toml"
ENV_VAR = "KICK_DESIGNER_MESHES"
MESH_GROUP = 1
"""MuJoCo geom group of the mesh geoms; the model's own (primitive) geoms are in group 0."""
PRIMITIVE_GROUP = 0
DEFAULT_RGBA = (0.35, 0.36, 0.40, 1.0)


class MeshManifestError(ValueError):
    """A ``meshes.toml`` that does not follow its format (the message names field and rule)."""


@dataclass(frozen=True)
class MeshPart:
    """One mesh file drawn on one body: its pose in the body frame (m; w, x, y, z)."""

    file: str
    body: str
    pos: tuple[float, ...]
    quat: tuple[float, ...]
    rgba: tuple[float, ...]


@dataclass(frozen=True)
class MeshSet:
    """A robot's complete mesh set, found in ``folder``."""

    robot_id: str
    folder: Path
    parts: tuple[MeshPart, ...]


def _vector(
    entry: dict[str, object], key: str, n: int, default: tuple[float, ...], where: str
) -> tuple[float, ...]:
    value = entry.get(key, list(default))
    if not isinstance(value, list) or len(value) != n:
        raise MeshManifestError(f"{where}: '{key}' must be a list of {n} numbers, got {value!r}")
    try:
        return tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise MeshManifestError(f"{where}: '{key}' must be numbers, got {value!r}") from None


def read_manifest(path: Path) -> tuple[MeshPart, ...]:
    """The parts listed in a ``meshes.toml`` (``[[mesh]]`` tables: ``file``, ``body``, optional
    ``pos``, ``quat``, ``rgba``); :class:`MeshManifestError` on a malformed one."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise MeshManifestError(f"{path.name}: not TOML: {exc}") from None
    default_rgba = _vector(data, "rgba", 4, DEFAULT_RGBA, path.name)
    entries = data.get("mesh", [])
    if not isinstance(entries, list) or not entries:
        raise MeshManifestError(f"{path.name}: needs at least one [[mesh]] table")
    parts = []
    for i, entry in enumerate(entries):
        where = f"{path.name} mesh {i}"
        file, body = entry.get("file"), entry.get("body")
        if not isinstance(file, str) or "/" in file or "\\" in file or not file.endswith(".stl"):
            raise MeshManifestError(
                f"{where}: 'file' must be a bare name ending .stl, got {file!r}"
            )
        if not isinstance(body, str) or not body:
            raise MeshManifestError(f"{where}: 'body' must name an MJCF body, got {body!r}")
        quat = np.asarray(_vector(entry, "quat", 4, (1.0, 0.0, 0.0, 0.0), where))
        if not np.isclose(np.linalg.norm(quat), 1.0, atol=1e-6):
            raise MeshManifestError(f"{where}: 'quat' must be a unit quaternion, got {quat}")
        parts.append(
            MeshPart(
                file=file,
                body=body,
                pos=_vector(entry, "pos", 3, (0.0, 0.0, 0.0), where),
                quat=tuple(float(v) for v in quat),
                rgba=_vector(entry, "rgba", 4, default_rgba, where),
            )
        )
    return tuple(parts)


def read_primitive_bodies(path: Path) -> tuple[str, ...]:
    """A manifest's ``primitives``: names of the MJCF bodies its set has no mesh for (e.g. a
    forearm the vendor drew as boxes), drawn with the meshes by copies of their primitive geoms;
    ``()`` when absent. :class:`MeshManifestError` when it is not a list of names."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise MeshManifestError(f"{path.name}: not TOML: {exc}") from None
    value = data.get("primitives", [])
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise MeshManifestError(
            f"{path.name}: 'primitives' must be a list of MJCF body names, got {value!r}"
        )
    return tuple(value)


SHARED_MESHES = Path(__file__).resolve().parents[3] / "shared" / "meshes"
"""The project's shared mesh sets: ``<repository root>/../shared/meshes``."""


def mesh_roots() -> list[Path]:
    """Folders searched for ``<robot id>/`` mesh folders, in order: those in
    ``KICK_DESIGNER_MESHES``, then :data:`SHARED_MESHES` if it is a folder."""
    roots = [Path(p) for p in os.environ.get(ENV_VAR, "").split(os.pathsep) if p]
    if SHARED_MESHES.is_dir():
        roots.append(SHARED_MESHES)
    return roots


def _complete_in(root: Path, robot_id: str, parts: tuple[MeshPart, ...]) -> bool:
    """Whether every part's file is a regular file in ``root/robot_id`` and inside ``root``."""
    try:
        for p in parts:
            regular_file_inside(root, f"{robot_id}/{p.file}")
    except FileAccessError:
        return False
    return True


def find_mesh_set(robot: Robot, roots: tuple[Path, ...] | None = None) -> MeshSet | None:
    """The robot's mesh set: its manifest, with every file found in one of ``roots`` (by
    default :func:`mesh_roots`) as a regular file inside that root; else None."""
    manifest = robot.folder / MANIFEST
    if not manifest.is_file():
        return None
    parts = read_manifest(manifest)
    for root in roots if roots is not None else mesh_roots():
        if _complete_in(root, robot.id, parts):
            return MeshSet(robot.id, root / robot.id, parts)
    return None


def view_model(robot: Robot, meshes: MeshSet) -> mujoco.MjModel:
    """The robot's model with the mesh geoms added (group :data:`MESH_GROUP`, no contact, no
    mass), and copies of the ``primitives`` bodies' geoms in that group; a fresh model each call
    (mjviser changes a model's visual settings in place)."""
    spec = robot.model_spec()
    for i, part in enumerate(meshes.parts):
        body = spec.body(part.body)
        if body is None:
            raise MeshManifestError(
                f"{MANIFEST} mesh {i}: body {part.body!r} is not in {robot.spec.model}"
            )
        mesh = spec.add_mesh()
        mesh.name = f"visual_mesh_{i}"
        mesh.file = str(meshes.folder / part.file)
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        geom = body.add_geom()
        geom.name = f"visual_mesh_{i}"
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        geom.meshname = mesh.name
        geom.pos = part.pos
        geom.quat = part.quat
        geom.rgba = part.rgba
        geom.group = MESH_GROUP
        geom.contype = 0
        geom.conaffinity = 0
        geom.mass = 0.0
        geom.density = 0.0
    default_rgba = meshes.parts[0].rgba if meshes.parts else DEFAULT_RGBA
    for name in read_primitive_bodies(robot.folder / MANIFEST):
        body = spec.body(name)
        if body is None:
            raise MeshManifestError(
                f"{MANIFEST} primitives: body {name!r} is not in {robot.spec.model}"
            )
        for k, shape in enumerate([g for g in body.geoms if g.group == PRIMITIVE_GROUP]):
            copy_ = body.add_geom(
                name=f"visual_{name}_{k}",
                type=shape.type,
                size=shape.size,
                pos=shape.pos,
                quat=shape.quat,
                fromto=shape.fromto,
            )
            copy_.rgba = default_rgba
            copy_.group = MESH_GROUP
            copy_.contype = 0
            copy_.conaffinity = 0
            copy_.mass = 0.0
            copy_.density = 0.0
    return spec.compile()


@lru_cache(maxsize=8)
def _cached_view_model(robot: Robot, roots: tuple[Path, ...]) -> mujoco.MjModel | None:
    try:
        meshes = find_mesh_set(robot, roots)
        return None if meshes is None else view_model(robot, meshes)
    # MuJoCo raises ValueError on a bad STL
    except (MeshManifestError, PlatformError, ValueError, OSError) as exc:
        log.warning("%s: drawn without meshes: %s", robot.id, exc)
        return None


def model_to_draw(robot: Robot) -> tuple[mujoco.MjModel, bool]:
    """A model for one tab's view (its own copy: mjviser changes a model's visual settings in
    place) and whether it carries the robot's meshes. A manifest or mesh file that cannot be
    used leaves the primitives (and a warning in the log)."""
    roots = tuple(mesh_roots())
    base = _cached_view_model(robot, roots)
    if base is None:
        return copy.copy(robot.mj_model), False
    return copy.copy(base), True
