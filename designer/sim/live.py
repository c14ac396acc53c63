"""A walk stepped in real time: the robot of :mod:`designer.sim.walk_run` driven live.

:class:`LiveWalk` holds one MuJoCo data and one :class:`~designer.walk.WalkController` and
advances them by as much simulated time as it is asked for (:meth:`LiveWalk.step`), so a caller
that steps by the wall-clock time since its last call runs the robot at real time. The scene,
servos and sensors are :mod:`designer.sim.walk_run`'s (:func:`designer.sim.world.scene_for`,
the DC servo model, :func:`designer.sim.sensors.read_sensors`); the commands, the ball and the
front walk-kick can change at any tick.

Frames: the world frame is the walk's stance frame at :meth:`LiveWalk.reset` (origin on the
ground between the feet, x forward, y left, z up); lengths m, angles rad, times s since reset.

A kick (:meth:`LiveWalk.kick`) queues the controller's front walk-kick; the controller does not
steer to a ball yet, so when its kick step is planned the ball is put where that step's foot
meets it (:func:`designer.sim.walk_run.place_kick_ball`, as the ``walk --kick`` command does:
the ball's place is known exactly, as after perfect alignment). The kick's result is the ball's
travel once it has come to rest (:class:`KickOutcome`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from ..frames import FloatArray
from ..platform import Robot
from ..walk import WalkController
from ..walk.controller import joint_targets
from ..walk.errors import WalkCommandError
from ..walk.step import Side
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


def has_walk(robot: Robot) -> bool:
    """True when ``robot``'s ``[walk]`` has the velocity limits the walk needs."""
    w = robot.spec.walk
    names = ("step_limit_x_m", "step_limit_y_m", "step_limit_yaw_deg")
    deltas = ("step_delta_x_m", "step_delta_y_m", "step_delta_yaw_deg")
    return all(getattr(w, n) is not None for n in names + deltas)


@dataclass(frozen=True)
class KickOutcome:
    """One live walk-kick: ``foot``; ``start`` the ball's centre (3,) m where the kick step met
    it; ``end`` where it came to rest (3,) m; ``distance_m`` its straight-line travel;
    ``direction_deg`` its heading against the robot's heading at the kick (+ left);
    ``done`` the ball has come to rest (else still rolling, or given up: ``timed_out``)."""

    foot: Side
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    distance_m: float
    direction_deg: float
    done: bool
    timed_out: bool = False


@dataclass(frozen=True)
class LiveState:
    """What to draw now (world frame; m, rad, s).

    ``t`` simulated time since reset; ``qpos`` the full MuJoCo qpos (read-only); ``torso``
    (x, y, yaw) of the torso site; ``com`` the robot's centre of mass (3,); ``zmp`` the measured
    centre of pressure (2,) (NaN when no foot bears weight); ``support`` the support polygon of
    the feet on the ground (k, 2) (empty when none); ``ball`` the ball's centre (3,);
    ``command`` (vx m/s, vy m/s, vyaw rad/s); ``walking``; ``kicking``; ``fell``; ``kick`` the
    last kick's outcome (None before any)."""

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
        self.command = values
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

    def kick(self, foot: Side) -> None:
        """A front walk-kick with ``foot`` (starts the walk when standing); the ball is put
        where the kick step meets it (see the module's docstring)."""
        self.walk.kick(foot)
        self._kick_foot = foot
        self._kick_ball = None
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

    def _tick(self) -> None:
        ix = self.scene.index
        model, data = self.model, self.data
        if self._kick_foot is not None and self._kick_ball is None:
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
        for j in range(self.nsub):
            data.ctrl[:] = rows[j]
            mujoco.mj_step(model, data)
        self.t += self.ctrl_dt
        torso_z = float(data.site_xpos[ix.torso_site][2])
        if torso_z < self.robot.spec.fall_height_m or data.xmat[ix.torso_body][8] < math.cos(
            math.radians(FALL_TILT_DEG)
        ):
            self.fell = True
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
        self.kick_outcome = KickOutcome(
            foot=self._kick_foot,
            start=(float(self._kick_ball[0]), float(self._kick_ball[1]), float(self._kick_ball[2])),
            end=(float(pos[0]), float(pos[1]), float(pos[2])),
            distance_m=distance,
            direction_deg=direction if self._moved else 0.0,
            done=done or timed_out,
            timed_out=timed_out,
        )
        if done or timed_out:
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
            kicking=bool(self.walk.kicking or self._kick_ball is not None),
            fell=self.fell,
            kick=self.kick_outcome,
        )
