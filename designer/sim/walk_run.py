"""One simulated walk: the :class:`~designer.walk.WalkController` driving the robot in MuJoCo.

The same scene as the kick simulation (:func:`designer.sim.world.scene_for`: the platform on
turf, the ball parked out of the way), the same servos (:mod:`designer.robot.servo_line`, the DC
motor model by default) and sensors (:mod:`designer.sim.sensors`). The robot is placed at the walk's
stance, let settle for ``SETTLE_S``, then plays the commands in order: each
:class:`WalkCommand` is a velocity (vx m/s, vy m/s, vyaw rad/s, in the feet's midpoint frame)
held for ``seconds``; a non-zero command starts the walk (one weight-shift step first), a zero
command stops it (the feet close and the robot stands), and after the last command the walk is
stopped and given up to ``STOP_LIMIT_S`` to come to rest. Time 0 is the first command.

The result (:class:`WalkResult`) measures the torso site in the world frame (= the walk's
stance frame at time 0): straight-line displacement, heading change (unwrapped, so a half turn
is 180°), mean speed, falls (torso below ``fall_height_m`` or tilted past 45°, as the kick
simulation judges), and the least margin of the measured centre of pressure inside the
support polygon of the bearing feet (:class:`designer.sim.support.SupportMeter`, sampled at
50 Hz, as the kick simulation reports it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from functools import partial

import mujoco
import numpy as np

from ..errors import OptionError, WorkLimitError
from ..frames import FloatArray
from ..kick.io import Kick
from ..limits import MAX_SIM_SECONDS
from ..preview.hybrid import HybridController
from ..preview.kick_plan import BALL_CONTACT_BEFORE_M, ball_in_support
from ..robot.platform import Robot
from ..robot.servo_line import ServoModel
from ..walk import WalkController
from ..walk.controller import joint_targets, match_com
from ..walk.kick_steps import FrontWalkKick
from ..walk.step import Side, Step, other
from ..walk.walk_errors import WalkCommandError
from . import perturb
from .loop import ROLL_LIMIT_S, Loop, clear_of_ball, roll_out, servoed_model, settle
from .perturb import Perturbation
from .record import Recorder, Recording
from .sensors import Sensors
from .support import ZMP_SAMPLE_S, SupportMeter
from .world import SETTLE_S, Scene, put_ball, scene_for

STOP_LIMIT_S = 3.0
"""After the last command: time allowed for the walk to stop and the robot to come to rest."""
REST_HOLD_S = 0.3
"""The robot counts as at rest once the walk has stopped and this time has passed."""
MAX_COMMANDS = 100
MAX_COMMAND_SECONDS = 120.0


@dataclass(frozen=True)
class WalkCommand:
    """Walk at ``vx`` m/s forward, ``vy`` m/s left, ``vyaw`` rad/s (counter-clockwise) for
    ``seconds`` s; all zero: stand (stop the walk)."""

    vx: float
    vy: float
    vyaw: float
    seconds: float

    @property
    def moving(self) -> bool:
        return bool(self.vx or self.vy or self.vyaw)


def check_commands(robot: Robot, commands: Sequence[WalkCommand]) -> tuple[WalkCommand, ...]:
    """``commands`` if every value is a finite number within the platform's walk limits (and the
    durations positive, at most ``MAX_COMMAND_SECONDS`` each, ``MAX_COMMANDS`` of them), else
    :class:`designer.walk.walk_errors.WalkCommandError` naming the command, field, value and
    limit."""
    if not commands:
        raise WalkCommandError("commands: give at least one command (VX VY VYAW SECONDS)")
    if len(commands) > MAX_COMMANDS:
        raise WalkCommandError(f"commands: {len(commands)} given, at most {MAX_COMMANDS}")
    lo, hi = robot.spec.walk.velocity_limits
    units = ("m/s", "m/s", "rad/s")
    for i, c in enumerate(commands):
        for k, name in enumerate(("vx", "vy", "vyaw")):
            v = float(getattr(c, name))
            if not math.isfinite(v) or not (lo[k] - 1e-9 <= v <= hi[k] + 1e-9):
                raise WalkCommandError(
                    f"command {i + 1} {name} {v:g} {units[k]}: must lie within"
                    f" [{lo[k]:.4g}, {hi[k]:.4g}] {units[k]} ({robot.id}'s [walk] limits)"
                )
        s = float(c.seconds)
        if not (math.isfinite(s) and 0.0 < s <= MAX_COMMAND_SECONDS):
            raise WalkCommandError(
                f"command {i + 1} seconds {s:g}: must be > 0 and ≤ {MAX_COMMAND_SECONDS:g} s"
            )
    return tuple(commands)


def walk_duration(commands: Sequence[WalkCommand]) -> float:
    """Simulated seconds a walk may take: the commands and the stop allowance (settle apart)."""
    return float(sum(c.seconds for c in commands)) + STOP_LIMIT_S


def check_walk_work(commands: Sequence[WalkCommand], runs: int, field: str) -> float:
    """Simulated seconds of ``runs`` walks through ``commands`` (with the settle and the stop
    allowance), or :class:`designer.errors.WorkLimitError` naming ``field`` beyond
    :data:`designer.limits.MAX_SIM_SECONDS`."""
    each = walk_duration(commands) + SETTLE_S
    seconds = each * runs
    if seconds > MAX_SIM_SECONDS:
        raise WorkLimitError(
            field,
            f"{runs} walk(s) × ({walk_duration(commands) - STOP_LIMIT_S:g} s of commands +"
            f" {STOP_LIMIT_S + SETTLE_S:g} s settle and stop) = {seconds:g} simulated s;"
            f" the limit is {MAX_SIM_SECONDS:g} s",
        )
    return seconds


@dataclass(frozen=True)
class WalkOptions:
    """How to run one walk: ``feedback`` the walk's gyro feedback (``[walk.imu]``) on or off;
    ``compensate`` the authors' hip roll compensation; ``com_match`` place the torso so the
    model's COM lies over the analytic one (:func:`designer.walk.controller.match_com`);
    ``perturbation`` a randomised trial's changes (masses, friction, gains, push, gyro error,
    latency); ``servo_model`` ``"dc"`` or ``"ideal"``; ``timestep`` the physics step (s);
    ``record`` keep time series; ``kick`` ``(time s, foot)``: a front walk-kick
    (:meth:`designer.walk.WalkController.kick`) triggered at that time, with a ball put in front
    of the kick foot where the kick step will meet it (see :func:`place_kick_ball`);
    ``walk_kick`` that kick's steps (a walk-kick file's,
    :func:`designer.walk.kick_spec.front_walk_kick`; ``None``: the defaults)."""

    feedback: bool = True
    compensate: bool = True
    com_match: bool = False
    perturbation: Perturbation | None = None
    servo_model: ServoModel = "dc"
    timestep: float | None = None
    record: bool = False
    kick: tuple[float, Side] | None = None
    preview_kick: tuple[float, Kick] | None = None
    """``(time s, kick)``: a preview kick (a kick file of type ``preview``) triggered at that
    time, played by :class:`designer.preview.hybrid.HybridController` (the walk with the
    ZMP preview sub-controller), the ball put where its kick foot strikes."""
    walk_kick: FrontWalkKick | None = None
    ball_offset_m: tuple[float, float] = (0.0, 0.0)
    """With a kick: the ball moved by (forward, left) m in the kick foot's frame from where
    :func:`place_kick_ball` puts it (the check that a kick's figure holds near its ball)."""


@dataclass(frozen=True)
class WalkResult:
    """One walk. Lengths m, angles deg, times s (from the first command), speeds m/s.

    ``distance_m`` straight-line displacement of the torso site on the ground from time 0 to
    the end; ``displacement_m`` the same as (dx, dy) in the start frame (x forward, y left);
    ``heading_change_deg`` the torso's yaw change (unwrapped, + counter-clockwise);
    ``mean_speed_mps`` ``distance_m`` over the commanded time; ``mean_lateral_mps`` the
    displacement's y (left) over it; ``mean_yaw_rate_radps`` the heading change (rad, + counter-
    clockwise) over it; ``fell`` / ``fall_time_s``;
    ``zmp_margin_min_m`` least signed distance of the measured centre of pressure inside the
    bearing feet's support polygon (None when never measured); ``steps`` steps played;
    ``stopped`` the walk had stopped and the robot stood at the end; ``commanded_s`` the
    commands' total time; ``sim_time_s`` simulated time after settling.
    """

    robot: str
    distance_m: float
    displacement_m: tuple[float, float]
    heading_change_deg: float
    mean_speed_mps: float
    mean_lateral_mps: float
    mean_yaw_rate_radps: float
    fell: bool
    fall_time_s: float | None
    zmp_margin_min_m: float | None
    steps: int
    stopped: bool
    commanded_s: float
    sim_time_s: float
    feedback: bool
    servo_model: str
    commands: tuple[tuple[float, float, float, float], ...]
    perturbation: dict[str, object] | None = None
    ball_distance_m: float | None = None
    ball_direction_deg: float | None = None
    ball_contact_s: float | None = None

    def to_json(self) -> dict[str, object]:
        d = asdict(self)

        def num(x: object) -> object:
            if isinstance(x, float):
                return round(x, 6) if math.isfinite(x) else None
            if isinstance(x, (list, tuple)):
                return [num(v) for v in x]
            return x

        return {k: num(v) for k, v in d.items()}


@dataclass(frozen=True)
class WalkRun:
    result: WalkResult
    recording: Recording | None = field(default=None, repr=False)


def _yaw(xmat: FloatArray) -> float:
    return math.atan2(float(xmat[3]), float(xmat[0]))


def walk_trial_perturbation(robot: Robot, seed: int, index: int, duration_s: float) -> Perturbation:
    """Trial ``index`` of ``seed``: :func:`designer.sim.perturb.sample`'s masses, friction,
    gains, gyro bias and noise, latency and lateral push (at a uniform time within the
    commands' ``duration_s``); the ball is not used."""
    scene = scene_for(robot)
    rng = np.random.default_rng([seed, index])
    z = robot.spec.walk.t_zmp_s**2 * perturb.GRAVITY
    pert = perturb.sample(rng, robot, scene.model.nbody, scene.model.nu, (0.5, duration_s), z)
    return replace(pert, ball_offset_m=(0.0, 0.0), ball_bearing_deg=0.0)


def place_kick_ball(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    planned_torso: FloatArray,
    step: Step,
    offset: tuple[float, float] = (0.0, 0.0),
) -> FloatArray:
    """Put the ball at rest where the kick ``step``'s swing foot meets it: its ``via`` pose
    (walk frame) carried into the world by the robot's actual torso pose against the planned
    one (``planned_torso`` (6,) now), the ball's centre ``BALL_CONTACT_BEFORE_M`` short of
    touching the toe line, then moved by ``offset`` (forward, left; m, in that pose's frame).
    Returns the centre (3,), m."""
    ix = scene.index
    assert step.via is not None
    torso_xy = data.site_xpos[ix.torso_site, :2]
    yaw = _yaw(data.xmat[ix.torso_body])
    dyaw = yaw - float(planned_torso[5])
    c, s = math.cos(dyaw), math.sin(dyaw)
    rel = np.asarray(step.via[:2]) - np.asarray(planned_torso[:2])
    via_xy = torso_xy + np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
    via_yaw = step.via[2] + dyaw
    return _put_ball(scene, model, data, via_xy, via_yaw, step.swing, offset)


def place_preview_ball(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    walk: HybridController,
    offset: tuple[float, float] = (0.0, 0.0),
) -> FloatArray:
    """Put the ball at rest where the preview kick planned in ``walk`` meets it, as after
    perfect alignment: the ball's place relative to the support sole
    (:func:`designer.preview.kick_plan.ball_in_support`, the one ``play`` aligns to) carried into
    the world by the support sole's actual pose (call it once the kick has taken over: the
    support foot stands), then moved by ``offset`` (forward, left; m, along the kick's
    direction). Returns the centre (3,), m."""
    plan = walk.plan
    assert plan is not None
    standing = other(plan.kick.kick_foot)
    site = scene.index.sole_sites[standing]
    xy = data.site_xpos[site, :2]
    yaw = _yaw(data.site_xmat[site])
    bx, by, byaw = ball_in_support(plan.kick, scene.robot, scene.ball_radius)
    c, s = math.cos(yaw), math.sin(yaw)
    ball_xy = xy + np.array([c * bx - s * by, s * bx + c * by])
    centre = _rest_ball(scene, model, data, ball_xy, yaw + byaw, offset)
    return _clear_of_robot(scene, model, data, centre, yaw + byaw)


BALL_PLACE_CLEARANCE_M = 0.0005
"""A placed ball that would overlap the robot is moved this far clear of it."""


def _clear_of_robot(
    scene: Scene, model: mujoco.MjModel, data: mujoco.MjData, centre: FloatArray, yaw: float
) -> FloatArray:
    """The ball at ``centre`` moved forward along ``yaw`` (rad) until no robot geom overlaps it
    (:data:`BALL_PLACE_CLEARANCE_M` clear): where a ball the robot walked up to would lie. The
    preview kick's ball lies 1 cm inside the toe line of the kick foot's stance; a kick foot
    standing level with the support foot (walking in place, or the ball moved nearer) would
    overlap it, and MuJoCo would fire the ball out of the foot. Returns the centre (3,), m."""
    ix = scene.index
    a = ix.ball_qpos
    geoms = np.asarray(ix.robot_geoms).tolist()
    direction = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    reach = scene.ball_radius
    for _ in range(20):
        gap = min(mujoco.mj_geomDistance(model, data, ix.ball_geom, g, reach, None) for g in geoms)
        if gap >= BALL_PLACE_CLEARANCE_M:
            break
        centre = centre + (BALL_PLACE_CLEARANCE_M - gap + 1e-4) * direction
        data.qpos[a : a + 3] = centre
        mujoco.mj_forward(model, data)
    return np.asarray(centre)


def _put_ball(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    via_xy: FloatArray,
    via_yaw: float,
    side: Side,
    offset: tuple[float, float],
) -> FloatArray:
    """The ball at rest ``BALL_CONTACT_BEFORE_M`` short of touching the toe line of the
    ``side`` foot at planar pose (``via_xy``, ``via_yaw``), moved by ``offset``; its centre."""
    poly = scene.robot.foot_polygon(side)
    ahead = float(poly[:, 0].max()) + scene.ball_radius - BALL_CONTACT_BEFORE_M
    c, s = math.cos(via_yaw), math.sin(via_yaw)
    ball_xy = np.asarray(via_xy, dtype=float) + ahead * np.array([c, s])
    return _rest_ball(scene, model, data, ball_xy, via_yaw, offset)


def _rest_ball(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ball_xy: FloatArray,
    yaw: float,
    offset: tuple[float, float],
) -> FloatArray:
    """The ball at rest on the ground at ``ball_xy`` (m, world) moved by ``offset`` (forward,
    left; m, in the frame turned by ``yaw`` rad); its centre (3,), m."""
    c, s = math.cos(yaw), math.sin(yaw)
    centre = np.array(
        [
            ball_xy[0] + offset[0] * c - offset[1] * s,
            ball_xy[1] + offset[0] * s + offset[1] * c,
            scene.ball_radius,
        ]
    )
    put_ball(scene, model, data, centre[:2])
    return centre


def _controller(robot: Robot, opts: WalkOptions) -> WalkController | HybridController:
    """The walk, or with a preview kick the hybrid controller around it."""
    kind = HybridController if opts.preview_kick is not None else WalkController
    return kind(robot, compensate=opts.compensate, com_match=opts.com_match, feedback=opts.feedback)


def _kick_step(walk: WalkController | HybridController) -> Step | None:
    """The planned kick step with its strike pose ``via`` (``None`` until planned)."""
    if isinstance(walk, HybridController):
        return walk.strike_step()
    return next((s for s in walk.queue.pending if s.via is not None), None)


def walk_stance(
    robot: Robot, walk: WalkController | HybridController, com_match: bool = False
) -> tuple[FloatArray, FloatArray]:
    """The walk's first torso pose (6,) and joint angles (rad): where the robot settles."""
    poses = walk.poses()
    if com_match:
        poses = match_com(robot, poses)
    q0 = joint_targets(robot, poses, compensate=False)[0][0]
    return poses.torso[0], q0


@dataclass
class _WalkState:
    """One walk's running figures between ticks (times s from the first command)."""

    start_xy: FloatArray
    yaw0: float
    kick_at: float | None
    last_yaw: float = 0.0
    turned: float = 0.0
    fell_t: float | None = None
    zmp_min: float = math.inf
    stopped_at: float | None = None
    current: int = -1
    ball0: FloatArray | None = None
    kick_yaw: float = 0.0
    contact_t: float | None = None


def _trigger_kick(
    walk: WalkController | HybridController, opts: WalkOptions, st: _WalkState, loop: Loop, t: float
) -> None:
    """At the kick's time, the kick requested; a walk-kick's ball put where its step meets it
    once the step is planned."""
    if st.kick_at is not None and t >= st.kick_at - 1e-9:
        if opts.kick is not None:
            walk.kick(opts.kick[1], opts.walk_kick)
        elif opts.preview_kick is not None:
            assert isinstance(walk, HybridController)
            walk.preview_kick(opts.preview_kick[1])
        st.kick_at = None
    if opts.kick is not None and st.ball0 is None and st.kick_at is None:
        step = _kick_step(walk)
        if step is not None and walk.last_poses is not None:
            torso = walk.last_poses.torso[0]
            scene, model, data = loop.built.scene, loop.model, loop.data
            st.ball0 = place_kick_ball(scene, model, data, torso, step, opts.ball_offset_m)
            st.kick_yaw = _yaw(data.xmat[loop.index.torso_body])


def _follow_commands(
    walk: WalkController | HybridController,
    commands: Sequence[WalkCommand],
    ends: FloatArray,
    st: _WalkState,
    t: float,
) -> int:
    """The command in force at ``t`` given to the walk when it changes; its index."""
    k = int(np.searchsorted(ends, t + 1e-9, side="right"))
    if k != st.current:
        st.current = k
        if k < len(commands) and commands[k].moving:
            c = commands[k]
            walk.set_command(c.vx, c.vy, c.vyaw)
            walk.start()
        else:
            walk.stop()
    return k


def _walk_over(
    loop: Loop,
    walk: WalkController | HybridController,
    st: _WalkState,
    zmp: SupportMeter | None,
    stop: bool,
    now: float,
) -> bool:
    """The period ending at ``now`` judged: the turn, the fall, the centre of pressure's margin
    (``zmp`` given: sampled now), the rest after the last command (``stop``); True when the
    walk is over."""
    yaw = _yaw(loop.data.xmat[loop.index.torso_body])
    st.turned += (yaw - st.last_yaw + math.pi) % (2 * math.pi) - math.pi
    st.last_yaw = yaw
    if st.fell_t is None and loop.fallen():
        st.fell_t = now
        return True
    if zmp is not None:
        margin = zmp.measure(loop.model, loop.data)[1]
        if not math.isnan(margin):
            st.zmp_min = min(st.zmp_min, margin)
    if stop:
        if not walk.active and walk.current() is None:
            st.stopped_at = now if st.stopped_at is None else st.stopped_at
            if now - st.stopped_at >= REST_HOLD_S:
                return True
        else:
            st.stopped_at = None
    return False


def simulate_walk(
    robot: Robot, commands: Sequence[WalkCommand], options: WalkOptions | None = None
) -> WalkRun:
    """Walk ``robot`` through ``commands`` in MuJoCo; never raises for what the physics does.

    Raises :class:`designer.walk.walk_errors.WalkCommandError` for a command beyond the limits and
    :class:`designer.errors.WorkLimitError` beyond :data:`designer.limits.MAX_SIM_SECONDS`."""
    commands = check_commands(robot, commands)
    check_walk_work(commands, 1, "commands")
    opts = options or WalkOptions()
    pert = opts.perturbation
    built = servoed_model(scene_for(robot), robot, opts.servo_model, pert, opts.timestep)
    walk = _controller(robot, opts)
    walk.reset()
    settle(built, *walk_stance(robot, walk, opts.com_match))
    ctrl_dt = 1.0 / robot.control_rate  # not rounded to whole physics steps (as before)
    n_ticks = math.ceil(walk_duration(commands) / ctrl_dt - 1e-9)
    recorder = Recorder(built.model, robot, n_ticks + 1) if opts.record else None
    meter = SupportMeter(built.scene, built.weight_n)
    ix, data = built.scene.index, built.data
    yaw0 = _yaw(data.xmat[ix.torso_body])
    kick_at = next((k[0] for k in (opts.kick, opts.preview_kick) if k is not None), None)
    st = _WalkState(data.site_xpos[ix.torso_site, :2].copy(), yaw0, kick_at, last_yaw=yaw0)
    push = pert.push if pert is not None else None
    loop = Loop(built, pert, [push] if push is not None else [])
    tick = _walk_ticks(loop, walk, commands, st, opts, recorder, meter, n_ticks, ctrl_dt)
    loop.end()
    robot_geoms = np.asarray(ix.robot_geoms)
    if (
        opts.preview_kick is not None
        and st.ball0 is not None
        and clear_of_ball(built.model, data, ix.ball_geom, robot_geoms)
    ):
        # the walk is over and the ball may still roll: the rest of its roll in the field
        # model alone (nothing touches it any more), as simulate finishes a kick's ball
        ticks = tick + 1 + math.ceil(ROLL_LIMIT_S / ctrl_dt)
        roll_out(built.scene, data, pert, tick + 1, ticks, ctrl_dt, built.nsub, built.dt)
    result = _walk_result(robot, commands, opts, loop, walk, st, tick * ctrl_dt + ctrl_dt)
    recording = _recording(recorder, result) if recorder is not None else None
    return WalkRun(result=result, recording=recording)


def _walk_ticks(
    loop: Loop,
    walk: WalkController | HybridController,
    commands: Sequence[WalkCommand],
    st: _WalkState,
    opts: WalkOptions,
    recorder: Recorder | None,
    meter: SupportMeter,
    n_ticks: int,
    ctrl_dt: float,
) -> int:
    """The walk's control ticks until it is over; returns the last tick's index."""
    ends = np.cumsum([c.seconds for c in commands])
    zmp_every = max(1, round(ZMP_SAMPLE_S / ctrl_dt))
    fine_ball = opts.preview_kick is not None
    scene, model, data = loop.built.scene, loop.model, loop.data

    def before_physics(t: float, sensors: Sensors, target: FloatArray) -> None:
        if isinstance(walk, HybridController) and st.ball0 is None and walk.mode == "preview":
            # the kick has taken over: its support foot stands, the ball goes where it strikes
            st.ball0 = place_preview_ball(scene, model, data, walk, opts.ball_offset_m)
            st.kick_yaw = _yaw(data.xmat[loop.index.torso_body])
        # a preview kick's ball: physics steps finer in the control periods in which a robot
        # geom could meet it, as simulate and play do (the impact converges)
        loop.fine = fine_ball and st.ball0 is not None
        loop.watch_contact = st.ball0 is not None and st.contact_t is None
        if recorder is not None:
            recorder.add(t, data, sensors, target, meter.cop(model, data))

    tick = 0
    for tick in range(n_ticks):
        t = tick * ctrl_dt
        _trigger_kick(walk, opts, st, loop, t)
        k = _follow_commands(walk, commands, ends, st, t)
        period = loop.tick(walk, t, partial(before_physics, t))
        if period.contact_t is not None:
            st.contact_t = period.contact_t
        zmp = meter if tick % zmp_every == 0 else None
        if _walk_over(loop, walk, st, zmp, k >= len(commands), t + ctrl_dt):
            break
    return tick


def _walk_result(
    robot: Robot,
    commands: Sequence[WalkCommand],
    opts: WalkOptions,
    loop: Loop,
    walk: WalkController | HybridController,
    st: _WalkState,
    end_t: float,
) -> WalkResult:
    """The walk's figures once it has ended at ``end_t`` (s)."""
    data, ix, pert = loop.data, loop.index, opts.perturbation
    d = data.site_xpos[ix.torso_site, :2] - st.start_xy
    c0, s0 = math.cos(st.yaw0), math.sin(st.yaw0)
    local = (c0 * float(d[0]) + s0 * float(d[1]), -s0 * float(d[0]) + c0 * float(d[1]))
    distance = float(math.hypot(*d))
    commanded = float(sum(c.seconds for c in commands))
    ball_distance = ball_direction = None
    if st.ball0 is not None:
        travel = data.qpos[ix.ball_qpos : ix.ball_qpos + 2] - st.ball0[:2]
        ball_distance = float(math.hypot(*travel))
        heading = math.atan2(float(travel[1]), float(travel[0])) - st.kick_yaw
        ball_direction = math.degrees((heading + math.pi) % (2 * math.pi) - math.pi)
    return WalkResult(
        robot=robot.id,
        distance_m=distance,
        displacement_m=local,
        heading_change_deg=math.degrees(st.turned),
        mean_speed_mps=distance / commanded,
        mean_lateral_mps=local[1] / commanded,
        mean_yaw_rate_radps=st.turned / commanded,
        fell=st.fell_t is not None,
        fall_time_s=st.fell_t,
        zmp_margin_min_m=st.zmp_min if math.isfinite(st.zmp_min) else None,
        steps=len(walk.queue.played()),
        stopped=st.fell_t is None and st.stopped_at is not None,
        commanded_s=commanded,
        sim_time_s=end_t,
        feedback=bool(opts.feedback and robot.spec.walk.imu is not None),
        servo_model=loop.built.servo_model,
        commands=tuple((c.vx, c.vy, c.vyaw, c.seconds) for c in commands),
        perturbation=pert.to_json() if pert is not None else None,
        ball_distance_m=ball_distance,
        ball_direction_deg=ball_direction,
        ball_contact_s=st.contact_t,
    )


def _recording(recorder: Recorder, result: WalkResult) -> Recording:
    """The recorder's arrays (:mod:`designer.sim.record`'s names; ``zmp`` the measured centre of
    pressure) with the walk's ``result`` JSON, ``robot`` and ``commands`` (n, 4)."""
    return Recording(
        arrays=recorder.series(result)
        | {
            "commands": np.array(result.commands, dtype=float).reshape(-1, 4),
            "robot": np.array(result.robot),
        }
    )


def check_trials(trials: int) -> int:
    """``trials`` if a whole number from 1 up, else :class:`OptionError` naming ``trials``."""
    if not (isinstance(trials, int) and trials >= 1):
        raise OptionError("trials", f"trials {trials!r}: must be a whole number ≥ 1")
    return trials


@dataclass(frozen=True)
class WalkTrials:
    """Randomised trials of one command list: ``runs`` in trial order, and their summary."""

    runs: tuple[WalkResult, ...]

    @property
    def falls(self) -> int:
        return sum(r.fell for r in self.runs)

    def to_json(self) -> dict[str, object]:
        dist = np.array([r.distance_m for r in self.runs])
        head = np.array([r.heading_change_deg for r in self.runs])
        return {
            "trials": len(self.runs),
            "falls": self.falls,
            "distance_m": {
                "mean": round(float(dist.mean()), 6),
                "std": round(float(dist.std()), 6),
            },
            "heading_change_deg": {
                "mean": round(float(head.mean()), 6),
                "std": round(float(head.std()), 6),
            },
            "runs": [r.to_json() for r in self.runs],
        }


def walk_trials(
    robot: Robot,
    commands: Sequence[WalkCommand],
    trials: int,
    seed: int = 0,
    randomize: bool = True,
    options: WalkOptions | None = None,
) -> WalkTrials:
    """``trials`` walks through ``commands``; with ``randomize`` trial ``i`` draws its
    perturbation from ``numpy.random.default_rng([seed, i])`` (:func:`walk_trial_perturbation`),
    without it every trial is the nominal walk. Bounded by :data:`designer.limits.MAX_SIM_SECONDS`
    for all trials together (:class:`designer.errors.WorkLimitError` naming ``trials``)."""
    commands = check_commands(robot, commands)
    check_trials(trials)
    check_walk_work(commands, trials, "trials")
    opts = options or WalkOptions()
    duration = float(sum(c.seconds for c in commands))
    runs = []
    for i in range(trials):
        pert = walk_trial_perturbation(robot, seed, i, duration) if randomize else None
        runs.append(simulate_walk(robot, commands, replace(opts, perturbation=pert)).result)
    return WalkTrials(runs=tuple(runs))
