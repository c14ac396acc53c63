"""``kick-designer meshes prepare --robot ID SOURCE_DIR [-o OUT]``: build a robot's visual mesh
set for the editor from one's own copies of its sources (``server/editor/mesh_prepare.py``).

SOURCE_DIR holds the source files the robot's ``meshes.toml`` names (``source``, else ``file``)
and its ``licences``; the set is written to ``OUT/<robot id>/`` (default: the first folder the
editor looks in, see ``server/editor/meshes.py``). Needs the ``web`` extra (trimesh,
fast-simplification).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import fail

NAME = "meshes"
HELP = "visual mesh sets for the editor: 'prepare' builds one from the sources"


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    prep = sub.add_parser(
        "prepare",
        help="build a robot's mesh set from a folder of its source meshes",
        description="Scale a robot's source meshes to metres, decimate them and write them with "
        "their licence files as the set the editor draws.",
        allow_abbrev=False,
    )
    prep.add_argument(
        "--robots",
        metavar="DIR",
        default=argparse.SUPPRESS,  # `meshes --robots DIR prepare` as well: not overwritten
        help="folder of robot platforms (default: the shipped robots/, or $KICK_DESIGNER_ROBOTS)",
    )
    prep.add_argument("--robot", required=True, help="robot id (a folder of --robots)")
    prep.add_argument("source_dir", metavar="SOURCE_DIR", help="folder of the source files")
    prep.add_argument(
        "-o",
        "--out",
        metavar="OUT",
        default=None,
        help="root to write <robot id>/ into (default: the first folder the editor searches: "
        "$KICK_DESIGNER_MESHES's first, else the shared meshes folder)",
    )


def run(args: argparse.Namespace) -> int:
    try:
        from server.editor.mesh_prepare import MeshPrepareError, prepare
        from server.editor.meshes import MeshManifestError, mesh_roots
    except ModuleNotFoundError as exc:
        return fail(
            NAME, f"needs the web extra ({exc.name} is not installed): pip install '.[web]'"
        )
    from ..robot.platform import load_robot

    robot = load_robot(args.robot, args.robots)
    if args.out is not None:
        out = Path(args.out)
    else:
        roots = mesh_roots()
        if not roots:
            return fail(NAME, "no mesh folder to write to: give -o OUT or set KICK_DESIGNER_MESHES")
        out = roots[0]
    try:
        folder, written = prepare(robot, Path(args.source_dir), out)
    except (MeshPrepareError, MeshManifestError) as exc:
        return fail(NAME, f"prepare: {exc}")
    for m in written:
        over = "" if m.faces <= m.budget else f" (the decimation stops above {m.budget})"
        print(
            f"{m.file}: {m.source_faces} -> {m.faces} faces{over}, "
            f"{m.extent_m * 1000:.1f} mm across"
        )
    print(f"wrote {len(written)} meshes to {folder}")
    return 0
