"""``kick-designer simulate FILE``: kick a ball in MuJoCo and measure the kick."""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any, NamedTuple

from .common import (
    OUTPUT_HELP,
    add_field_choice,
    add_jobs,
    add_ray,
    add_trials,
    check_jobs,
    check_output,
    check_trials,
    executor_of,
    fail,
    load_validated,
    on_field_or_exit,
    plural,
    write_output,
)

if TYPE_CHECKING:
    from ..controllers.stationary import Plan
    from ..kick.io import Kick
    from ..robot.platform import Robot
    from ..robot.servo_line import ServoModel
    from ..sim.record import Recording
    from ..sim.run import SimOptions
    from ..sim.uncertainty import Uncertainty

NAME = "simulate"
HELP = "simulate a stationary kick with a ball in MuJoCo: distance, direction, times, falls"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="kick file (.json)")
    add_run_options(p)
    p.add_argument(
        "--uncertainty",
        action="store_true",
        help=(
            "also run the kick at the low and high end of every ranged figure (ball restitution"
            " and contact time, rolling deceleration, friction, servo armature and friction,"
            " gains) and report the distance as nominal and range (single runs only)"
        ),
    )
    add_trials(
        p,
        "masses ±10%%, friction ±30%%, gains ±10%%, ball ±2 cm in depth and side and ±10° of"
        " bearing, a side push, gyro noise and bias, one control period of sensor latency"
        " (designer/sim/README.md)",
    )
    add_jobs(p, "processes (default: all cores)")
    p.add_argument("--json", action="store_true", help="print JSON")
    add_ray(p)
    add_force(p)
    p.add_argument(
        "--record",
        metavar="OUT.npz",
        help="save the time series (of the first trial) for playback and plots. "
        + OUTPUT_HELP.replace("OUT", "OUT.npz"),
    )


def add_run_options(p: argparse.ArgumentParser) -> None:
    """What one simulation runs with: the ball's place, the ball and the surface, the
    stabiliser, the servo model, the step and a push."""
    p.add_argument(
        "--ball-offset",
        nargs=2,
        type=float,
        metavar=("DX", "DY"),
        default=(0.0, 0.0),
        help=(
            "ball placement, m (forward, left), from touching the kick foot's striking edge"
            " (the toe line for front kicks); default 0 0"
        ),
    )
    add_field_choice(p)
    p.add_argument("--no-stabilizer", action="store_true", help="switch the IMU feedback off")
    p.add_argument(
        "--ideal-servo",
        action="store_true",
        help=(
            "servos with their full stall torque at any speed (the model before issue 9; the"
            " default is the DC motor's torque-speed line at the supply voltage; single runs"
            " only)"
        ),
    )
    p.add_argument(
        "--timestep",
        type=float,
        default=None,
        metavar="S",
        help=(
            "physics step, s (default 0.001); steps are 16x finer while the ball is within reach"
            " of the robot (single runs only)"
        ),
    )
    p.add_argument(
        "--push",
        nargs=3,
        type=float,
        metavar=("T", "FX", "FY"),
        default=None,
        help=(
            "push the torso at T s after the kick command with the force FX FY, N (world frame:"
            " x forward, y left) for 0.1 s (single runs only)"
        ),
    )


def add_force(p: argparse.ArgumentParser, more: str = "") -> None:
    p.add_argument(
        "--force",
        action="store_true",
        help=f"run a kick that fails validation (its problems are printed as warnings){more}",
    )


def ball_offset_or_exit(
    command: str, kick: Kick, robot: Robot, values: tuple[float, float]
) -> tuple[float, float] | int:
    """The ``--ball-offset`` as floats, or exit 2 after saying why it puts the ball into a foot
    (:func:`designer.sim.placement.ball_offset_problem`)."""
    from ..sim.placement import ball_offset_problem

    offset = (float(values[0]), float(values[1]))
    if not all(abs(v) <= 1.0 for v in offset):
        return fail(
            command, f"--ball-offset {offset[0]:g} {offset[1]:g}: each must be in [-1, 1] m"
        )
    problem = ball_offset_problem(robot, kick, offset)
    if problem is not None:
        return fail(command, problem)
    return offset


class Placed(NamedTuple):
    """A kick file loaded, validated and placed once (:func:`load_placed`): the kick, its
    robot, the checked ball offset (m, forward and left) and the kick's plan prepared from the
    trajectory its validation generated (what every simulation of the command runs)."""

    kick: Kick
    robot: Robot
    offset: tuple[float, float]
    plan: Plan


def load_placed(command: str, args: argparse.Namespace) -> Placed | int:
    """``args.file``'s kick, its robot and plan (:func:`~designer.commands.common.load_validated`
    with ``args.robots`` and ``args.force``) and the checked ``args.ball_offset``
    (:func:`ball_offset_or_exit`); or the exit code after printing why not."""
    from ..controllers.stationary import prepare

    loaded = load_validated(command, args.file, args.robots, force=args.force)
    if isinstance(loaded, int):
        return loaded
    kick = loaded.kick
    robot = on_field_or_exit(command, loaded.robot, args)
    if isinstance(robot, int):
        return robot
    offset = ball_offset_or_exit(command, kick, robot, args.ball_offset)
    if isinstance(offset, int):
        return offset
    return Placed(kick, robot, offset, prepare(robot, kick, loaded.trajectory))


def _usage_problem(args: argparse.Namespace) -> int:
    """Exit 2 after saying what is wrong with the options alone (before the file is read),
    else 0."""
    if code := check_jobs(NAME, args.jobs):
        return code
    code = check_trials(NAME, args, "simulations")
    if code:
        return code
    if args.record:
        return check_output(NAME, args.record, force=args.force, inputs=[args.file])
    return 0


def _single_only(args: argparse.Namespace, single: bool) -> int:
    """Exit 2 when a single-run option meets trials (or ``--ray`` a single run), else 0."""
    uncertain = args.uncertainty or None
    for given, option in (
        (args.timestep, "--timestep"),
        (args.push, "--push"),
        (uncertain, "--uncertainty"),
    ):
        if given is not None and not single:
            print(
                f"kick-designer simulate: {option} applies to single runs only"
                " (not with --trials or --randomize)",
                file=sys.stderr,
            )
            return 2
    if single and args.ray:
        return fail(
            NAME, "--ray runs randomised trials (--trials N --randomize); a single run runs here"
        )
    return 0


def _record(args: argparse.Namespace, recording: Recording | None) -> int:
    """Write ``--record``'s file when asked and there is a recording; the exit code."""
    if not args.record or recording is None:
        return 0
    return write_output(
        NAME, args.record, recording.to_bytes(), force=args.force, inputs=[args.file]
    )


def run(args: argparse.Namespace) -> int:
    code = _usage_problem(args)
    if code:
        return code
    placed = load_placed(NAME, args)
    if isinstance(placed, int):
        return placed
    single = args.trials == 1 and not args.randomize
    code = _single_only(args, single)
    if code:
        return code
    return _run_single(args, placed) if single else _run_trials(args, placed)


def _run_single(args: argparse.Namespace, placed: Placed) -> int:
    from ..sim.perturb import single_push
    from ..sim.run import SimOptions, simulate

    push = single_push(*args.push) if args.push is not None else None
    options = SimOptions(
        ball_offset=placed.offset,
        stabilize=not args.no_stabilizer,
        record=bool(args.record),
        servo_model=_servo_model(args),
        timestep=args.timestep,
        push=push,
        ball=placed.robot.ball,
        surface=placed.robot.surface,
    )
    run_ = simulate(placed.kick, placed.robot, options, plan=placed.plan)
    code = _record(args, run_.recording)
    if code:
        return code
    doc, line = run_.result.to_json(), None
    if args.uncertainty:
        spread = _uncertainty(placed, options)
        doc["uncertainty"], line = spread.to_json(), spread.line()
    if args.json:
        print(json.dumps(doc, indent=2))
    else:
        print(run_.result.summary())
        if line is not None:
            print(f"  distance with its uncertainty: {line}")
    return 0


def _uncertainty(placed: Placed, options: SimOptions) -> Uncertainty:
    """``--uncertainty``: the kick at both ends of every ranged figure, with a progress bar."""
    from ..sim.trials import progress_bar
    from ..sim.uncertainty import uncertainty, uncertainty_runs

    kick, robot = placed.kick, placed.robot
    runs = uncertainty_runs(robot)
    with progress_bar(runs, f"{robot.id}/{kick.name} uncertainty", "run") as bar:
        return uncertainty(kick, robot, options, plan=placed.plan, progress=bar.update)


def _servo_model(args: argparse.Namespace) -> ServoModel:
    return "ideal" if args.ideal_servo else "dc"


def _run_trials(args: argparse.Namespace, placed: Placed) -> int:
    from ..sim.run import SimOptions
    from ..sim.trials import TrialOptions, progress_bar, replay_trial, run_trials, summarize

    kick, robot, offset, plan = placed
    options = TrialOptions(
        seed=args.seed,
        randomize=args.randomize,
        sim=SimOptions(
            ball_offset=offset,
            stabilize=not args.no_stabilizer,
            servo_model=_servo_model(args),
            ball=robot.ball,
            surface=robot.surface,
        ),
        robots_dir=args.robots,
    )
    with progress_bar(args.trials, f"{robot.id}/{kick.name}") as bar:
        results = run_trials(
            kick,
            robot,
            args.trials,
            options,
            plan=plan,
            jobs=args.jobs,
            progress=bar.update,
            executor=executor_of(args),
        )
    if args.record:
        code = _record(args, replay_trial(kick, robot, 0, options, plan).recording)
        if code:
            return code
    doc = summarize(results)
    if args.json:
        print(json.dumps(doc, indent=2))
    else:
        _print_trials(args, f"{robot.id}/{kick.name}", doc)
    return 0


def _print_trials(args: argparse.Namespace, title: str, doc: dict[str, Any]) -> None:
    """The text summary of ``simulate --trials``' document ``doc``."""
    d, s, tt = doc["distance_m"], doc["start_time_s"], doc["total_time_s"]

    def ms(x: dict[str, Any]) -> str:
        return "n/a" if x["mean"] is None else f"{x['mean']:.2f} ± {x['std']:.2f}"

    print(
        f"{title}: {plural(doc['trials'], 'trial')}"
        f"{' (randomised, seed ' + str(args.seed) + ')' if args.randomize else ''},"
        f" {plural(doc['falls'], 'fall')}, stabiliser {'off' if args.no_stabilizer else 'on'}"
    )
    print(f"  distance {ms(d)} m, start time {ms(s)} s, total time {ms(tt)} s")
    print(
        f"  direction {ms(doc['direction_deg'])} deg, ball speed {ms(doc['ball_speed_mps'])} m/s,"
        f" torque warnings in {plural(doc['torque_warnings'], 'trial')}"
    )
