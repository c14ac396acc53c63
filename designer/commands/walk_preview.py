"""``walk --preview-kick TIME FILE [--ball-offset DX DY] [--timestep S] [--plot OUT.png]``: the
preview kick from the walk (its options, checks and report lines; the ``walk`` command calls
these)."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from .common import EXIT_INVALID, OUTPUT_HELP, check_output, fail, load_checked, write_output

if TYPE_CHECKING:
    from ..kick.io import Kick

MAX_BALL_OFFSET_M = 0.05


def add_arguments(p: argparse.ArgumentParser) -> None:
    """``--preview-kick TIME FILE`` and ``--plot OUT.png``."""
    p.add_argument(
        "--preview-kick",
        nargs=2,
        metavar=("TIME", "FILE"),
        default=None,
        help=(
            "a preview kick (a kick file of type preview) triggered TIME s after the first"
            " command: the hybrid controller hands the walk's COM to the ZMP preview"
            " sub-controller for the kick step and back, at a ball put where the kick foot"
            " strikes"
        ),
    )
    p.add_argument(
        "--ball-offset",
        nargs=2,
        type=float,
        default=None,
        metavar=("DX", "DY"),
        help="with --preview-kick: move the ball DX m forward and DY m left of where the kick"
        " meets it (the check that a kick's figure holds near its ball; at most 0.05 m each)",
    )
    p.add_argument(
        "--timestep",
        type=float,
        default=None,
        metavar="S",
        help="physics step, s (default 0.001; a preview kick's ball contact steps 16x finer)",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        help="with --preview-kick: write the paper's Figure 6 (planned COM and ZMP, x and y,"
        " across the switches) as a PNG. " + OUTPUT_HELP.replace("OUT", "OUT.png"),
    )


def preview_input(args: argparse.Namespace) -> list[str]:
    """The ``--preview-kick`` FILE as the command's input (none without it): an output never
    replaces it."""
    return [] if args.preview_kick is None else [args.preview_kick[1]]


def _without_preview(name: str, args: argparse.Namespace) -> int | None:
    """``None``, or the exit code after refusing an option that needs ``--preview-kick``
    (``--plot``, ``--ball-offset``)."""
    if args.plot:
        return fail(name, "--plot draws the preview kick's Figure 6: give --preview-kick")
    if args.ball_offset is not None:
        return fail(name, "--ball-offset moves the preview kick's ball: give --preview-kick")
    return None


def _check_companions(name: str, args: argparse.Namespace) -> int:
    """The exit code after refusing an option given with ``--preview-kick`` (a ``--ball-offset``
    beyond ``MAX_BALL_OFFSET_M``, a ``--kick`` too), else 0."""
    if args.ball_offset is not None and not all(
        math.isfinite(v) and abs(v) <= MAX_BALL_OFFSET_M for v in args.ball_offset
    ):
        dx, dy = args.ball_offset
        rule = f"each must be a number within ±{MAX_BALL_OFFSET_M} m"
        return fail(name, f"--ball-offset {dx:g} {dy:g}: {rule}")
    if args.kick is not None:
        return fail(name, "--kick and --preview-kick: give one kick")
    return 0


def parse(
    name: str, args: argparse.Namespace, total_s: float, robot_id: str
) -> tuple[float, Kick] | int | None:
    """``(time, kick)`` for ``--preview-kick``, ``None`` without it, or an exit code after
    printing why not (a bad TIME, an unreadable or invalid FILE, a kick of another type or
    robot, --plot without --preview-kick or an unwritable OUT.png)."""
    if args.preview_kick is None:
        return _without_preview(name, args)
    code = _check_companions(name, args)
    if code:
        return code
    when, path = args.preview_kick
    try:
        at = float(when)
    except ValueError:
        at = math.nan
    if not (math.isfinite(at) and 0.0 <= at <= total_s):
        return fail(name, f"--preview-kick TIME {when}: must be a number from 0 to {total_s:g} s")
    if args.plot:
        code = check_output(name, args.plot, force=args.force, inputs=[path])
        if code:
            return code
    loaded = load_checked(name, path, args.robots, force=False)
    if isinstance(loaded, int):
        return loaded
    kick, _ = loaded
    if kick.type != "preview":
        return fail(name, f"--preview-kick FILE {path}: type {kick.type!r}, not 'preview'", 1)
    if kick.robot != robot_id:
        return fail(
            name, f"--preview-kick FILE {path}: a kick for {kick.robot!r}, not {robot_id!r}",
            EXIT_INVALID,
        )  # fmt: skip
    return at, kick


def report(
    name: str, args: argparse.Namespace, robot: object, commands: list[object], at: float,
    kick: Kick, contact_s: float | None,
) -> tuple[str, int]:  # fmt: skip
    """The preview kick's timing line (from the hybrid controller run in the library: its plan
    does not depend on the sensors) and, with ``--plot``, Figure 6 written; returns the line and
    0, or an exit code after printing why the plot was not written."""
    from ..preview.figure import figure6_png, hybrid_trace
    from ..robot.platform import Robot
    from ..sim.walk_run import WalkCommand

    assert isinstance(robot, Robot)
    cmds = [(c.vx, c.vy, c.vyaw, c.seconds) for c in commands if isinstance(c, WalkCommand)]
    trace = hybrid_trace(robot, cmds, kick, at)
    line = f"preview kick {kick.name}: triggered at {at:.2f} s"
    if trace.switch_in_s is None or trace.switch_out_s is None or trace.strike_s is None:
        line += ", never played (the walk did not reach a step on the kick foot)"
    else:
        hit = "" if contact_s is None else f", ball hit at {contact_s:.2f} s"
        line += (
            f", walk hands over at {trace.switch_in_s:.2f} s, strike (planned) at"
            f" {trace.strike_s:.2f} s{hit}, walking again at {trace.switch_out_s:.2f} s: start"
            f" {(contact_s if contact_s is not None else trace.strike_s) - at:.2f} s, total"
            f" {trace.switch_out_s - at:.2f} s"
        )
    if args.plot:
        code = write_output(
            name, args.plot, figure6_png(trace), force=args.force, inputs=preview_input(args)
        )
        if code:
            return line, code
    return line, 0
