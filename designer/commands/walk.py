"""``kick-designer walk --robot ID --command VX VY VYAW SECONDS ...``: walk in MuJoCo."""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import replace
from typing import TYPE_CHECKING

from . import walk_preview
from .common import (
    EXIT_INVALID,
    OUTPUT_HELP,
    add_trials,
    check_output,
    check_trials,
    fail,
    plural,
    write_output,
)

if TYPE_CHECKING:
    from ..kick.io import Kick
    from ..robot.platform import Robot
    from ..sim.walk_run import WalkCommand, WalkOptions
    from ..walk.step import Side

NAME = "walk"
HELP = "walk a robot in MuJoCo through velocity commands: distance, heading, speed, falls"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot", required=True, metavar="ID", help="platform id (kick-designer robots)"
    )
    p.add_argument(
        "--command",
        dest="commands",
        nargs=4,
        type=float,
        action="append",
        required=True,
        metavar=("VX", "VY", "VYAW", "SECONDS"),
        help=(
            "walk at VX m/s forward, VY m/s left, VYAW rad/s (counter-clockwise) for SECONDS s;"
            " repeat for more (run in order); 0 0 0 stands still (stops the walk); after the last"
            " the walk stops"
        ),
    )
    p.add_argument(
        "--kick",
        nargs=2,
        metavar=("TIME", "FOOT"),
        default=None,
        help=(
            "a front walk-kick with FOOT (left or right) triggered TIME s after the first"
            " command, at a ball put where the kick step meets it"
        ),
    )
    walk_preview.add_arguments(p)  # --preview-kick TIME FILE, --plot OUT.png
    p.add_argument("--no-feedback", action="store_true", help="switch the walk's gyro feedback off")
    add_trials(
        p,
        "masses ±10%%, friction ±30%%, gains ±10%%, a side push, gyro noise and bias, one"
        " control period of sensor latency (designer/sim/README.md)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--force", action="store_true", help="replace a read-only --record file")
    p.add_argument(
        "--record",
        metavar="OUT.npz",
        help="save the time series (of the first trial) for playback and plots. "
        + OUTPUT_HELP.replace("OUT", "OUT.npz"),
    )


def _summary(r: object) -> str:
    from ..sim.walk_run import WalkResult

    assert isinstance(r, WalkResult)
    dx, dy = r.displacement_m
    margin = "n/a" if r.zmp_margin_min_m is None else f"{1000 * r.zmp_margin_min_m:.1f} mm"
    fell = f"FELL at {r.fall_time_s:.2f} s" if r.fell else "no fall"
    ball = ""
    if r.ball_distance_m is not None:
        touched = (
            "never touched" if r.ball_contact_s is None else f"hit at {r.ball_contact_s:.2f} s"
        )
        direction = r.ball_direction_deg or 0.0
        ball = f"; ball {r.ball_distance_m:.3f} m at {direction:+.1f} deg ({touched})"
    return (
        f"{r.robot}: {r.distance_m:.3f} m ({dx:+.3f} forward, {dy:+.3f} left), heading"
        f" {r.heading_change_deg:+.1f} deg, mean speed {r.mean_speed_mps:.3f} m/s over"
        f" {r.commanded_s:g} s, {plural(r.steps, 'step')}, {fell},"
        f" {'stopped' if r.stopped else 'not stopped'}, least CoP margin {margin}{ball}"
    )


def _kick_option(args: argparse.Namespace, total_s: float) -> tuple[float, Side] | int | None:
    """``--kick TIME FOOT`` as ``(time s, foot)``, ``None`` without it, or the exit code of its
    refusal (a time outside ``[0, total_s]``, a foot other than left or right)."""
    if args.kick is None:
        return None
    when, foot = args.kick
    try:
        at = float(when)
    except ValueError:
        at = math.nan
    if not (math.isfinite(at) and 0.0 <= at <= total_s):
        return fail(NAME, f"--kick TIME {when}: must be a number from 0 to {total_s:g} s")
    if foot not in ("left", "right"):
        return fail(NAME, f"--kick FOOT {foot!r}: must be left or right")
    return (at, foot)


def _write_recording(args: argparse.Namespace, data: bytes) -> int:
    """Write ``--record``'s file; the exit code (0 when written)."""
    return write_output(
        NAME, args.record, data, force=args.force, inputs=walk_preview.preview_input(args)
    )


def _run_once(
    args: argparse.Namespace,
    robot: Robot,
    commands: list[WalkCommand],
    options: WalkOptions,
    preview: tuple[float, Kick] | None,
) -> int:
    """One walk without randomisation: its summary (or JSON), its recording and the preview
    kick's report; the exit code."""
    from ..sim.walk_run import simulate_walk

    done = simulate_walk(robot, commands, replace(options, record=bool(args.record)))
    if args.record and done.recording is not None:
        code = _write_recording(args, done.recording.to_bytes())
        if code:
            return code
    print(json.dumps(done.result.to_json(), indent=2) if args.json else _summary(done.result))
    if preview is not None:
        line, code = walk_preview.report(
            NAME, args, robot, list(commands), *preview, done.result.ball_contact_s
        )
        if not args.json:
            print(line)
        if code:
            return code
    return 0


def _run_trials(
    args: argparse.Namespace, robot: Robot, commands: list[WalkCommand], options: WalkOptions
) -> int:
    """``--trials N`` walks (randomised with ``--randomize``): their summary (or JSON) and the
    first trial's recording; the exit code."""
    from ..sim.walk_run import simulate_walk, walk_trial_perturbation, walk_trials

    trials = walk_trials(robot, commands, args.trials, args.seed, args.randomize, options)
    if args.record:
        duration = float(sum(c.seconds for c in commands))
        pert = walk_trial_perturbation(robot, args.seed, 0, duration)
        rec = simulate_walk(robot, commands, replace(options, perturbation=pert, record=True))
        if rec.recording is not None:
            code = _write_recording(args, rec.recording.to_bytes())
            if code:
                return code
    doc = trials.to_json()
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    d, h = doc["distance_m"], doc["heading_change_deg"]
    assert isinstance(d, dict) and isinstance(h, dict)
    print(
        f"{robot.id}: {plural(len(trials.runs), 'trial')} (randomised, seed {args.seed}),"
        f" {plural(trials.falls, 'fall')}; distance {d['mean']:.3f} ± {d['std']:.3f} m,"
        f" heading {h['mean']:+.1f} ± {h['std']:.1f} deg"
    )
    return 0


def run(args: argparse.Namespace) -> int:
    from ..errors import OptionError
    from ..robot.platform import load_robot
    from ..sim.loop import check_timestep
    from ..sim.walk_run import WalkCommand, WalkOptions, check_commands
    from ..walk.walk_errors import WalkCommandError

    code = check_trials(NAME, args, "walks")
    if code:
        return code
    if args.record:
        code = check_output(
            NAME, args.record, force=args.force, inputs=walk_preview.preview_input(args)
        )
        if code:
            return code
    robot = load_robot(args.robot, args.robots)
    commands = [WalkCommand(*c) for c in args.commands]
    try:
        check_commands(robot, commands)
    except WalkCommandError as exc:
        return fail(NAME, exc.message, EXIT_INVALID)
    kick = _kick_option(args, sum(c.seconds for c in commands))
    if isinstance(kick, int):
        return kick
    preview = walk_preview.parse(NAME, args, sum(c.seconds for c in commands), robot.id)
    if isinstance(preview, int):
        return preview
    dx, dy = (0.0, 0.0) if args.ball_offset is None else args.ball_offset
    options = WalkOptions(
        feedback=not args.no_feedback, kick=kick, preview_kick=preview, timestep=args.timestep,
        ball_offset_m=(float(dx), float(dy)),
    )  # fmt: skip
    if args.timestep is not None:
        try:
            check_timestep(args.timestep, 1.0 / robot.control_rate)
        except OptionError as exc:
            return fail(NAME, f"--timestep {args.timestep:g}: {exc.message}")
    if args.trials == 1 and not args.randomize:
        return _run_once(args, robot, commands, options, preview)
    return _run_trials(args, robot, commands, options)
