"""``kick-designer import upenn FILE.lua [--walk WALK.lua] [--kick NAME]... [--robot ID]
[--arms] -o OUT [--force]``: the paper's authors' kick tables as kick files
(:mod:`designer.tools.upenn_import`, the Lua evaluated by :mod:`designer.tools.upenn_lua`)."""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys

from .common import EXIT_INVALID, OUTPUT_HELP, fail, write_output

NAME = "import"
HELP = (
    "import the paper's authors' kick tables (UPennalizers Config_OP_Kick.lua kick.def: "
    "stationary kicks; Config_OP_Walk.lua walk.walkKickDef: walk-kicks) as kick files, the Lua "
    "evaluated in a sandbox"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("source", choices=["upenn"], help="whose files: upenn (UPennalizers)")
    p.add_argument("file", metavar="FILE.lua", help="Config_OP_Kick.lua or Config_OP_Walk.lua")
    p.add_argument(
        "--walk",
        metavar="WALK.lua",
        default=None,
        help="the walk configuration BasicKick reads (bodyHeight, bodyTilt, footX); needed "
        "for kick.def unless FILE.lua defines walk itself",
    )
    p.add_argument(
        "--kick",
        action="append",
        default=[],
        metavar="NAME",
        help="import only this table entry (kickForwardRight, FrontRight, ...); repeatable",
    )
    p.add_argument("--robot", default="darwin_op", help="platform (default darwin_op)")
    p.add_argument(
        "--arms",
        action="store_true",
        help="move darwin_op's arms as BasicKick does (kick.qLArm, qRArm, armGain: format 4 "
        "joint_targets); without it the arms keep the stance",
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help="folder to write NAME.json into (it must exist), or with one --kick a .json file. "
        + OUTPUT_HELP,
    )
    p.add_argument("--force", action="store_true", help="replace existing kick files")


def _targets(args: argparse.Namespace, names: list[str]) -> list[str] | int:
    """The path to write each kick to, or an exit code."""
    if args.output.endswith(".json"):
        if len(names) != 1:
            return fail(
                NAME,
                f"-o {args.output}: a .json file holds one kick, the import gives {len(names)} "
                "(name one with --kick, or give a folder)",
            )
        return [args.output]
    if not os.path.isdir(args.output):
        return fail(NAME, f"-o {args.output}: no such folder (it is not created)")
    return [os.path.join(args.output, f"{n}.json") for n in names]


def run(args: argparse.Namespace) -> int:
    if importlib.util.find_spec("lupa") is None:
        return fail(NAME, "needs the import extra (lupa): pip install -e '.[import]'")
    from ..errors import KickDesignerError
    from ..kick.io import dump_kick
    from ..robot.platform import load_robot
    from ..tools.upenn_import import import_tables
    from ..tools.upenn_lua import read_lua

    try:
        robot = load_robot(args.robot, args.robots)
        config = read_lua(args.file)
        walk = read_lua(args.walk) if args.walk else None
        kicks, skipped = import_tables(config, walk, robot, args.kick, arms=args.arms)
    except KickDesignerError as exc:
        return fail(NAME, str(exc), EXIT_INVALID)
    for note in skipped:
        print(f"kick-designer {NAME}: left out {note}", file=sys.stderr)
    targets = _targets(args, [k.name for k in kicks])
    if isinstance(targets, int):
        return targets
    for kick, path in zip(kicks, targets, strict=True):
        code = write_output(
            NAME, path, dump_kick(kick).encode("utf-8"), force=args.force, inputs=[args.file]
        )
        if code:
            return code
        print(f"wrote {path} ({kick.type}, {len(kick.elements)} elements)")
    return 0
