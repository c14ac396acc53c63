"""``kick-designer play``: the approach as the paper measured it, in MuJoCo.

The robot stands at the walk's stance (the scene of :func:`designer.sim.world.scene_for`, the DC
servos), the ball ``approach`` m ahead of the feet's midpoint at ``bearing`` (deg, + to the left),
to be kicked toward the robot's starting heading (world +x; a side kick sideways). After settling,
the approach controller of the file's type (:mod:`designer.controllers.approach`: the ball's
position relative to the robot's torso, or for a stationary kick its planted sole, from the
simulator, perfect perception) walks to the ball, aligns within the tolerances and kicks: a
``walk_kick`` file inside the walk (its step sequence), a ``stationary`` file after stopping the
walk (the stationary kick controller, as ``simulate`` plays it), a ``preview`` file with the hybrid
controller (walk → preview kick → walk); then the robot walks after the ball at ``AFTER_SPEED`` m/s
for ``AFTER_S`` s, and the ball's roll is finished on the field alone until it stops.

Figures (:class:`PlayResult`), times in s from the first command: ``align_time_s`` when the
alignment is reached (the kick is started; a stationary kick: the walk's stop is commanded, and
when it stood out of the tolerances and aligned again, the last time); ``start_time_s``
alignment reached → the kick foot meets the ball (first contact); ``total_time_s`` alignment
reached → walking after the ball again (a walk-kick: the kick's last step, the close-up, has
been played and the queue plays walking steps; a preview kick: the walk has taken the COM back;
a stationary kick: back at the walk's stance and the walk started); ``wait_time_s`` alignment
reached → the kick's own motion begins (a walk-kick: its first step, once the walk step under way
has ended; a preview kick: the preview controller's, at the same step boundary; a stationary
kick: its first element, after the walk's stop, the stand and the move to the kick's stance), so
``total_time_s − wait_time_s`` is the kick's own length; ``distance_m`` the ball's
travel on the ground from the alignment to where it stops; ``direction_deg`` its direction
against the intended one (+ to the left); ``fell`` as the kick simulation judges it (torso
below ``fall_height_m`` or tilted past 45°).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from functools import partial

import mujoco
import numpy as np

from ..controllers.approach import SETTLE_S as STAND_S
from ..controllers.approach import TRANSITION_S, Approach, approach_for, seen_ball
from ..errors import KickDesignerError, OptionError
from ..frames import FloatArray
from ..kick.io import Kick, dump_kick, parse_kick
from ..kick.playable import walk_refusal
from ..limits import check_simulation
from ..robot.platform import Robot, load_robot
from ..robot.playing_field import Ball, Surface
from ..walk import WalkController
from ..walk.queue import Played
from . import pool
from .loop import (
    BALL_STOP_SPEED_MPS,
    ROLL_LIMIT_S,
    Loop,
    Period,
    ServoedModel,
    roll_out,
    servoed_model,
    settle,
)
from .perturb import Perturbation
from .record import NO_ZMP, Recorder, Recording
from .result import stats
from .sensors import Sensors
from .trials import MAX_TRIAL_INDEX
from .walk_run import walk_stance, walk_trial_perturbation
from .world import Overlap, ball_overlap, place_robot, put_ball, scene_for, sighted_pose

APPROACH_LIMIT_S = 10.0
"""Simulated seconds the robot has to reach the alignment before the run gives up."""
AFTER_S = 1.0
"""Walking after the ball, s, after the kick."""
AFTER_SPEED = 0.05
"""Walking after the ball, m/s forward."""
MAX_BEARING_DEG = 30.0
"""Randomised trials: the ball's bearing at the start lies within ± this."""
PLAY_SECONDS = APPROACH_LIMIT_S + AFTER_S + 2.0
"""Simulated seconds one play of a walk-kick or preview kick may take at most (approach, kick
and the walk after the ball); a stationary kick's: :func:`play_seconds`."""
STOP_ALLOWANCE_S = 1.5
"""A stationary kick: simulated seconds allowed for the walk's stop."""
PLAYED_TYPES = ("stationary", "walk_kick", "preview")
"""The kick types ``play`` runs (a ``walk_kick`` with its step sequence)."""
RECORD_RATE_HZ = 50.0
"""A recorded play keeps the state at about this rate (every k-th control period, k the
control rate / this, rounded): enough for playback and a 25 fps video, not every tick."""


class PlayError(KickDesignerError):
    """A kick file ``play`` cannot play."""


@dataclass(frozen=True)
class PlayResult:
    """One play (see the module docstring): m, deg, s."""

    robot: str
    kick: str
    type: str
    approach_m: float
    bearing_deg: float
    distance_m: float | None
    direction_deg: float | None
    align_time_s: float | None
    start_time_s: float | None
    total_time_s: float | None
    wait_time_s: float | None
    fell: bool
    fall_time_s: float | None
    kicked: bool
    sim_time_s: float
    perturbation: dict[str, object] | None = None

    def to_json(self) -> dict[str, object]:
        def num(x: object) -> object:
            if isinstance(x, float):
                return round(x, 6) if math.isfinite(x) else None
            return x

        return {k: num(v) for k, v in asdict(self).items()}


@dataclass(frozen=True)
class PlayRun:
    """One play: its figures and, when recorded, its time series (:mod:`.record`'s arrays, at
    about :data:`RECORD_RATE_HZ`; ``t`` s from the first command, the approach included; ``zmp``
    not measured, NaN)."""

    result: PlayResult
    recording: Recording | None = field(default=None, repr=False)


def check_play_kick(kick: Kick, robot: Robot) -> None:
    """:class:`PlayError` unless some controller plays ``kick`` from the walk (a ``stationary``
    or ``preview`` file, or a ``walk_kick`` with its step sequence) on a walking ``robot``."""
    if kick.type == "walk_kick" and not kick.is_walk_kick:
        raise PlayError(
            f"{kick.name}: type 'walk_kick' without its step sequence (field 'walk', format"
            " kick-designer.kick/2): the walk-kick controller has nothing to play"
        )
    if kick.type not in PLAYED_TYPES:
        raise PlayError(
            f"{kick.name}: type {kick.type!r}: play runs the types {', '.join(PLAYED_TYPES)}"
        )
    refusal = walk_refusal(robot)
    if refusal is not None:
        raise PlayError(refusal)
    if kick.robot != robot.id:
        raise PlayError(f"{kick.name}: robot {kick.robot!r}: this play runs {robot.id}")


def play_seconds(kick: Kick) -> float:
    """Simulated seconds one play of ``kick`` may take at most: :data:`APPROACH_LIMIT_S`, the
    kick (a stationary kick: its duration, the stop, the settle and both transitions), the walk
    after the ball and an allowance of 2 s."""
    if kick.type == "stationary":
        kick_s = kick.duration + STAND_S + 2 * TRANSITION_S + STOP_ALLOWANCE_S
        return APPROACH_LIMIT_S + kick_s + AFTER_S + 2.0
    return PLAY_SECONDS


def play(
    kick: Kick,
    robot: Robot,
    approach: float = 0.5,
    bearing_deg: float = 0.0,
    direction_deg: float | None = None,
    ball_xy: tuple[float, float] | None = None,
    perturbation: Perturbation | None = None,
    after_s: float = AFTER_S,
    timestep: float | None = None,
) -> PlayResult:
    """The figures of one play (:func:`play_run` unrecorded)."""
    return play_run(
        kick,
        robot,
        approach,
        bearing_deg,
        direction_deg,
        ball_xy,
        perturbation,
        after_s,
        timestep,
    ).result


@dataclass
class _PlayState:
    """One play's running figures between ticks (times s from the first command)."""

    direction: float
    attempts: int = 0
    align_t: float | None = None
    begin_t: float | None = None
    contact_t: float | None = None
    walking_t: float | None = None
    fell_t: float | None = None
    ball0: FloatArray | None = None

    def since_align(self, t: float | None) -> float | None:
        """``t`` counted from the alignment (None when either is)."""
        return None if t is None or self.align_t is None else t - self.align_t


def _drive(controller: Approach, st: _PlayState, loop: Loop, t: float, after_s: float) -> bool:
    """Before the tick at ``t``: the ball seen by the approach, the alignment and walking-again
    times; True when the play is over (not aligned in time, or walked after the ball)."""
    data, ix = loop.data, loop.index
    if st.align_t is not None and st.begin_t is None and controller.kick_begun:
        st.begin_t = t  # whether or not the ball is sighted now
    if st.walking_t is None and not controller.triggered and t > APPROACH_LIMIT_S:
        return True
    sighting = controller.sighted_from
    if st.walking_t is None and sighting is not None:
        # the ball relative to the robot (its torso or planted sole), carried into the walk's frame
        body, planned = sighting
        a = ix.ball_qpos
        seen = seen_ball(data.qpos[a : a + 2], st.direction, sighted_pose(ix, data, body), planned)
        controller.update(seen[:2], float(seen[2]))
        if controller.triggered and controller.attempts != st.attempts:
            # alignment reached (again, when a stationary kick stood out of the tolerances
            # and re-aligned: its figures count from the alignment that started the kick)
            st.attempts = controller.attempts
            st.align_t, st.begin_t, st.contact_t = t, None, None
            st.ball0 = data.qpos[a : a + 2].copy()
        if controller.walking_again and st.align_t is not None:
            st.walking_t = t
            controller.set_command(AFTER_SPEED, 0.0, 0.0)
    elif st.walking_t is not None and t >= st.walking_t + after_s:
        return True
    return False


def _play_start(
    kick: Kick,
    robot: Robot,
    ball: FloatArray,
    perturbation: Perturbation | None,
    timestep: float | None,
    field: tuple[str, str] = ("ball_xy", "ball_xy"),
) -> tuple[ServoedModel, Approach]:
    """The servoed model with the robot settled at the walk's stance and the ball at rest at
    ``ball`` (m, stance frame), and the approach controller of ``kick``'s type; an
    :class:`designer.errors.OptionError` naming ``field`` (the option, and how its value reads)
    when the ball would start inside the robot."""
    scene = scene_for(robot)
    built = servoed_model(scene, robot, "dc", perturbation, timestep)
    controller = approach_for(robot, kick, scene.ball_radius)
    torso, q0 = _stance(robot)
    place_robot(scene, built.model, built.data, torso, q0)
    put_ball(scene, built.model, built.data, ball)
    overlap = ball_overlap(scene, built.model, built.data)
    if overlap is not None:
        raise OptionError(field[0], f"{field[1]}: {overlap_message(ball, overlap)}")
    settle(built, torso, q0, ball)
    return built, controller


def _stance(robot: Robot) -> tuple[FloatArray, FloatArray]:
    """The walk's stance a play starts from (:func:`designer.sim.walk_run.walk_stance`)."""
    walk = WalkController(robot)
    walk.reset()
    return walk_stance(robot, walk)


def overlap_message(ball: FloatArray, overlap: Overlap) -> str:
    """Why a ball at ``ball`` (x, y; m, stance frame) cannot start a play."""
    return (
        f"the ball at ({float(ball[0]):+.3f}, {float(ball[1]):+.3f}) m would start"
        f" {overlap.depth_m * 1e3:.1f} mm inside the robot's {overlap.body} at the walk's"
        " stance: a play's ball must start clear of the robot"
    )


def start_overlap(robot: Robot, ball: tuple[float, float] | FloatArray) -> Overlap | None:
    """Where a ball at ``ball`` (x, y; m, stance frame) would overlap ``robot`` standing at the
    walk's stance (:func:`designer.sim.world.ball_overlap`), None when it starts clear."""
    scene = scene_for(robot)
    model = scene.model
    data = mujoco.MjData(model)
    place_robot(scene, model, data, *_stance(robot))
    put_ball(scene, model, data, ball)
    return ball_overlap(scene, model, data)


def _ball_start(
    approach: float, bearing_deg: float, ball_xy: tuple[float, float] | None
) -> FloatArray:
    """The ball's start (x, y), m, stance frame: ``ball_xy``, else ``approach`` m ahead at
    ``bearing_deg``."""
    if ball_xy is not None:
        return np.asarray(ball_xy, dtype=float)
    b = math.radians(bearing_deg)
    return np.array([approach * math.cos(b), approach * math.sin(b)])


def play_run(
    kick: Kick,
    robot: Robot,
    approach: float = 0.5,
    bearing_deg: float = 0.0,
    direction_deg: float | None = None,
    ball_xy: tuple[float, float] | None = None,
    perturbation: Perturbation | None = None,
    after_s: float = AFTER_S,
    timestep: float | None = None,
    record: bool = False,
) -> PlayRun:
    """Play ``kick`` (a ``walk_kick``, ``stationary`` or ``preview`` file) on ``robot`` from
    ``approach`` m before the ball at ``bearing_deg`` (or the ball at ``ball_xy``, m in the
    stance frame), to be kicked toward ``direction_deg`` (the stance frame's x is 0; ``None``:
    the kick's own direction from the starting heading, 0 for a front kick, sideways for a side
    kick, so the robot keeps facing ahead). ``timestep``: the physics step, s (default the
    scene's 1 ms; :func:`designer.sim.loop.check_timestep`). ``record`` keeps the time series
    (:class:`PlayRun`; it only reads the state: the figures are the same). Never raises for
    what the physics does."""
    check_play_kick(kick, robot)
    if not (math.isfinite(approach) and 0.0 <= approach <= 3.0):
        raise OptionError("approach", f"approach {approach!r} m: must lie within [0, 3] m")
    limit_s = play_seconds(kick)
    check_simulation(limit_s, 1, "approach")
    ball = _ball_start(approach, bearing_deg, ball_xy)
    where = (
        ("approach", f"approach {approach:g} m at bearing {bearing_deg:g} deg")
        if ball_xy is None
        else ("ball_xy", f"ball_xy ({ball_xy[0]:g}, {ball_xy[1]:g}) m")
    )
    built, controller = _play_start(kick, robot, ball, perturbation, timestep, where)
    if direction_deg is None:
        direction = controller.default_direction
    else:
        direction = math.radians(direction_deg)
    st = _PlayState(direction)
    push = perturbation.push if perturbation is not None else None
    controller.start()
    loop = Loop(built, perturbation, [push] if push is not None else [])
    ctrl_dt = 1.0 / robot.control_rate
    n_ticks = math.ceil(limit_s / ctrl_dt)
    every = max(1, round(robot.control_rate / RECORD_RATE_HZ))
    roll_ticks = math.ceil(ROLL_LIMIT_S / ctrl_dt)
    recorder = Recorder(built.model, robot, (n_ticks + roll_ticks) // every + 3) if record else None
    steps: list[tuple[float, str, str]] = []  # (start s, name, support) of each step played
    t, last = _play_ticks(loop, controller, st, (recorder, steps), every, n_ticks, ctrl_dt, after_s)
    distance, heading = _play_end(loop, st, recorder, every, last, t + ctrl_dt, perturbation)
    end = (t + ctrl_dt, distance, heading)
    result = _play_result(
        kick, robot, ball, approach if ball_xy is None else None, st, end, perturbation
    )
    if recorder is not None and st.ball0 is None:
        recorder.add(t + ctrl_dt, loop.data, last.sensors, last.target, NO_ZMP)  # where it ended
    recording = recorder.finish(result, kick) if recorder is not None else None
    if recording is not None:
        recording.arrays.update(step_arrays(steps))
    return PlayRun(result, recording)


def _play_result(
    kick: Kick,
    robot: Robot,
    ball: FloatArray,
    approach: float | None,
    st: _PlayState,
    end: tuple[float, float | None, float | None],
    perturbation: Perturbation | None,
) -> PlayResult:
    """The play's figures: ``ball`` its start (m), ``approach`` the distance asked for (None:
    the ball's own), ``end`` (simulated time s, the ball's travel m, its direction deg)."""
    sim_time, distance, heading = end
    return PlayResult(
        robot=robot.id,
        kick=kick.name,
        type=kick.type,
        approach_m=float(math.hypot(*ball)) if approach is None else approach,
        bearing_deg=math.degrees(math.atan2(ball[1], ball[0])),
        distance_m=distance,
        direction_deg=heading,
        align_time_s=st.align_t,
        start_time_s=st.since_align(st.contact_t),
        total_time_s=st.since_align(st.walking_t),
        wait_time_s=st.since_align(st.begin_t),
        fell=st.fell_t is not None,
        fall_time_s=st.fell_t,
        kicked=st.contact_t is not None,
        sim_time_s=sim_time,
        perturbation=perturbation.to_json() if perturbation is not None else None,
    )


def _play_ticks(
    loop: Loop,
    controller: Approach,
    st: _PlayState,
    recording: tuple[Recorder | None, list[tuple[float, str, str]]],
    every: int,
    n_ticks: int,
    ctrl_dt: float,
    after_s: float,
) -> tuple[float, Period]:
    """The play's control ticks until it is over or the robot fell; returns the start time of
    the last tick (s) and the last period stepped. ``recording``: the recorder (None: nothing
    recorded) and the list the steps the walk plays are added to while recording
    (:func:`_step_label`)."""
    recorder, steps = recording
    last_step: list[object] = [_NOT_STARTED]

    def before_physics(t: float, tick: int, sensors: Sensors, target: FloatArray) -> None:
        if recorder is None:
            return
        played = controller.hybrid.walk.current()
        if played is not last_step[0]:
            last_step[0] = played
            steps.append(_step_label(t, played))
        if tick % every == 0:
            recorder.add(t, loop.data, sensors, target, NO_ZMP)

    t = 0.0
    last: Period | None = None
    for tick in range(n_ticks):
        t = tick * ctrl_dt
        if _drive(controller, st, loop, t, after_s):
            break
        # physics steps finer in the control periods in which a robot geom could meet the
        # ball, as simulate and walk --preview-kick step (the impact converges)
        loop.watch_contact = st.align_t is not None and st.contact_t is None
        last = loop.tick(controller, t, partial(before_physics, t, tick))
        if last.contact_t is not None:
            st.contact_t = last.contact_t
        if loop.fallen():
            st.fell_t = t + ctrl_dt
            break
    assert last is not None
    return t, last


def _play_end(
    loop: Loop,
    st: _PlayState,
    recorder: Recorder | None,
    every: int,
    last: Period,
    t_end: float,
    perturbation: Perturbation | None,
) -> tuple[float | None, float | None]:
    """After the play: the ball's roll finished on the field alone (it is beyond the robot's
    reach by then; the robot is left where it is), recorded at ``every`` ticks from ``t_end``;
    its travel from the alignment (m) and direction against the intended one (deg)."""
    if st.ball0 is None:
        return None, None
    data, ix, built = loop.data, loop.index, loop.built
    data.xfrc_applied[:] = 0.0
    ctrl_dt = 1.0 / built.scene.robot.control_rate
    if recorder is not None:
        recorder.add(t_end, data, last.sensors, last.target, NO_ZMP)  # where the play ended

    def record_roll(t_roll: float) -> None:
        k = round(t_roll / ctrl_dt)
        if recorder is not None and k > 0 and k % every == 0:
            recorder.add(t_end + t_roll, data, last.sensors, last.target, NO_ZMP)

    d = ix.ball_dof
    if math.hypot(*data.qvel[d : d + 2]) >= BALL_STOP_SPEED_MPS:
        n = math.ceil(ROLL_LIMIT_S / ctrl_dt)
        rec = record_roll if recorder is not None else None
        roll_out(built.scene, data, perturbation, 0, n, ctrl_dt, built.nsub, built.dt, rec)
    travel = data.qpos[ix.ball_qpos : ix.ball_qpos + 2] - st.ball0
    distance = float(math.hypot(*travel))
    heading = None
    if distance > 1e-3:
        ang = math.atan2(float(travel[1]), float(travel[0])) - st.direction
        heading = math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)
    return distance, heading


_NOT_STARTED = object()


def _step_label(t: float, played: Played | None) -> tuple[float, str, str]:
    """(start s, name, support foot) of the walk step ``played`` from ``t`` (``standing``,
    double support, when the walk stands)."""
    if played is None:
        return (t, "standing", "double")
    return (t, played.step.name, played.step.support)


def step_arrays(steps: list[tuple[float, str, str]]) -> dict[str, np.ndarray]:
    """A recorded play's steps as recording arrays: ``step_t`` (k,) the start of each step the
    walk played (s, the play's clock), ``step_name`` and ``step_support`` (k,) its name
    (:data:`designer.walk.step.STEP_NAMES`, or ``standing``) and support foot."""
    return {
        "step_t": np.array([s[0] for s in steps], dtype=float),
        "step_name": np.array([s[1] for s in steps], dtype=str),
        "step_support": np.array([s[2] for s in steps], dtype=str),
    }


@dataclass(frozen=True)
class PlaySpec:
    """Everything a worker needs to run play trial ``index`` (picklable); ``ball`` and
    ``surface`` the records played on (None: the robot's own)."""

    kick_json: str
    robot_id: str
    robots_dir: str | None
    approach: float
    seed: int
    index: int
    randomize: bool
    timestep: float | None = None
    ball: Ball | None = None
    surface: Surface | None = None


def trial_setup(robot: Robot, seed: int, index: int) -> tuple[float, Perturbation]:
    """Trial ``index`` of ``seed``: the ball's bearing (deg, uniform within
    ±:data:`MAX_BEARING_DEG`) and the walk's perturbation
    (:func:`designer.sim.walk_run.walk_trial_perturbation`, its push within the approach)."""
    rng = np.random.default_rng([seed, index, 1])
    bearing = float(rng.uniform(-MAX_BEARING_DEG, MAX_BEARING_DEG))
    return bearing, walk_trial_perturbation(robot, seed, index, 3.0)


def play_trial_run(spec: PlaySpec, record: bool = False) -> PlayRun:
    """One play trial (in whichever process): nominal, or randomised by :func:`trial_setup`
    (deterministic in the seed and index); ``record`` keeps its time series (the same figures)."""
    robot = load_robot(spec.robot_id, spec.robots_dir).on_field(spec.ball, spec.surface)
    kick = parse_kick(spec.kick_json)
    if not spec.randomize:
        return play_run(kick, robot, spec.approach, timestep=spec.timestep, record=record)
    bearing, pert = trial_setup(robot, spec.seed, spec.index)
    return play_run(
        kick,
        robot,
        spec.approach,
        bearing,
        perturbation=pert,
        timestep=spec.timestep,
        record=record,
    )


def run_play_trial(spec: PlaySpec) -> PlayResult:
    """One play trial (in a worker): its figures."""
    return play_trial_run(spec).result


def _play_specs(
    kick: Kick,
    robot: Robot,
    trials: int,
    approach: float,
    seed: int,
    randomize: bool,
    timestep: float | None,
) -> list[PlaySpec]:
    text = dump_kick(kick)
    folder, ball, surface = str(robot.folder.parent), robot.ball, robot.surface
    return [
        PlaySpec(text, robot.id, folder, approach, seed, i, randomize, timestep, ball, surface)
        for i in range(trials)
    ]


def replay_play_trial(
    kick: Kick,
    robot: Robot,
    seed: int,
    index: int,
    approach: float = 0.5,
    randomize: bool = True,
    timestep: float | None = None,
) -> PlayRun:
    """Trial ``index`` of :func:`play_trials` with ``seed`` (and the same options) played
    again in this process, recorded: the same bearing and perturbation (:func:`trial_setup`),
    so the same figures, with its time series for playback or a video."""
    if not (isinstance(index, int) and 0 <= index < MAX_TRIAL_INDEX):
        raise OptionError(
            "trial", f"trial {index!r}: must be a number from 0 to {MAX_TRIAL_INDEX - 1}"
        )
    check_play_kick(kick, robot)
    check_simulation(play_seconds(kick), 1, "trial")
    spec = _play_specs(kick, robot, 1, approach, seed, randomize, timestep)[0]
    return play_trial_run(replace(spec, index=index), record=True)


def check_trials(trials: int) -> int:
    """``trials`` if a whole number from 1 up, else :class:`OptionError` naming ``trials``."""
    if not (isinstance(trials, int) and not isinstance(trials, bool) and trials >= 1):
        raise OptionError("trials", f"trials {trials!r}: must be a whole number ≥ 1")
    return trials


def play_trials(
    kick: Kick,
    robot: Robot,
    trials: int,
    approach: float = 0.5,
    seed: int = 0,
    randomize: bool = True,
    jobs: int | None = None,
    timestep: float | None = None,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
) -> list[PlayResult]:
    """``trials`` plays on the local pool (:mod:`designer.sim.pool`), in trial order; bounded
    by :func:`designer.limits.check_simulation` for all of them (each :data:`PLAY_SECONDS`).
    ``progress(k)`` as plays finish; once ``cancel`` is set no further play starts
    (:class:`designer.errors.CancelledError`), as in :func:`designer.sim.trials.run_trials`."""
    check_play_kick(kick, robot)
    check_trials(trials)
    check_simulation(play_seconds(kick), trials, "trials")
    specs = _play_specs(kick, robot, trials, approach, seed, randomize, timestep)
    return pool.LocalExecutor().map(
        run_play_trial, specs, jobs=jobs, progress=progress, cancel=cancel, what="plays"
    )


def summarize(results: list[PlayResult]) -> dict[str, object]:
    """The ``play --trials --json`` document, shaped like ``simulate --trials --json``."""
    return {
        "trials": len(results),
        "falls": sum(r.fell for r in results),
        "kicked": sum(r.kicked for r in results),
        "distance_m": stats([r.distance_m for r in results]),
        "direction_deg": stats([r.direction_deg for r in results]),
        "start_time_s": stats([r.start_time_s for r in results]),
        "total_time_s": stats([r.total_time_s for r in results]),
        "wait_time_s": stats([r.wait_time_s for r in results]),
        "runs": [r.to_json() for r in results],
    }
