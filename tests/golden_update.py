"""Rewrite ``tests/golden/`` from today's code: ``python -m tests.golden_update [--subprocess]``.

Every case of :mod:`tests.test_golden` is rendered twice, each time in a fresh Python process:
first in order, then in reverse order (or, with ``--subprocess``, each command as its own
``kick-designer`` process, slower). The goldens are written only when both renders give the same
bytes; otherwise the cases that differ are named and nothing is written (exit 1). Old goldens
without a case are removed.

Regenerating is a reviewed decision: run it when a figure is meant to change, and say which and
why in the commit; never to make the golden test pass.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from tests.test_golden import (
    CASES,
    GOLDEN,
    ROOT,
    WHOLE,
    differing,
    files,
    render,
    render_fresh,
    run_in_process,
    run_subprocess,
)


def render_into(folder: Path, *, reverse: bool, subprocesses: bool) -> None:
    """Write every case's golden text and whole files under ``folder`` (laid out as
    ``tests/golden/``)."""
    run = run_subprocess if subprocesses else run_in_process
    for case in reversed(CASES) if reverse else CASES:
        text, whole = render(case, run)
        path = folder / case.golden.relative_to(GOLDEN)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        for name, data in whole.items():
            kept = folder / WHOLE.relative_to(GOLDEN) / name
            kept.parent.mkdir(parents=True, exist_ok=True)
            kept.write_bytes(data)
        print(f"rendered {case.name}", file=sys.stderr)


def install(rendered: Path) -> None:
    """Replace the goldens with ``rendered``'s files (goldens without a case are removed)."""
    for old in files(GOLDEN) - files(rendered):
        (GOLDEN / old).unlink()
    for name in sorted(files(rendered)):
        target = GOLDEN / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(rendered / name, target)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.golden_update", description=__doc__)
    parser.add_argument(
        "--subprocess",
        action="store_true",
        help="second render: each command as its own kick-designer process",
    )
    parser.add_argument("--render", metavar="DIR", help=argparse.SUPPRESS)
    parser.add_argument("--reverse", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.render:
        render_into(Path(args.render), reverse=args.reverse, subprocesses=args.subprocess)
        return 0
    second_render = "--subprocess" if args.subprocess else "--reverse"
    with tempfile.TemporaryDirectory(prefix="golden-update-") as tmp:
        first, second = Path(tmp, "first"), Path(tmp, "second")
        for folder, options in ((first, ()), (second, (second_render,))):
            print(f"rendering every case {' '.join(options) or 'in order'} ...", file=sys.stderr)
            done = render_fresh(folder, *options)
            if done.returncode != 0:
                print(done.stderr, file=sys.stderr)
                return 1
        bad = differing(first, second)
        if bad:
            print("not deterministic, nothing written:", *bad, sep="\n  ", file=sys.stderr)
            return 1
        install(first)
        print(f"wrote {len(files(first))} files under {GOLDEN.relative_to(ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
