"""The ``kick-designer`` command line: one module per subcommand in :mod:`designer.commands`.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``.
Every subcommand takes ``--robots DIR``. Exit codes: 0 done; 1 an invalid kick file or kick, or
work beyond :mod:`designer.limits`; 2 an I/O or usage error (a missing or unreadable file, a bad
option); 141 the reader of its output went away (``kick-designer walk ... | head -1``), which
ends it quietly as a killed-by-SIGPIPE command would. Errors this library raises on purpose
are printed as one message, never as a traceback; options must be spelt out (no
abbreviations), and a misspelt one shows the usage of the subcommand it was given to.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import os
import sys
from collections.abc import Sequence

from .errors import KickDesignerError, KickFileError, NotPlayableError, WorkLimitError
from .files import FileAccessError
from .kick.io import cap_problems

COMMANDS = (
    "validate",
    "schema",
    "mirror",
    "export",
    "robots",
    "bench",
    "simulate",
    "tune",
    "robustness",
    "render",
    "serve",
    "preview_gains",
    "walk",
    "play",
    "compare",
    "ball",
    "meshes",
    "import_",
)


def _common() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    common.add_argument(
        "--robots",
        metavar="DIR",
        default=None,
        help="folder of robot platforms (default: the shipped robots/, or $KICK_DESIGNER_ROBOTS)",
    )
    return common


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: every subcommand with its help line, and the arguments of
    ``command``'s only (of every subcommand when None). A subcommand's module loads what its
    arguments need in ``add_arguments``, so that ``kick-designer --help`` loads none of it."""
    parser = argparse.ArgumentParser(
        prog="kick-designer",
        description="Design, validate, simulate and export humanoid robot kicks.",
        epilog="exit codes: 0 done, 1 invalid kick (or too much work), 2 I/O or usage error",
        allow_abbrev=False,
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
        p = sub.add_parser(
            module.NAME,
            help=module.HELP,
            description=module.HELP,
            parents=[common],
            allow_abbrev=False,
        )
        if command is None or command == module.NAME:
            module.add_arguments(p)
        p.set_defaults(_run=module.run, _parser=p)
    return parser


def _unknown(sub: argparse.ArgumentParser, extras: list[str]) -> str:
    """``unrecognized arguments: ...``, with the closest option when one is near."""
    known = [s for a in sub._actions for s in a.option_strings]
    hints = []
    for arg in extras:
        if arg.startswith("--"):
            close = difflib.get_close_matches(arg.split("=", 1)[0], known, n=1)
            if close:
                hints.append(f"{arg}: did you mean {close[0]}?")
    message = f"unrecognized arguments: {' '.join(extras)}"
    return message + ("" if not hints else " (" + "; ".join(hints) + ")")


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; the exit code (see the module). Its output is flushed here, so that a
    reader gone away (``| head -1``) ends it quietly with 141 instead of a message at exit."""
    code = _main(argv)
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _quiet_stdout()
        return 141
    return code


def _command_of(argv: Sequence[str]) -> str:
    """The subcommand ``argv`` names: its first argument that is not an option (the parser's
    only options before the subcommand are ``-h`` and ``--help``), or ``""``."""
    return next((arg for arg in argv if not arg.startswith("-")), "")


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser(_command_of(sys.argv[1:] if argv is None else argv))
    args, extras = parser.parse_known_args(argv)
    if extras:
        sub = getattr(args, "_parser", parser)
        sub.error(_unknown(sub, extras))  # exits 2 with the subcommand's usage
    try:
        return int(args._run(args))
    except KickFileError as exc:
        for p in cap_problems(exc.problems):
            print(p.format(exc.source), file=sys.stderr)
        what = exc.source or "the kick"
        print(f"kick-designer {args.command}: {what} is invalid", file=sys.stderr)
        return 1
    except NotPlayableError as exc:  # the kick's own type: like an invalid kick
        print(f"kick-designer {args.command}: {exc.message}", file=sys.stderr)
        return 1
    except WorkLimitError as exc:
        where = f"{exc.field}: " if exc.field else ""
        print(f"kick-designer {args.command}: {where}{exc.message}", file=sys.stderr)
        return 1
    except FileAccessError as exc:
        print(f"kick-designer {args.command}: {exc}", file=sys.stderr)
        return 2
    except KickDesignerError as exc:
        first, *rest = str(exc).splitlines() or [type(exc).__name__]
        print(f"kick-designer {args.command}: {first}", file=sys.stderr)
        for line in rest:
            print(f"  {line}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        _quiet_stdout()
        return 141
    except OSError as exc:
        name = f"{exc.filename}: " if exc.filename else ""
        print(f"kick-designer {args.command}: {name}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


def _quiet_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's flush at exit does not write
    to the closed pipe again (Python's documented SIGPIPE handling)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


if __name__ == "__main__":
    sys.exit(main())
