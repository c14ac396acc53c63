"""What the subcommands share: plurals, checked kick loading, and output files.

Exit codes of every command: 0 done, 1 an invalid kick (or work beyond
:mod:`designer.limits`), 2 an I/O or usage error (a missing or unreadable file, a bad option).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import stat
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import FieldError, KickFileError, Problem
from ..files import FileAccessError, atomic_write, read_regular
from ..kick.io import FORMAT, MAX_FILE_BYTES, Kick, cap_problems, load_kick

if TYPE_CHECKING:
    from ..motion.trajectory import Trajectory
    from ..robot.platform import Robot
    from ..sim.pool import Executor

KICK_FORMAT_PREFIX = FORMAT.rsplit("/", 1)[0] + "/"
"""How every kick format's name begins (:data:`designer.kick.io.FORMATS`)."""

EXIT_INVALID = 1
EXIT_USAGE = 2

OUTPUT_HELP = (
    "An existing OUT is replaced atomically and keeps its permissions; the input file is never "
    "replaced; an existing kick file or a read-only OUT is refused unless --force; a symbolic "
    "link at OUT is refused (never written through); the folder of OUT must exist (it is not "
    "created)."
)


def plural(n: int, word: str, many: str | None = None) -> str:
    """``"1 error"``, ``"2 errors"``, ``"0 errors"``."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


def fail(command: str, message: str, code: int = EXIT_USAGE) -> int:
    """Print ``kick-designer COMMAND: message`` on stderr; return ``code``."""
    print(f"kick-designer {command}: {message}", file=sys.stderr)
    return code


def add_trials(p: argparse.ArgumentParser, perturbs: str) -> None:
    """``--trials N``, ``--randomize`` (each trial perturbed as ``perturbs`` says) and
    ``--seed S``, as every command with randomised trials has them."""
    p.add_argument(
        "--trials",
        type=int,
        default=1,
        metavar="N",
        help="number of runs; more than 1 needs --randomize (N unperturbed runs are identical)",
    )
    p.add_argument("--randomize", action="store_true", help=f"perturb each trial: {perturbs}")
    p.add_argument("--seed", type=int, default=0, help="randomisation seed (default 0)")


def check_trials(command: str, args: argparse.Namespace, runs: str) -> int:
    """0 when ``args.trials`` (see :func:`add_trials`) is at least 1 and, above 1, randomised;
    else the usage exit code after saying why (``runs``: what the command runs, plural)."""
    if args.trials < 1:
        return fail(command, f"--trials {args.trials}: must be at least 1")
    if args.trials > 1 and not args.randomize:
        return fail(
            command,
            f"--trials {args.trials} without --randomize would run {args.trials} identical "
            f"{runs}: add --randomize to perturb each trial",
        )
    return 0


def add_jobs(p: argparse.ArgumentParser, help_text: str) -> None:
    """``--jobs J``: how many processes run the command's simulations (``help_text`` says
    which, and the default: ``None``, the pool's own choice)."""
    p.add_argument("--jobs", type=int, default=None, metavar="J", help=help_text)


def check_jobs(command: str, jobs: int | None) -> int:
    """0 when ``jobs`` (see :func:`add_jobs`) is unset or at least 1; else the usage exit code
    after saying so."""
    if jobs is not None and jobs < 1:
        return fail(command, f"--jobs {jobs}: must be at least 1")
    return 0


MAX_APPROACH_M = 3.0
"""The farthest a play may start from the ball (m)."""


def add_approach(p: argparse.ArgumentParser) -> None:
    """``--approach M``: how far from the ball a play starts (m, default 0.5)."""
    p.add_argument(
        "--approach",
        type=float,
        default=0.5,
        metavar="M",
        help="start this far from the ball, m (default 0.5)",
    )


def check_approach(command: str, approach: float) -> int:
    """0 when ``approach`` (m, see :func:`add_approach`) lies within [0, ``MAX_APPROACH_M``];
    else the usage exit code after saying so."""
    if not (math.isfinite(approach) and 0.0 <= approach <= MAX_APPROACH_M):
        return fail(command, f"--approach {approach:g}: must lie within [0, {MAX_APPROACH_M:g}] m")
    return 0


def print_problems(problems: list[Problem], source: str | None) -> None:
    for p in cap_problems(problems):
        print(p.format(source), file=sys.stderr)


@dataclass(frozen=True)
class Checked:
    """A kick file loaded and validated once: the kick, its robot and the trajectory its
    validation generated (None for a walk-kick file, which is checked by its steps)."""

    kick: Kick
    robot: Robot
    trajectory: Trajectory | None


WALK_KICK_COMMANDS = ("play", "tune")
"""The commands that take a walk-kick (format 2, played inside the walk)."""


def load_checked(
    command: str, path: str, robots: str | None, *, force: bool
) -> tuple[Kick, Robot] | int:
    """The kick at ``path`` and its robot, as :func:`load_validated`."""
    checked = load_validated(command, path, robots, force=force)
    return checked if isinstance(checked, int) else (checked.kick, checked.robot)


def load_validated(command: str, path: str, robots: str | None, *, force: bool) -> Checked | int:
    """The kick at ``path``, its robot and its generated trajectory, validated against it (a
    :class:`Checked`); or the exit code after printing why not on stderr: 2 for a missing or
    unreadable file, 1 for a kick that fails validation (unless ``force``: then its problems are
    printed as warnings and it is used) or whose type has no controller yet."""
    from ..kick.playable import not_playable, walk_kick_elsewhere
    from ..motion.trajectory import generate
    from ..robot.platform import load_robot
    from ..validate.report import validate_kick

    try:
        kick = load_kick(path)
    except FileAccessError as exc:
        return fail(command, str(exc))
    except KickFileError as exc:
        print_problems(exc.problems, exc.source)
        return fail(command, f"{path} is not a valid kick file", EXIT_INVALID)
    unplayable = not_playable(kick)
    if unplayable is not None:
        return fail(command, f"{path}: {unplayable.message}", EXIT_INVALID)
    elsewhere = walk_kick_elsewhere(kick)
    if elsewhere is not None and command not in WALK_KICK_COMMANDS:
        return fail(command, f"{path}: {elsewhere}", EXIT_INVALID)
    robot = load_robot(kick.robot, robots)
    traj = None if kick.is_walk_kick else generate(kick, robot)
    report = validate_kick(kick, robot, traj)
    if not report.ok:
        if not force:
            print_problems(report.errors, path)
            return fail(
                command,
                f"{path} fails validation ({plural(len(report.errors), 'error')}): not run "
                "(--force runs it anyway)",
                EXIT_INVALID,
            )
        for p in cap_problems(report.errors):
            print(f"warning (--force): {p.format(path)}", file=sys.stderr)
    return Checked(kick, robot, traj)


def is_read_only(path: str | os.PathLike[str]) -> bool:
    """Whether an existing regular file has no write permission (for anyone, or for us)."""
    try:
        st = os.stat(path, follow_symlinks=False)
    except OSError:
        return False
    if not stat.S_ISREG(st.st_mode):
        return False
    return st.st_mode & 0o222 == 0 or not os.access(path, os.W_OK)


def is_kick_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is a regular file holding a kick file's JSON object (its ``format`` is a
    kick format, or it names a ``robot`` and a ``type``), valid or not: someone's work, which
    an output is not written over unasked. A FIFO, folder or unreadable file is not one (and
    nothing blocks: :func:`designer.files.read_regular`)."""
    try:
        doc = json.loads(read_regular(path, limit=MAX_FILE_BYTES).data)
    except (FileAccessError, ValueError, RecursionError):
        return False
    if not isinstance(doc, dict):
        return False
    fmt = doc.get("format")
    return (isinstance(fmt, str) and fmt.startswith(KICK_FORMAT_PREFIX)) or {
        "robot",
        "type",
    } <= doc.keys()


def _is_same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return os.path.abspath(a) == os.path.abspath(b)


def output_refusal(path: str, *, force: bool, inputs: Sequence[str] = ()) -> str | None:
    """Why ``path`` must not be replaced by a command's output, or None: it is one of the
    command's ``inputs`` (never, even with ``force``: the output would destroy what it was made
    from), or, unless ``force``, an existing kick file or a read-only file. Any other existing
    file is replaced: outputs (CSV, video, plots, recordings) are made to be remade, as a
    compiler's ``-o`` is, while a kick file is a designer's work."""
    for source in inputs:
        if _is_same_file(path, source):
            return f"{path} is the input file {source}: not replaced (write to another file)"
    if force:
        return None
    if is_kick_file(path):
        return f"{path} is an existing kick file: not replaced (--force replaces it)"
    if is_read_only(path):
        return f"{path} is read-only: not replaced (--force replaces it)"
    return None


def check_output(command: str, path: str, *, force: bool, inputs: Sequence[str] = ()) -> int:
    """0 if ``path`` may be written as :data:`OUTPUT_HELP` says (:func:`output_refusal`, with
    the command's ``inputs``), else 2 after printing why not (checked before long work, so
    that its result is not lost)."""
    refusal = output_refusal(path, force=force, inputs=inputs)
    if refusal is not None:
        return fail(command, refusal)
    if os.path.islink(path):
        return fail(command, f"{path} is a symbolic link: refusing to write through it")
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        return fail(command, f"{path}: its folder {folder} does not exist")
    return 0


def write_output(
    command: str, path: str, data: bytes, *, force: bool, inputs: Sequence[str] = ()
) -> int:
    """Write ``data`` to ``path`` as :data:`OUTPUT_HELP` says (:func:`output_refusal`, with the
    command's ``inputs``); 0, or 2 after printing why not."""
    refusal = output_refusal(path, force=force, inputs=inputs)
    if refusal is not None:
        return fail(command, refusal)
    try:
        atomic_write(path, data)
    except FileAccessError as exc:
        return fail(command, str(exc))
    except OSError as exc:
        return fail(command, f"{path}: {exc.strerror or exc}")
    return 0


def load_or_exit(command: str, path: str) -> Kick | int:
    """The kick file at ``path`` (not checked against its robot), or an exit code."""
    try:
        return load_kick(path)
    except FileAccessError as exc:
        return fail(command, str(exc))
    except KickFileError as exc:
        print_problems(exc.problems, exc.source)
        return fail(command, f"{path} is not a valid kick file", EXIT_INVALID)


def add_field_choice(p: argparse.ArgumentParser) -> None:
    """``--ball NAME`` and ``--surface NAME``: records of ``robots/balls.toml`` and
    ``robots/surfaces.toml`` to play on instead of the platform's own."""
    p.add_argument(
        "--ball",
        metavar="NAME",
        default=None,
        help="the ball, a record of robots/balls.toml (default: the platform's [ball])",
    )
    p.add_argument(
        "--surface",
        metavar="NAME",
        default=None,
        help="the playing surface, a record of robots/surfaces.toml (default: the platform's)",
    )


def on_field_or_exit(command: str, robot: Robot, args: argparse.Namespace) -> Robot | int:
    """``robot`` on ``args.ball`` and ``args.surface`` (:meth:`Robot.field_named`), or the usage
    exit code after naming the unknown record."""
    try:
        return robot.field_named(getattr(args, "ball", None), getattr(args, "surface", None))
    except FieldError as exc:
        return fail(command, str(exc))


def add_ray(p: argparse.ArgumentParser) -> None:
    """``--ray ADDRESS``: run on a Ray cluster instead of this machine's process pool."""
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        default=None,
        help=(
            "run on the Ray cluster at ADDRESS ('auto', HOST:6379, ray://HOST:10001) or 'local'"
            " (a Ray instance on this machine) instead of the local process pool; needs the"
            " cluster extra (pip install -e '.[cluster]'); same numbers for the same seed"
        ),
    )


def executor_of(args: argparse.Namespace) -> Executor:
    """The executor ``--ray`` chose (:func:`designer.sim.pool.executor`)."""
    from ..sim.pool import executor

    return executor(getattr(args, "ray", None))
