"""``kick-designer mirror IN OUT``: turn a right kick into a left one (and back)."""

from __future__ import annotations

import argparse
import re

from ..kick.io import dump_kick, parse_kick
from ..kick.mirror import mirror_kick
from ..kick.model import NAME_PATTERN
from .common import OUTPUT_HELP, fail, load_or_exit, write_output

NAME = "mirror"
HELP = "mirror a kick left/right (y, roll, yaw negated; left and right swapped)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", metavar="IN", help="kick file to mirror")
    p.add_argument("output", metavar="OUT", help=f"kick file to write. {OUTPUT_HELP}")
    p.add_argument(
        "--force", action="store_true", help="replace a read-only OUT or an existing kick file"
    )
    p.add_argument("--name", help="name of the mirrored kick (default: left/right swapped)")


def run(args: argparse.Namespace) -> int:
    if args.name is not None and re.fullmatch(NAME_PATTERN, args.name) is None:
        return fail(
            NAME,
            f"--name {args.name!r:.80}: use 1-64 lower-case ASCII letters, digits, '_' or '-', "
            "starting with a letter or digit",
        )
    kick = load_or_exit(NAME, args.input)
    if isinstance(kick, int):
        return kick
    joints = None
    if any(e.joint_targets or e.joint_offsets for e in kick.elements):
        # joint angles mirror by the robot's joint axes (designer.robot.mirror_joints)
        from ..errors import PlatformError
        from ..robot.mirror_joints import mirror_joints
        from ..robot.platform import load_robot

        try:
            joints = mirror_joints(load_robot(kick.robot))
        except PlatformError as exc:
            return fail(NAME, f"{args.input}: its joint angles mirror by its robot's axes: {exc}")
    text = dump_kick(mirror_kick(kick, args.name, joints))
    parse_kick(text, args.output)  # the mirrored kick is a valid file (KickFileError: exit 1)
    data = text.encode("utf-8")
    return write_output(NAME, args.output, data, force=args.force, inputs=[args.input])
