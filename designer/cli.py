"""The ``kick-designer`` command line: one module per subcommand in :mod:`designer.commands`.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``.
Every subcommand takes ``--robots DIR``. Errors this library raises on purpose are printed as one
message (exit 2), never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from .errors import KickDesignerError

COMMANDS = (
    "validate",
    "schema",
    "mirror",
    "export",
    "robots",
    "bench",
    "simulate",
    "tune",
    "render",
    "serve",
)


def _common() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--robots",
        metavar="DIR",
        default=None,
        help="folder of robot platforms (default: the shipped robots/, or $KICK_DESIGNER_ROBOTS)",
    )
    return common


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="kick-designer",
        description="Design, validate, simulate and export humanoid robot kicks.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    common = _common()
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"designer.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name and exc.name.startswith("designer.commands"):
                continue  # command not installed in this build
            raise
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP, parents=[common])
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args))
    except KickDesignerError as exc:
        print(f"kick-designer {args.command}: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"kick-designer {args.command}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
