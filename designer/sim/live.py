"""A walk stepped in real time: the robot of :mod:`designer.sim.walk_run` driven live.

:class:`LiveWalk` holds one MuJoCo data and one :class:`~designer.walk.WalkController` and
advances them by as much simulated time as it is asked for (:meth:`LiveWalk.step`), so a caller
that steps by the wall-clock time since its last call runs the robot at real time. The scene,
servos and sensors are :mod:`designer.sim.walk_run`'s (:func:`designer.sim.world.scene_for`,
the DC servo model, :func:`designer.sim.sensors.read_sensors`); the commands, the ball and the
front walk-kick can change at any tick.

Frames: the world frame is the walk's stance frame at :meth:`LiveWalk.reset` (origin on the
ground between the feet, x forward, y left, z up); lengths m, angles rad, times s since reset.

A kick (:meth:`LiveWalk.kick`) plays a walk-kick file of the robot's library (type
``walk_kick``, format 2: its step sequence and alignment tolerances) at the ball where it lies,
as ``kick-designer play`` does (:mod:`designer.sim.play`): the ball's position relative to the
robot (the simulator's: perfect perception, carried into the walk's frame through the torso's
actual against planned pose) feeds :class:`designer.walk.align.Aligner`, which commands the walk
toward the alignment (correcting steps) and starts the kick inside the walk, at a step boundary,
once the support step's target lies within the file's tolerances. The kick is aimed along the
line from the robot to the ball at the request (it kicks the ball on, away from the robot). A
request the robot cannot align within ``ALIGN_LIMIT_S`` is given up; a new velocity command
cancels one not yet started (the same command again does not). After the kick the walk goes on
at the last command. The kick's result (:class:`KickOutcome`) is the ball's travel from the
kick's start until it has come to rest, with the alignment and start times as ``play`` measures
them.
:meth:`LiveWalk.kick_in_place` keeps the earlier behaviour (the ball put where the kick step
meets it, :func:`designer.sim.walk_run.place_kick_ball`, as ``walk --kick`` does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from ..errors import KickDesignerError
from ..frames import FloatArray
from ..kickfile import Kick
from ..platform import Robot
from ..walk import WalkController
from ..walk.align import Aligner, Tolerance
from ..walk.controller import joint_targets
from ..walk.errors import WalkCommandError
from ..walk.se2 import pose_global, pose_relative
from ..walk.step import Side
from ..walkkick import front_walk_kick
from .run import FALL_TILT_DEG, check_timestep
from .sensors import read_sensors
from .servo import ServoBank, ServoModel, ServoParams, apply_servo_params, check_servo_model
from .support import SupportMeter
from .walk_run import place_kick_ball
from .world import SETTLE_S, TIMESTEP_S, park_ball, place_robot, scene_for

MAX_STEP_S = 0.25
"""At most this much simulated time per :meth:`LiveWalk.step` call: a caller that fell behind
(a busy machine) skips time instead of trying to catch up."""
BALL_REST_SPEED_MPS = 0.02
"""The kicked ball counts as at rest below this speed (after ``BALL_REST_HOLD_S``)."""
BALL_REST_HOLD_S = 0.3
KICK_TIMEOUT_S = 15.0
"""A kick whose ball never moved or never stops is given up (and reported) after this time."""
ALIGN_LIMIT_S = 10.0
"""A kick request not aligned within this much simulated time is given up (``play``'s limit)."""
MAX_BALL_DISTANCE_M = 3.0
"""A kick request needs the ball within this distance of the robot (``play``'s longest
approach)."""


class LiveKickError(KickDesignerError):
    """A kick request the live walk refuses (the file, the ball or the robot's state)."""


def has_walk(robot: Robot) -> bool:
    """True when ``robot``'s ``[walk]`` has the velocity limits the walk needs."""
    w = robot.spec.walk
    names = ("step_limit_x_m", "step_limit_y_m", "step_limit_yaw_deg")
    deltas = ("step_delta_x_m", "step_delta_y_m", "step_delta_yaw_deg")
    return all(getattr(w, n) is not None for n in names + deltas)


@dataclass(frozen=True)
class KickOutcome:
    """One live walk-kick: ``foot``; ``start`` the ball's centre (3,) m when the kick started
    (aligned) or where the kick step met it; ``end`` where it came to rest (3,) m;
    ``distance_m`` its straight-line travel; ``direction_deg`` its heading against the intended
    one (+ left); ``done`` the ball has come to rest (else still rolling, or given up:
    ``timed_out``). An aligned kick (:meth:`LiveWalk.kick`) also has ``kick`` the file's name,
    ``align_time_s`` request → aligned (the kick starts), ``start_time_s`` aligned → the foot
    meets the ball (None if it never did), and ``failed`` why nothing was kicked ("" when it
    was: not aligned in time, cancelled by a command, the robot fell)."""

    foot: Side
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    distance_m: float
    direction_deg: float
    done: bool
    timed_out: bool = False
    kick: str = ""
    align_time_s: float | None = None
    start_time_s: float | None = None
    failed: str = ""


@dataclass
class _Request:
    """An aligned kick in progress (mutable: the live walk's own state)."""

    kick: Kick
    aligner: Aligner
    direction: float
    asked_t: float
    align_t: float | None = None
    contact_t: float | None = None


@dataclass(frozen=True)
class LiveState:
    """What to draw now (world frame; m, rad, s).

    ``t`` simulated time since reset; ``qpos`` the full MuJoCo qpos (read-only); ``torso``
    (x, y, yaw) of the torso site; ``com`` the robot's centre of mass (3,); ``zmp`` the measured
    centre of pressure (2,) (NaN when no foot bears weight); ``support`` the support polygon of
    the feet on the ground (k, 2) (empty when none); ``ball`` the ball's centre (3,);
    ``command`` (vx m/s, vy m/s, vyaw rad/s); ``walking``; ``kicking``; ``fell``; ``kick`` the
    last kick's outcome (None before any); ``aligning`` the name of the walk-kick file being
    aligned to the ball ("" when none), ``align_error`` its latest alignment error (m, m, rad;
    None when none)."""

    t: float
    qpos: FloatArray
    torso: tuple[float, float, float]
    com: FloatArray
    zmp: FloatArray
    support: FloatArray
    ball: FloatArray
    command: tuple[float, float, float]
    walking: bool
    kicking: bool
    fell: bool
    kick: KickOutcome | None
    aligning: str = ""
    align_error: tuple[float, float, float] | None = None


def _ro(a: np.ndarray) -> FloatArray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


def _yaw(xmat: FloatArray) -> float:
    return math.atan2(float(xmat[3]), float(xmat[0]))


class LiveWalk:
    """The robot walking in MuJoCo, stepped by the caller (not thread-safe: one caller, or a
    lock around every call)."""

    def __init__(self, robot: Robot, servo_model: ServoModel = "dc") -> None:
        if not has_walk(robot):
            raise WalkCommandError(f"{robot.id}: has no walk (its [walk] has no velocity limits)")
        self.robot = robot
        self.scene = scene_for(robot)
        self.model = self.scene.new_model()
        self.params = ServoParams.from_platform(
            robot, self.model.nu, check_servo_model(servo_model)
        )
        apply_servo_params(self.model, self.params)
        self.ctrl_dt = 1.0 / robot.control_rate
        self.dt = check_timestep(TIMESTEP_S, self.ctrl_dt)
        self.nsub = max(1, round(self.ctrl_dt / self.dt))
        self.model.opt.timestep = self.dt
        self.limits = robot.spec.walk.velocity_limits
        ix = self.scene.index
        bodies = np.arange(1, self.model.nbody)
        bodies = bodies[bodies != ix.ball_body]
        self.meter = SupportMeter(self.scene, float(self.model.body_mass[bodies].sum()) * 9.81)
        self._touch = np.zeros((self.model.ngeom, self.model.ngeom), dtype=bool)
        self._touch[ix.ball_geom, ix.robot_geoms] = True
        self._touch[ix.robot_geoms, ix.ball_geom] = True
        self.reset()

    # ------------------------------------------------------------------ control

    def reset(self) -> None:
        """The robot standing at the walk's stance (settled), the ball parked behind it, the
        command zero, time 0."""
        self.data = mujoco.MjData(self.model)
        self.walk = WalkController(self.robot)
        self.walk.reset()
        poses = self.walk.poses()
        q0 = joint_targets(self.robot, poses, compensate=False)[0][0]
        self.servo = ServoBank(self.params, self.scene.index.act_of_joint, self.dt)
        self.servo.reset(q0)
        place_robot(self.scene, self.model, self.data, poses.torso[0], q0)
        park_ball(self.scene, self.data)
        self.data.ctrl[:] = self.servo.goal
        mujoco.mj_step(self.model, self.data, nstep=max(1, round(SETTLE_S / self.dt)))
        self.t = 0.0
        self.command = (0.0, 0.0, 0.0)
        self.fell = False
        self.kick_outcome: KickOutcome | None = None
        self._kick_foot: Side | None = None
        self._kick_ball: FloatArray | None = None
        self._kick_yaw = 0.0
        self._kick_t = 0.0
        self._rest_since: float | None = None
        self._moved = False
        self._request: _Request | None = None
        self._kicked: _Request | None = None
        """The aligned kick whose ball is being watched (its request, until the ball rests)."""
        self._align_error: tuple[float, float, float] | None = None

    def set_command(self, vx: float, vy: float, vyaw: float) -> None:
        """Walk at (vx m/s forward, vy m/s left, vyaw rad/s); all zero stops the walk.
        :class:`WalkCommandError` names a value that is not finite or beyond the [walk] limits."""
        lo, hi = self.limits
        units = ("m/s", "m/s", "rad/s")
        values = (float(vx), float(vy), float(vyaw))
        for k, (name, v) in enumerate(zip(("vx", "vy", "vyaw"), values, strict=True)):
            if not math.isfinite(v) or not lo[k] - 1e-9 <= v <= hi[k] + 1e-9:
                raise WalkCommandError(
                    f"{name} {v:g} {units[k]}: must lie within [{lo[k]:.4g}, {hi[k]:.4g}]"
                    f" {units[k]} ({self.robot.id}'s [walk] limits)"
                )
        changed = values != self.command
        self.command = values
        if changed and self._request is not None and self._request.align_t is None:
            self._end_request("cancelled by a new command")
            self._resume_command()
        elif self._request is None:  # while a kick is aligned or played, the kick walks
            self._resume_command()

    def _resume_command(self) -> None:
        """Walk at the last command (stopped when it is zero)."""
        values = self.command
        if any(values):
            self.walk.set_command(*values)
            self.walk.start()
        else:
            self.walk.stop()

    def place_ball(self, xy: tuple[float, float]) -> FloatArray:
        """Put the ball at rest on the ground at ``xy`` (m, world frame); returns its centre."""
        x, y = (float(v) for v in xy)
        if not (math.isfinite(x) and math.isfinite(y)):
            raise WalkCommandError(f"ball position ({x:g}, {y:g}): must be finite")
        ix = self.scene.index
        a, d = ix.ball_qpos, ix.ball_dof
        r = self.scene.ball_radius
        self.data.qpos[a : a + 7] = (x, y, r, 1.0, 0.0, 0.0, 0.0)
        self.data.qvel[d : d + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)
        return _ro(self.data.qpos[a : a + 3])

    def kick(self, kick: Kick) -> None:
        """Kick the ball where it lies with the walk-kick file ``kick`` (type ``walk_kick``,
        format 2, for this robot): walk to it, align within the file's tolerances, kick (see the
        module's docstring). :class:`LiveKickError` for another file, a fallen robot, a kick
        already under way or a ball farther than ``MAX_BALL_DISTANCE_M``."""
        if not kick.is_walk_kick or kick.walk is None:
            raise LiveKickError(
                f"{kick.name}: type {kick.type!r}: the live walk kicks with walk-kick files "
                "(type 'walk_kick', format kick-designer.kick/2)"
            )
        if kick.robot != self.robot.id:
            raise LiveKickError(f"{kick.name} is a {kick.robot} kick, not {self.robot.id}'s")
        if self.fell:
            raise LiveKickError("the robot has fallen: Reset first")
        if self._request is not None or self._kick_ball is not None or self.walk.kicking:
            raise LiveKickError("a kick is under way: wait for its result")
        ix = self.scene.index
        torso = self.data.site_xpos[ix.torso_site, :2]
        ball = self.data.qpos[ix.ball_qpos : ix.ball_qpos + 2]
        gap = float(math.hypot(*(ball - torso)))
        if gap > MAX_BALL_DISTANCE_M:
            raise LiveKickError(
                f"the ball lies {gap:.1f} m from the robot: place it within "
                f"{MAX_BALL_DISTANCE_M:g} m (click the ground)"
            )
        spec = kick.walk
        tol = Tolerance(spec.alignment.x, spec.alignment.y, spec.alignment.yaw)
        toe = float(self.robot.foot_polygon(kick.kick_foot)[:, 0].max())
        steps = front_walk_kick(spec)
        aligner = Aligner(self.walk, kick.kick_foot, steps, toe, self.scene.ball_radius, tol)
        # a front kick along the line from the robot to the ball, a side kick across it
        line = math.atan2(float(ball[1] - torso[1]), float(ball[0] - torso[0]))
        direction = line + steps.ball_angle(kick.kick_foot)
        self._request = _Request(kick, aligner, direction, self.t)
        self.kick_outcome = None
        self.walk.start()

    def kick_in_place(self, foot: Side) -> None:
        """The controller's front walk-kick with ``foot`` at once, unaligned (starts the walk
        when standing); the ball is put where the kick step meets it (see the module's
        docstring)."""
        self.walk.kick(foot)
        self._kick_foot = foot
        self._kick_ball = None
        self._kicked = None
        self.kick_outcome = None

    # ------------------------------------------------------------------ stepping

    def step(self, seconds: float) -> int:
        """Advance by ``seconds`` of simulated time (whole control ticks, at most
        ``MAX_STEP_S``); returns the ticks run. A fallen robot is not stepped further."""
        ticks = int(min(max(seconds, 0.0), MAX_STEP_S) / self.ctrl_dt + 1e-9)
        for _ in range(ticks):
            if self.fell:
                break
            self._tick()
        return ticks

    def _align(self) -> None:
        """One alignment check of the kick request (before the walk's tick, as ``play``)."""
        r = self._request
        assert r is not None
        ix = self.scene.index
        data = self.data
        if r.align_t is not None:
            if not self.walk.kicking:  # the kick's last step played: walk on at the command
                self._request = None
                self._resume_command()
            return
        if self.t - r.asked_t > ALIGN_LIMIT_S:
            self._end_request(f"not aligned within {ALIGN_LIMIT_S:g} s")
            self._resume_command()
            return
        if self.walk.last_poses is None:
            return
        planned = self.walk.last_poses.torso[0]
        actual = (*data.site_xpos[ix.torso_site, :2], _yaw(data.xmat[ix.torso_body]))
        bxy = data.qpos[ix.ball_qpos : ix.ball_qpos + 2]
        rel = pose_relative((float(bxy[0]), float(bxy[1]), r.direction), actual)
        seen = pose_global(rel, (planned[0], planned[1], planned[5]))
        d = r.aligner.update(seen[:2], float(seen[2]))
        self._align_error = (float(d.error[0]), float(d.error[1]), float(d.error[2]))
        if d.triggered:
            r.align_t = self.t
            self._kicked = r
            self._kick_foot = r.kick.kick_foot
            self._kick_ball = _ro(data.qpos[ix.ball_qpos : ix.ball_qpos + 3])
            self._kick_yaw = r.direction
            self._kick_t = self.t
            self._rest_since = None
            self._moved = False
            self._align_error = None

    def _end_request(self, why: str) -> None:
        """Give the kick request up (nothing kicked), reporting ``why``."""
        r = self._request
        assert r is not None
        ix = self.scene.index
        ball = self.data.qpos[ix.ball_qpos : ix.ball_qpos + 3]
        at = (float(ball[0]), float(ball[1]), float(ball[2]))
        self.kick_outcome = KickOutcome(
            foot=r.kick.kick_foot,
            start=at,
            end=at,
            distance_m=0.0,
            direction_deg=0.0,
            done=True,
            kick=r.kick.name,
            failed=why,
        )
        self._request = None
        self._align_error = None

    def _tick(self) -> None:
        ix = self.scene.index
        model, data = self.model, self.data
        if self._request is not None:
            self._align()
        elif self._kick_foot is not None and self._kick_ball is None:
            step = next((s for s in self.walk.queue.pending if s.via is not None), None)
            if step is not None and self.walk.last_poses is not None:
                self._kick_ball = place_kick_ball(
                    self.scene, model, data, self.walk.last_poses.torso[0], step
                ).copy()
                self._kick_yaw = _yaw(data.xmat[ix.torso_body])
                self._kick_t = self.t
                self._rest_since = None
                self._moved = False
        target = self.walk.step(read_sensors(ix, data, self.t))
        rows = self.servo.ramp(target, self.nsub, self.dt)
        watch = self._request is not None and self._request.align_t is not None
        for j in range(self.nsub):
            data.ctrl[:] = rows[j]
            mujoco.mj_step(model, data)
            if watch and data.ncon:
                assert self._request is not None
                g = data.contact.geom[: data.ncon]
                if self._request.contact_t is None and self._touch[g[:, 0], g[:, 1]].any():
                    self._request.contact_t = self.t + (j + 1) * self.dt
        self.t += self.ctrl_dt
        torso_z = float(data.site_xpos[ix.torso_site][2])
        if torso_z < self.robot.spec.fall_height_m or data.xmat[ix.torso_body][8] < math.cos(
            math.radians(FALL_TILT_DEG)
        ):
            self.fell = True
            if self._request is not None and self._request.align_t is None:
                self._end_request("the robot fell before the kick")
        if self._kick_ball is not None:
            self._watch_ball()

    def _watch_ball(self) -> None:
        assert self._kick_ball is not None and self._kick_foot is not None
        ix = self.scene.index
        a, d = ix.ball_qpos, ix.ball_dof
        pos = self.data.qpos[a : a + 3]
        speed = float(np.linalg.norm(self.data.qvel[d : d + 2]))
        travel = pos[:2] - self._kick_ball[:2]
        distance = float(math.hypot(*travel))
        if distance > 0.01:
            self._moved = True
        heading = math.atan2(float(travel[1]), float(travel[0])) - self._kick_yaw
        direction = math.degrees((heading + math.pi) % (2 * math.pi) - math.pi)
        at_rest = self._moved and speed < BALL_REST_SPEED_MPS
        if at_rest:
            self._rest_since = self.t if self._rest_since is None else self._rest_since
        else:
            self._rest_since = None
        done = self._rest_since is not None and self.t - self._rest_since >= BALL_REST_HOLD_S
        timed_out = not done and self.t - self._kick_t > KICK_TIMEOUT_S
        r = self._kicked
        self.kick_outcome = KickOutcome(
            foot=self._kick_foot,
            start=(float(self._kick_ball[0]), float(self._kick_ball[1]), float(self._kick_ball[2])),
            end=(float(pos[0]), float(pos[1]), float(pos[2])),
            distance_m=distance,
            direction_deg=direction if self._moved else 0.0,
            done=done or timed_out,
            timed_out=timed_out,
            kick=r.kick.name if r is not None else "",
            align_time_s=(
                r.align_t - r.asked_t if r is not None and r.align_t is not None else None
            ),
            start_time_s=(
                r.contact_t - r.align_t
                if r is not None and r.align_t is not None and r.contact_t is not None
                else None
            ),
        )
        if done or timed_out:
            self._kicked = None
            self._kick_ball = None
            self._kick_foot = None

    # ------------------------------------------------------------------ reading

    def support_polygon(self) -> FloatArray:
        """Convex hull (k, 2) m of the soles of the feet within 5 mm of the ground (empty when
        neither is)."""
        ix = self.scene.index
        corners = []
        for side in ("left", "right"):
            site = ix.sole_sites[side]
            if float(self.data.site_xpos[site][2]) > 0.005:
                continue
            R = self.data.site_xmat[site].reshape(3, 3)
            poly = self.robot.foot_polygon(side)
            corners.append(self.data.site_xpos[site][:2] + poly @ R[:2, :2].T)
        if not corners:
            return _ro(np.zeros((0, 2)))
        pts = np.concatenate(corners)
        if len(corners) == 1:
            return _ro(pts)
        return _ro(pts[ConvexHull(pts).vertices])

    def state(self) -> LiveState:
        """A snapshot to draw (copies, read-only)."""
        ix = self.scene.index
        data = self.data
        torso = data.site_xpos[ix.torso_site]
        cop = self.meter.measure(self.model, data)[0]
        a = ix.ball_qpos
        return LiveState(
            t=self.t,
            qpos=_ro(data.qpos),
            torso=(float(torso[0]), float(torso[1]), _yaw(data.xmat[ix.torso_body])),
            com=_ro(data.subtree_com[ix.torso_body]),
            zmp=_ro(cop),
            support=self.support_polygon(),
            ball=_ro(data.qpos[a : a + 3]),
            command=self.command,
            walking=bool(self.walk.active),
            kicking=bool(
                self.walk.kicking or self._kick_ball is not None or self._request is not None
            ),
            fell=self.fell,
            kick=self.kick_outcome,
            aligning=(
                self._request.kick.name
                if self._request is not None and self._request.align_t is None
                else ""
            ),
            align_error=self._align_error,
        )
