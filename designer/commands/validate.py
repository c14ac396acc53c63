"""``kick-designer validate PATH... [--json] [--strict]``: check kick files, or folders
recursively.

Each file is reported: ``ok``, its problems (each with its JSON path and rule), or why it cannot
be read (a FIFO, a folder, a link loop, permission denied). Every file is checked, whatever the
others hold. Exit 0 when all are valid, 1 when one is invalid (or, with ``--strict``, has
warnings), 2 when a path is missing, a named folder holds no kick files, a named path is a
folder called ``x.json``, or a file cannot be read.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import WorkLimitError
from ..files import FileAccessError
from ..kick.io import cap_problems
from .common import EXIT_INVALID, EXIT_USAGE, fail, plural

if TYPE_CHECKING:
    from ..validate.report import Report

NAME = "validate"
HELP = "check kick files (or folders of them, recursively) against the format and their robots"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("paths", nargs="+", metavar="PATH", help="kick files or folders")
    p.add_argument("--json", action="store_true", help="print a JSON report on stdout")
    p.add_argument("--strict", action="store_true", help="fail on warnings too")


class UsageError(Exception):
    """A path on the command line that names nothing to check."""


@dataclass
class Found:
    """What :func:`collect` found: kick files, and paths that could not be searched."""

    files: list[Path] = field(default_factory=list)
    unreadable: list[tuple[Path, str]] = field(default_factory=list)

    def walk_error(self, exc: OSError) -> None:
        """:func:`os.walk`'s ``onerror``: a folder that cannot be listed."""
        self.unreadable.append((Path(exc.filename or "?"), exc.strerror or str(exc)))


def _wanted(name: str) -> bool:
    return name.endswith(".json") and name != "kick.schema.json" and not name.startswith(".")


def collect(paths: list[str]) -> Found:
    """Kick files named, or found under folders named (``*.json`` but the schema and hidden
    files and folders: ``.history/``, ``.results/``); links to folders are not followed.

    :class:`UsageError` for a missing path, a folder holding no kick files, or a folder named
    ``x.json``.
    """
    found = Found()
    for name in paths:
        path = Path(name)
        if not os.path.lexists(path):
            raise UsageError(f"no such file or folder: {name}")
        if path.is_dir():
            if path.name.endswith(".json"):
                raise UsageError(f"{name} is a folder, not a kick file (name kick files only)")
            before = len(found.files) + len(found.unreadable)

            for folder, dirs, files in os.walk(path, onerror=found.walk_error):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for f in sorted(files):
                    if _wanted(f):
                        found.files.append(Path(folder) / f)
            if len(found.files) + len(found.unreadable) == before:
                raise UsageError(f"{name} holds no kick files (*.json)")
        else:
            found.files.append(path)
    return found


@dataclass
class Outcome:
    """One file's result: a report, or why it could not be read."""

    file: Path
    report: Report | None = None
    unreadable: str | None = None

    def failed(self, strict: bool) -> bool:
        if self.report is None:
            return True
        return not self.report.ok or (strict and bool(self.report.warnings))

    def to_json(self) -> dict[str, object]:
        if self.report is None:
            return {"file": str(self.file), "valid": False, "unreadable": self.unreadable}
        return {"file": str(self.file)} | self.report.to_json()


def check(path: Path, robots: str | None) -> Outcome:
    from ..validate.report import Report, check_file

    try:
        _, report = check_file(path, robots)
    except FileAccessError as exc:
        return Outcome(path, unreadable=exc.reason)
    except WorkLimitError as exc:  # a kick too long to check: invalid, with the bound
        return Outcome(path, Report(errors=exc.problems))
    except OSError as exc:
        return Outcome(path, unreadable=exc.strerror or str(exc))
    return Outcome(path, report)


def _print_text(outcomes: list[Outcome], strict: bool) -> None:
    for o in outcomes:
        if o.report is None:
            print(f"{o.file}: cannot be read: {o.unreadable}")
            continue
        for p in cap_problems(o.report.errors):
            print(p.format(str(o.file)))
        for p in cap_problems(o.report.warnings):
            print(f"warning: {p.format(str(o.file))}")
        warnings = plural(len(o.report.warnings), "warning")
        if not o.report.ok:
            print(f"{o.file}: invalid ({plural(len(o.report.errors), 'error')})")
        elif strict and o.report.warnings:
            print(f"{o.file}: fails --strict ({warnings}, listed above)")
        else:
            print(f"{o.file}: ok" + (f" ({warnings})" if o.report.warnings else ""))


def run(args: argparse.Namespace) -> int:
    try:
        found = collect(args.paths)
    except UsageError as exc:
        return fail(NAME, str(exc))
    outcomes = [check(f, args.robots) for f in found.files]
    outcomes += [Outcome(p, unreadable=why) for p, why in found.unreadable]
    if args.json:
        doc = {
            "valid": not any(o.failed(args.strict) for o in outcomes),
            "files": [o.to_json() for o in outcomes],
        }
        print(json.dumps(doc, indent=2))
    else:
        _print_text(outcomes, args.strict)
    n_unreadable = sum(1 for o in outcomes if o.report is None)
    n_invalid = sum(1 for o in outcomes if o.report is not None and not o.report.ok)
    n_strict = sum(
        1 for o in outcomes if o.report is not None and o.report.ok and o.failed(args.strict)
    )
    summary = f"{plural(len(outcomes), 'file')}, {n_invalid} invalid"
    if n_strict:
        summary += f", {n_strict} failing --strict (warnings)"
    if n_unreadable:
        summary += f", {n_unreadable} unreadable"
    print(summary, file=sys.stderr)
    if n_unreadable:
        return EXIT_USAGE
    return EXIT_INVALID if n_invalid or n_strict else 0
