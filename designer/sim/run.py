"""One simulated kick: settle, play the kick at the control rate through the servos, watch the
ball until it stops, and measure (see :class:`designer.sim.result.SimResult`).

Time 0 is the kick command (the first controller tick after settling). Physics steps at
``TIMESTEP_S`` (``SimOptions.timestep``), ``IMPACT_SUBSTEPS`` times finer in the control periods
in which the robot could meet the ball (the impact converges: designer/sim/README.md); the
controller runs every ``1 / control_rate`` s and sees only :class:`designer.sim.sensors.Sensors`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import mujoco
import numpy as np

from ..cache import RobotCache, readonly
from ..controllers.stationary import Plan, StationaryKickController, prepare
from ..frames import FloatArray
from ..kick.io import Kick
from ..kick.playable import check_playable
from ..limits import check_simulation
from ..motion.strike import strike_axis
from ..robot.platform import Robot
from ..robot.playing_field import Ball, Surface
from ..robot.servo_line import ServoModel
from .contact_log import ContactLog
from .loop import (
    BALL_STOP_HOLD_S,
    BALL_STOP_SPEED_MPS,
    IMPACT_SUBSTEPS,
    ROLL_LIMIT_S,
    Loop,
    Period,
    ServoedModel,
    clear_of_ball,
    roll_out,
    servoed_model,
    settle,
)
from .perturb import Perturbation, Push
from .record import NO_ZMP, Recorder, Recording
from .result import SimResult
from .sensors import Sensors
from .support import ZMP_SAMPLE_S, FootContacts, SupportMeter, single_support_spans
from .world import Scene, SceneIndex, place_ball, scene_for

SETTLE_ANG_VEL = 0.1  # rad/s
SETTLE_LIN_VEL = 0.02  # m/s
MIN_TRAVEL_FOR_HEADING_M = 0.01
STATE = mujoco.mjtState.mjSTATE_INTEGRATION
# Settled stance states of unperturbed runs (read-only), per robot, servo model and stance:
# re-simulating an edited kick (same stance) skips the 0.6 s settle. Perturbed trials change
# the model and always settle.
SETTLED_PER_ROBOT = 4
_SETTLED: RobotCache[FloatArray] = RobotCache("settled stances", SETTLED_PER_ROBOT, 8)
HANDOVER_HOLD_S = 0.1  # the robot at rest this long before the ball's roll is left to the field


def forget_settled_stances() -> None:
    """Drop the saved settled stances: the next run of every stance settles again."""
    _SETTLED.clear()


@dataclass(frozen=True)
class SimOptions:
    """How to run one kick.

    ``ball_offset`` (dx forward, dy left; m) from where the ball touches the kick foot's edge
    facing the strike (the toe line for a front kick); ``stabilize`` the IMU
    feedback on or off; ``perturbation`` a trial's randomisation; ``push`` an extra push;
    ``time_limit_s`` (default: kick duration + ``ROLL_LIMIT_S``); ``record`` keep time series;
    ``roll_out`` finish the ball's roll in the field model alone once the robot is at rest, no
    push is to come and the ball rolls away clear of it (the same physics, several times faster
    to step); ``servo_model`` ``"dc"`` (default: the servo's DC motor at the supply voltage,
    torque falling linearly with speed to none at the no-load speed) or ``"ideal"`` (full
    torque up to the speed limit, the model before issue 9; :mod:`designer.robot.servo_line`);
    ``timestep`` the physics step, s
    (default ``TIMESTEP_S``; from ``MIN_TIMESTEP_S`` to the control period, else
    :class:`designer.errors.OptionError`); ``impact_substeps`` physics steps per ``timestep``
    in every control period in which a robot geom could meet the ball (1: no finer steps);
    ``ball`` and ``surface`` the records played on (None: the robot's own;
    :meth:`designer.robot.platform.Robot.on_field`).
    """

    ball_offset: tuple[float, float] = (0.0, 0.0)
    stabilize: bool = True
    perturbation: Perturbation | None = None
    push: Push | None = None
    time_limit_s: float | None = None
    record: bool = False
    roll_out: bool = True
    servo_model: ServoModel = "dc"
    timestep: float | None = None
    impact_substeps: int = IMPACT_SUBSTEPS
    ball: Ball | None = None
    surface: Surface | None = None


@dataclass(frozen=True)
class Run:
    result: SimResult
    recording: Recording | None = field(default=None, repr=False)


def body_name(model: mujoco.MjModel, geom: int) -> str | None:
    """The name of the body of ``geom``."""
    return mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.geom_bodyid[geom]))


def _at_rest(qvel: FloatArray) -> bool:
    """The robot's floating base moves slower than the settle thresholds."""
    v, w = qvel[0:3], qvel[3:6]
    return math.sqrt(float(w @ w)) < SETTLE_ANG_VEL and math.sqrt(float(v @ v)) < SETTLE_LIN_VEL


def _rolling_away(data: mujoco.MjData, ix: SceneIndex) -> bool:
    """The ball moves away from the torso, in the ground plane."""
    a, d = ix.ball_qpos, ix.ball_dof
    away = data.qpos[a : a + 2] - data.xpos[ix.torso_body, :2]
    return float(away @ data.qvel[d : d + 2]) > 0.0


def ball_offset_turned(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    side: str,
    axis: tuple[float, float],
    offset: FloatArray,
    pert: Perturbation,
) -> FloatArray:
    """The ball offset (dx, dy; m) that puts the ball at ``offset`` from touching the ``side``
    foot's striking edge, turned by ``pert.ball_bearing_deg`` about the torso's vertical axis,
    and then moved out along ``axis`` until it no longer lies inside the foot (a robot that
    walks too close nudges the ball ahead of its toe)."""
    c0 = place_ball(scene, model, data, side, (0.0, 0.0), axis)[:2]
    pivot = data.xpos[scene.index.torso_body, :2]
    a = math.radians(pert.ball_bearing_deg)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    turned = pivot + R @ (c0 + offset - pivot) - c0
    u = np.asarray(axis, dtype=float)
    return turned - min(float(turned @ u), 0.0) * u


def _start_settled(
    built: ServoedModel, robot: Robot, plan: Plan, pert: Perturbation | None
) -> None:
    """The robot of ``built`` settled at the kick's first sample, the ball parked: from the
    saved settled state of this stance (an unperturbed run; settled now the first time), so
    every run starts from identical numbers."""
    model, data, traj = built.model, built.data, plan.trajectory
    built.servo.reset(traj.q[0])

    def settled_state() -> FloatArray:
        settle(built, traj.torso[0], traj.q[0])
        state = np.empty(mujoco.mj_stateSize(model, STATE))
        mujoco.mj_getState(model, data, state, STATE)
        return readonly(state)

    if pert is not None:
        state = settled_state()
    else:
        stance = (built.servo_model, built.dt, traj.q[0].tobytes(), traj.torso[0].tobytes())
        state = _SETTLED.get(robot, settled_state, stance)
    mujoco.mj_resetData(model, data)
    mujoco.mj_setState(model, data, state, STATE)
    mujoco.mj_forward(model, data)


def _place_kick_ball(built: ServoedModel, kick: Kick, opts: SimOptions) -> FloatArray:
    """The ball at rest at ``opts.ball_offset`` from the kick foot's striking edge (a trial's
    offset and bearing added, :func:`ball_offset_turned`); its centre (3,), m."""
    scene, model, data, pert = built.scene, built.model, built.data, opts.perturbation
    offset = np.asarray(opts.ball_offset, dtype=float)
    axis = strike_axis(kick)
    if pert is not None:
        offset = ball_offset_turned(
            scene, model, data, kick.kick_foot, axis, offset + pert.ball_offset_m, pert
        )
    return place_ball(
        scene, model, data, kick.kick_foot, (float(offset[0]), float(offset[1])), axis
    )


class _KickWatch:
    """What one kick's run measures at the end of every control period (see
    :class:`designer.sim.result.SimResult`); times s from the kick command."""

    def __init__(self, kick: Kick, meter: SupportMeter, duration: float, ctrl_dt: float) -> None:
        self.meter, self.duration = meter, duration
        self.contact_t: float | None = None
        self.fell_t: float | None = None
        self.settled_t: float | None = None
        self.stopped_since: float | None = None
        self.zmp_min = math.inf
        self.spans = list(single_support_spans(kick))  # still to come, judged at each tick's end
        self.cop_min, self.tilt_max = math.inf, -math.inf
        self.zmp_every = max(1, round(ZMP_SAMPLE_S / ctrl_dt))

    def contact(self, period: Period) -> None:
        """The first robot–ball contact, in ``period``: its time."""
        self.contact_t = period.contact_t

    def measure(self, loop: Loop, tick: int, now: float, done: bool) -> bool:
        """The period ending at ``now`` judged (``done``: the controller has sent its last
        sample); True when the robot is at rest and standing."""
        model, data, ix = loop.model, loop.data, loop.index
        ball_vel = data.qvel[ix.ball_dof : ix.ball_dof + 2]
        speed = math.hypot(float(ball_vel[0]), float(ball_vel[1]))
        if self.fell_t is None and loop.fallen():
            self.fell_t = now
        feet = None
        if self.fell_t is None and self.spans:
            feet = self._support(model, data, now)
        if self.fell_t is None and now <= self.duration and tick % self.zmp_every == 0:
            margin = self.meter.measure(model, data, feet)[1]
            if not math.isnan(margin):
                self.zmp_min = min(self.zmp_min, margin)
        at_rest = done and self.fell_t is None and _at_rest(data.qvel)
        if at_rest and self.settled_t is None:
            self.settled_t = now
        if speed < BALL_STOP_SPEED_MPS:
            self.stopped_since = now if self.stopped_since is None else self.stopped_since
        else:
            self.stopped_since = None
        return at_rest

    def _support(
        self, model: mujoco.MjModel, data: mujoco.MjData, now: float
    ) -> FootContacts | None:
        """The support foot's CoP margin and tilt, within a single-support span; the feet's
        contacts it read (None outside a span)."""
        spans = self.spans
        while spans and now > spans[0][1] + 1e-9:
            spans.pop(0)
        if not (spans and now >= spans[0][0] - 1e-9):
            return None
        feet = self.meter.foot_contacts(model, data)
        margin, tilt = self.meter.single_support(model, data, spans[0][2], feet)
        if not math.isnan(margin):
            self.cop_min, self.tilt_max = min(self.cop_min, margin), max(self.tilt_max, tilt)
        return feet

    def over(self, now: float, done: bool) -> bool:
        """The kick is over: played, the ball stopped, the robot at rest or fallen."""
        stopped = self.stopped_since is not None and now - self.stopped_since >= BALL_STOP_HOLD_S
        return done and stopped and (self.settled_t is not None or self.fell_t is not None)


def _hand_over(loop: Loop, watch: _KickWatch, now: float, roll_out_on: bool) -> bool:
    """The robot, at rest now, has stood still ``HANDOVER_HOLD_S``, no push is to come and the
    ball rolls away clear of it: nothing can touch the ball any more, so the rest of its roll
    may run in the field model alone (the same contact parameters; the motions no longer
    interact)."""
    ix = loop.index
    return (
        roll_out_on
        and watch.settled_t is not None
        and now - watch.settled_t >= HANDOVER_HOLD_S
        and all(p.time_s + p.duration_s <= now for p in loop.pushes)
        and _rolling_away(loop.data, ix)
        and clear_of_ball(loop.model, loop.data, ix.ball_geom, np.asarray(ix.robot_geoms))
    )


def simulate(
    kick: Kick, robot: Robot, options: SimOptions | None = None, plan: Plan | None = None
) -> Run:
    """Simulate ``kick`` on ``robot``; never raises for what the physics does (falls, misses).

    ``plan`` is ``kick``'s prepared plan when the caller has one (its entry point checked that
    the kick plays and generated its trajectory once: :func:`prepare` with that trajectory);
    without one the kick is checked and prepared here.

    Raises :class:`designer.errors.WorkLimitError` beyond :data:`designer.limits.MAX_SIM_SECONDS`
    and :class:`designer.errors.NotPlayableError` for a kick type without a controller yet.
    """
    if plan is None:
        check_playable(kick)
    check_simulation(kick.duration, 1, field="duration")
    plan = plan or prepare(robot, kick)
    opts = options or SimOptions()
    robot = robot.on_field(opts.ball, opts.surface)
    pert = opts.perturbation
    built = servoed_model(scene_for(robot), robot, opts.servo_model, pert, opts.timestep)
    _start_settled(built, robot, plan, pert)
    ball0 = _place_kick_ball(built, kick, opts)
    controller = StationaryKickController(robot, stabilize=opts.stabilize)
    controller.reset(plan)
    pushes = [p for p in (opts.push, pert.push if pert else None) if p is not None]
    duration = float(plan.trajectory.t[-1])
    limit = opts.time_limit_s if opts.time_limit_s is not None else duration + ROLL_LIMIT_S
    ctrl_dt = built.nsub * built.dt  # a whole number of physics steps per control period
    n_ticks = math.ceil(limit / ctrl_dt)
    recorder = Recorder(built.model, robot, n_ticks + 1) if opts.record else None
    ix = built.scene.index
    mass = float(built.model.body_mass[ix.ball_body])
    contacts = ContactLog(ix.ball_geom, ix.ball_dof, mass)
    loop = Loop(
        built, pert, pushes, opts.impact_substeps, bulk=True, demand=True, contacts=contacts
    )
    watch = _KickWatch(kick, SupportMeter(built.scene, built.weight_n), duration, ctrl_dt)
    end_t = _kick_ticks(loop, controller, watch, recorder, n_ticks, ctrl_dt, opts)
    contacts.finish(built.data, end_t)
    loop.end()
    result = _result(kick, robot, plan, opts, loop, watch, ball0, end_t)
    recording = recorder.finish(result, kick) if recorder is not None else None
    return Run(result=result, recording=recording)


def _kick_ticks(
    loop: Loop,
    controller: StationaryKickController,
    watch: _KickWatch,
    recorder: Recorder | None,
    n_ticks: int,
    ctrl_dt: float,
    opts: SimOptions,
) -> float:
    """The kick's control ticks until it is over or handed to the field (:func:`roll_out`);
    returns the simulated time at the end, s."""
    data, meter, duration = loop.data, watch.meter, watch.duration

    def record(t: float, sensors: Sensors, target: FloatArray) -> None:
        assert recorder is not None
        cop = meter.cop(loop.model, data) if t <= duration else np.full(2, math.nan)
        recorder.add(t, data, sensors, target, cop)

    t = 0.0
    log = loop.contacts
    for tick in range(n_ticks):
        t = tick * ctrl_dt
        # every contact while the kick plays (and until the last one ends) is logged
        loop.watch_contact = t <= duration or (log is not None and log.touching)
        period = loop.tick(controller, t, partial(record, t) if recorder is not None else None)
        if period.contact_t is not None and watch.contact_t is None:
            watch.contact(period)
        now = t + ctrl_dt
        at_rest = watch.measure(loop, tick, now, controller.done)
        if watch.over(now, controller.done):
            break
        if at_rest and _hand_over(loop, watch, now, opts.roll_out):
            rec = (
                partial(
                    recorder.add, data=data, sensors=period.sensors, ctrl=period.target, zmp=NO_ZMP
                )
                if recorder is not None
                else None
            )
            b = loop.built
            t, watch.stopped_since = roll_out(
                b.scene,
                data,
                opts.perturbation,
                tick + 1,
                n_ticks,
                ctrl_dt,
                b.nsub,
                b.dt,
                rec,
                opts.impact_substeps,
            )
            break
    return t + ctrl_dt


def _result(
    kick: Kick,
    robot: Robot,
    plan: Plan,
    opts: SimOptions,
    loop: Loop,
    watch: _KickWatch,
    ball0: FloatArray,
    end_t: float,
) -> SimResult:
    """The run's figures (:class:`designer.sim.result.SimResult`) once it has ended."""
    model, data, ix, pert = loop.model, loop.data, loop.index, opts.perturbation
    ball1 = data.qpos[ix.ball_qpos : ix.ball_qpos + 3].copy()
    travel = ball1[:2] - ball0[:2]
    distance = float(np.hypot(*travel))
    heading = (
        math.degrees(math.atan2(travel[1], travel[0]))
        if distance >= MIN_TRAVEL_FOR_HEADING_M
        else None
    )
    assert loop.demand is not None
    max_ratio = loop.demand.ratio
    worst = int(np.argmax(max_ratio))
    worst_joint = mujoco.mj_id2name(
        model, mujoco.mjtObj.mjOBJ_JOINT, int(model.actuator_trnid[worst, 0])
    )
    saturated_s = loop.demand.saturated_s
    warnings = _warnings(robot, plan, loop, watch, worst, worst_joint)
    fell_t, cop_min, tilt_max, zmp_min = watch.fell_t, watch.cop_min, watch.tilt_max, watch.zmp_min
    assert loop.contacts is not None
    return SimResult(
        distance_m=distance,
        direction_deg=heading,
        **_strike_figures(model, loop.contacts),
        total_time_s=watch.settled_t if fell_t is None else None,
        fell=fell_t is not None,
        max_torque_ratio=float(max_ratio[worst]),
        zmp_margin_min_m=zmp_min if math.isfinite(zmp_min) else None,
        cop_margin_min_m=cop_min if math.isfinite(cop_min) else None,
        support_tilt_max_deg=tilt_max if math.isfinite(tilt_max) else None,
        kick=kick.name,
        robot=robot.id,
        stabilized=opts.stabilize,
        servo_model=loop.built.servo_model,
        first_touch_s=watch.contact_t,
        ball_stopped=watch.stopped_since is not None,
        max_torque_joint=worst_joint,
        saturated_time_s=saturated_s,
        torque_warning=bool(max_ratio[worst] > 1.0),
        fall_time_s=fell_t,
        sim_time_s=end_t,
        ball_start_m=(float(ball0[0]), float(ball0[1])),
        ball_end_m=(float(ball1[0]), float(ball1[1])),
        warnings=warnings,
        perturbation=pert.to_json() if pert is not None else None,
    )


def _strike_figures(model: mujoco.MjModel, contacts: ContactLog) -> dict[str, Any]:
    """The strike's fields of :class:`SimResult` (:meth:`ContactLog.strike`; a ball never
    touched: speed 0, the rest None)."""
    strike = contacts.strike()
    if strike is None:
        return {"ball_speed_mps": 0.0, "start_time_s": None, "touches": 0}
    return {
        "ball_speed_mps": strike.ball_speed_mps,
        "start_time_s": strike.time_s,
        "launch_speed_mps": strike.launch_speed_mps,
        "launch_angle_deg": strike.launch_angle_deg,
        "spin_rps": strike.spin_rps,
        "foot_speed_mps": strike.foot_speed_mps,
        "strike_impulse_ns": strike.impulse_ns,
        "touches": len(contacts.episodes),
        "contact_body": body_name(model, strike.geom),
    }


def _warnings(
    robot: Robot, plan: Plan, loop: Loop, watch: _KickWatch, worst: int, worst_joint: str | None
) -> tuple[str, ...]:
    """What the run's figures should be read with: unreachable samples, a saturated servo, a
    ball never touched."""
    assert loop.demand is not None
    ratio = loop.demand.ratio[worst]
    reachable = plan.trajectory.reachable
    warnings = []
    if not bool(np.all(reachable)):
        bad = int(np.count_nonzero(~reachable))
        warnings.append(f"{bad} trajectory samples are out of the legs' reach")
    if ratio > 1.0:
        warnings.append(
            f"servo {worst_joint} was asked for {ratio:.2f} x its stall torque"
            f" ({robot.spec.servo.name}, {loop.built.params.torque_limit[worst]:.3g} N·m at the"
            f" joint): it saturated for {loop.demand.saturated_s:.2f} s in all"
        )
    if watch.contact_t is None:
        warnings.append("the robot never touched the ball")
    return tuple(warnings)
