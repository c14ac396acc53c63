"""A walk stepped in real time: the robot of :mod:`designer.sim.walk_run` driven live.

:class:`LiveWalk` holds one MuJoCo data and one :class:`~designer.walk.WalkController` and
advances them by as much simulated time as it is asked for (:meth:`LiveWalk.step`), so a caller
that steps by the wall-clock time since its last call runs the robot at real time. Each tick is
:class:`designer.sim.loop.Loop`'s, as in :mod:`designer.sim.walk_run` (the scene of
:func:`designer.sim.world.scene_for`, the DC servo model, the base physics step throughout: no
finer steps at the ball); the commands, the ball and the front walk-kick can change at any tick.

Frames: the world frame is the walk's stance frame at :meth:`LiveWalk.reset` (origin on the
ground between the feet, x forward, y left, z up); lengths m, angles rad, times s since reset.

A kick (:meth:`LiveWalk.kick`) plays any playable kick file of the robot's library at the ball where
it lies, with the controller ``kick-designer play`` uses (:mod:`designer.sim.play`): the approach
controller of the file's type (:func:`designer.controllers.approach.approach_for`, given the live
walk's own controller to drive from where it walks now) — a ``walk_kick`` file (front or side)
aligned online and kicked inside the walk; a ``stationary`` file: the walk stops, settles, the
stationary kick controller plays the kick, the walk starts again; a ``preview`` file: the hybrid
controller's preview kick inside the walk. The ball's position relative to the robot's torso, or for
a stationary kick its planted sole, is the simulator's (perfect perception, carried into the walk's
frame by :func:`designer.controllers.approach.seen_ball`, as ``play``). The kick is aimed from the
robot's torso to the ball at the request, turned by the kick's own direction (a front kick kicks the
ball on, away from the robot; a side kick across that line, to the kick foot's side). A request the
robot cannot align within ``ALIGN_LIMIT_S`` (plus the ball's distance at the approach's forward
speed cap) is given up; a new velocity command cancels one not yet aligned (the same command again
does not). Once the controller walks again after the kick, the walk goes on at the last command. The
kick's result (:class:`KickOutcome`) is the ball's travel from the alignment until it has come to
rest, with ``play``'s alignment, start and total times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import ConvexHull

from ..controllers.approach import APPROACH_SPEED, Approach, approach_for, seen_ball
from ..errors import KickDesignerError
from ..frames import FloatArray
from ..kick.io import Kick
from ..kick.playable import walk_refusal
from ..preview.hybrid import HybridController
from ..robot.platform import Robot
from ..robot.servo_line import ServoModel, check_servo_model
from ..walk import WalkController
from ..walk.step import Side
from ..walk.walk_errors import WalkCommandError
from .loop import Loop, servoed_model, settle
from .play import PlayError, check_play_kick
from .support import SupportMeter
from .walk_run import walk_stance
from .world import put_ball, scene_for, sighted_pose

MAX_STEP_S = 0.25
"""At most this much simulated time per :meth:`LiveWalk.step` call: a caller that fell behind
(a busy machine) skips time instead of trying to catch up."""
BALL_REST_SPEED_MPS = 0.02
"""The kicked ball counts as at rest below this speed (after ``BALL_REST_HOLD_S``)."""
BALL_REST_HOLD_S = 0.3
KICK_TIMEOUT_S = 15.0
"""A kick whose ball never moved or never stops is given up (and reported) after this time."""
MISS_HOLD_S = 1.0
"""A kick whose ball has not moved this long (s) after the robot walks again missed it."""
ALIGN_LIMIT_S = 10.0
"""A kick request not aligned within this much simulated time (``play``'s limit), plus the
time the ball's distance takes at the approach's forward speed cap
(:data:`designer.controllers.approach.APPROACH_SPEED`), is given up."""
MAX_BALL_DISTANCE_M = 3.0
"""A kick request needs the ball within this distance of the robot (``play``'s longest
approach)."""


class LiveKickError(KickDesignerError):
    """A kick request the live walk refuses (the file, the ball or the robot's state)."""


def has_walk(robot: Robot) -> bool:
    """True when ``robot``'s ``[walk]`` has the velocity limits the walk needs
    (:func:`designer.kick.playable.walk_refusal`)."""
    return walk_refusal(robot) is None


def kick_kind(kick: Kick) -> str:
    """What plays ``kick``, for a picker: ``stationary``, ``walk-kick, front`` / ``side``,
    ``preview``."""
    if kick.type == "walk_kick" and kick.walk is not None:
        return f"walk-kick, {kick.walk.kind}"
    return kick.type


@dataclass(frozen=True)
class KickOutcome:
    """One live kick: ``foot``; ``start`` the ball's centre (3,) m when the kick started
    (aligned); ``end`` where it came to rest (3,) m;
    ``distance_m`` its straight-line travel; ``direction_deg`` its heading against the intended
    one (+ left); ``done`` the ball has come to rest (else still rolling, or given up:
    ``timed_out``). A library kick (:meth:`LiveWalk.kick`) also has ``kick`` the file's name,
    ``type`` its type, ``align_time_s`` request → aligned (the kick starts; a stationary kick:
    its stop is commanded), and ``play``'s ``start_time_s`` aligned → the foot meets the ball
    (None if it never did) and ``total_time_s`` aligned → walking again (None before), and
    ``failed`` why nothing was kicked ("" when it was: not aligned in time, cancelled by a
    command, the robot fell, the foot missed the ball)."""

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
    type: str = ""
    total_time_s: float | None = None


@dataclass
class _Request:
    """A library kick in progress (mutable: the live walk's own state): its approach
    controller drives the walk until ``walking_t``; its ball is watched until it rests."""

    kick: Kick
    approach: Approach
    direction: float
    asked_t: float
    limit_s: float
    """Simulated seconds the alignment may take."""
    attempts: int = 0
    align_t: float | None = None
    contact_t: float | None = None
    walking_t: float | None = None
    ball0: FloatArray | None = None
    rest_since: float | None = None
    moved: bool = False

    @property
    def aligned(self) -> bool:
        """The approach has reached the alignment (the kick is under way)."""
        return self.approach.triggered


@dataclass(frozen=True)
class LiveState:
    """What to draw now (world frame; m, rad, s).

    ``t`` simulated time since reset; ``qpos`` the full MuJoCo qpos (read-only); ``torso``
    (x, y, yaw) of the torso site; ``com`` the robot's centre of mass (3,); ``zmp`` the measured
    centre of pressure (2,) (NaN when no foot bears weight); ``support`` the support polygon of
    the feet on the ground (k, 2) (empty when none); ``ball`` the ball's centre (3,);
    ``command`` (vx m/s, vy m/s, vyaw rad/s); ``walking``; ``kicking``; ``fell``; ``kick`` the
    last kick's outcome (None before any); ``aligning`` the name of the kick file being
    aligned to the ball ("" when none), ``align_error`` its latest alignment error (m, m, rad;
    None when none); ``phase`` where a library kick is ("" none, ``aligning``, ``kicking``,
    ``rolling``: the robot walks again, the ball has not come to rest)."""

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
    phase: str = ""


def _ro(a: np.ndarray) -> FloatArray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


def _yaw(xmat: FloatArray) -> float:
    return math.atan2(float(xmat[3]), float(xmat[0]))


def _xyz(a: FloatArray) -> tuple[float, float, float]:
    return (float(a[0]), float(a[1]), float(a[2]))


class LiveWalk:
    """The robot walking in MuJoCo, stepped by the caller (not thread-safe: one caller, or a
    lock around every call)."""

    def __init__(self, robot: Robot, servo_model: ServoModel = "dc") -> None:
        refusal = walk_refusal(robot)
        if refusal is not None:
            raise WalkCommandError(refusal)
        self.robot = robot
        self.scene = scene_for(robot)
        self.servo_model = check_servo_model(servo_model)
        self.ctrl_dt = 1.0 / robot.control_rate
        self.limits = robot.spec.walk.velocity_limits
        self.reset()

    # ------------------------------------------------------------------ control

    @property
    def walk(self) -> WalkController:
        """The walk (the hybrid controller's)."""
        return self.hybrid.walk

    def reset(self) -> None:
        """The robot standing at the walk's stance (settled), the ball parked behind it, the
        command zero, time 0."""
        self.built = built = servoed_model(self.scene, self.robot, self.servo_model)
        self.model, self.data = built.model, built.data
        self.meter = SupportMeter(self.scene, built.weight_n)
        self.hybrid = HybridController(self.robot)
        settle(built, *walk_stance(self.robot, self.walk))
        # the live walk steps at the base step throughout (no finer steps at the ball)
        self.loop = Loop(built, impact_substeps=1)
        self.t = 0.0
        self.command = (0.0, 0.0, 0.0)
        self.fell = False
        self.kick_outcome: KickOutcome | None = None
        self._request: _Request | None = None

    @property
    def request(self) -> _Request | None:
        """The library kick in progress (until its ball has come to rest), or ``None``."""
        return self._request

    def set_command(self, vx: float, vy: float, vyaw: float) -> None:
        """Walk at (vx m/s forward, vy m/s left, vyaw rad/s); all zero stops the walk.
        :class:`WalkCommandError` names a value that is not finite or beyond the [walk] limits.
        While a library kick is aligned and played its controller walks; the command is taken
        when it walks again. A new command cancels a kick not yet aligned."""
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
        r = self._request
        if changed and r is not None and r.walking_t is None and not r.aligned:
            self._end_request("cancelled by a new command")
            self._resume_command()
        elif r is None or r.walking_t is not None:  # while a kick is aligned or played, it walks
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
        put_ball(self.scene, self.model, self.data, (x, y))
        a = self.scene.index.ball_qpos
        return _ro(self.data.qpos[a : a + 3])

    def kick(self, kick: Kick) -> None:
        """Kick the ball where it lies with the library file ``kick`` (any type ``play`` plays:
        ``stationary``, ``walk_kick`` with its step sequence, ``preview``; for this robot):
        walk to it, align, kick with the file's controller, walk on (see the module's
        docstring). :class:`LiveKickError` for another file, a fallen robot, a kick already
        under way or a ball farther than ``MAX_BALL_DISTANCE_M``."""
        if kick.robot != self.robot.id:
            raise LiveKickError(f"{kick.name} is a {kick.robot} kick, not {self.robot.id}'s")
        try:
            check_play_kick(kick, self.robot)
        except PlayError as e:
            raise LiveKickError(str(e)) from None
        if self.fell:
            raise LiveKickError("the robot has fallen: Reset first")
        r = self._request
        if r is not None:
            where = (
                "being aligned"
                if not r.aligned
                else "being kicked"
                if r.walking_t is None
                else "rolling"
            )
            raise LiveKickError(
                f"{kick.name} refused: {r.kick.name} is under way (its ball {where}): "
                "wait for its result"
            )
        if self.walk.kicking:
            raise LiveKickError(f"{kick.name} refused: a kick is under way: wait for its result")
        ix = self.scene.index
        torso = self.data.site_xpos[ix.torso_site, :2]
        ball = self.data.qpos[ix.ball_qpos : ix.ball_qpos + 2]
        gap = float(math.hypot(*(ball - torso)))
        if gap > MAX_BALL_DISTANCE_M:
            raise LiveKickError(
                f"the ball lies {gap:.1f} m from the robot: place it within "
                f"{MAX_BALL_DISTANCE_M:g} m (click the ground)"
            )
        approach = approach_for(self.robot, kick, self.scene.ball_radius, hybrid=self.hybrid)
        # along the line from the robot to the ball, turned by the kick's own direction
        line = math.atan2(float(ball[1] - torso[1]), float(ball[0] - torso[0]))
        direction = line + approach.default_direction
        limit = ALIGN_LIMIT_S + gap / APPROACH_SPEED[0]
        self._request = _Request(kick, approach, direction, self.t, limit)
        self.kick_outcome = None
        approach.start()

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

    def _ball(self) -> FloatArray:
        a = self.scene.index.ball_qpos
        return self.data.qpos[a : a + 3]

    def _drive(self, r: _Request) -> None:
        """One tick of the library kick's approach controller, before the controller's step
        (as ``play``): the ball seen, the alignment and walking-again times."""
        ix = self.scene.index
        data = self.data
        approach = r.approach
        if not approach.triggered and self.t - r.asked_t > r.limit_s:
            self._end_request(f"not aligned within {r.limit_s:.1f} s")
            self._resume_command()
            return
        sighting = approach.sighted_from
        if sighting is None:
            return
        body, planned = sighting
        seen = seen_ball(self._ball()[:2], r.direction, sighted_pose(ix, data, body), planned)
        approach.update(seen[:2], float(seen[2]))
        if approach.triggered and approach.attempts != r.attempts:
            # aligned (again: a stationary kick that stood out of the tolerances re-aligns;
            # its figures count from the alignment that started the kick, as play's)
            r.attempts = approach.attempts
            r.align_t, r.contact_t = self.t, None
            r.ball0 = _ro(self._ball())
            r.moved, r.rest_since = False, None
        if approach.walking_again and r.align_t is not None:
            r.walking_t = self.t
            self._resume_command()

    def _end_request(self, why: str, kicked: bool = False) -> None:
        """Give the kick request up, reporting ``why`` (nothing kicked, unless ``kicked``:
        the ball's travel so far is reported)."""
        r = self._request
        assert r is not None
        self._request = None
        if kicked and r.ball0 is not None:
            self.kick_outcome = self._outcome(r, done=True, failed=why)
            return
        at = _xyz(self._ball())
        self.kick_outcome = KickOutcome(
            foot=r.kick.kick_foot,
            start=at,
            end=at,
            distance_m=0.0,
            direction_deg=0.0,
            done=True,
            kick=r.kick.name,
            failed=why,
            type=r.kick.type,
        )

    def _tick(self) -> None:
        loop = self.loop
        r = self._request
        if r is not None and r.walking_t is None:
            self._drive(r)
            r = self._request
        controller = r.approach if r is not None and r.walking_t is None else self.hybrid
        loop.watch_contact = r is not None and r.align_t is not None and r.contact_t is None
        period = loop.tick(controller, self.t)
        if r is not None and period.contact_t is not None:
            r.contact_t = period.contact_t
        self.t += self.ctrl_dt
        if loop.fallen():
            self.fell = True
            if r is not None:
                if r.align_t is None:
                    self._end_request("the robot fell before the kick")
                elif r.walking_t is None:
                    self._end_request("the robot fell during the kick", kicked=True)
                else:
                    self._end_request("the robot fell after the kick", kicked=True)
                return
        if r is not None and r.ball0 is not None:
            self._watch_request(r)

    def _outcome(self, r: _Request, done: bool, failed: str = "") -> KickOutcome:
        """The library kick ``r``'s result now (its ball's travel since the alignment)."""
        assert r.ball0 is not None and r.align_t is not None
        pos = self._ball()
        travel = pos[:2] - r.ball0[:2]
        distance = float(math.hypot(*travel))
        heading = math.atan2(float(travel[1]), float(travel[0])) - r.direction
        direction = math.degrees((heading + math.pi) % (2 * math.pi) - math.pi)
        return KickOutcome(
            foot=r.kick.kick_foot,
            start=_xyz(r.ball0),
            end=_xyz(pos),
            distance_m=distance,
            direction_deg=direction if r.moved else 0.0,
            done=done,
            timed_out=False,
            kick=r.kick.name,
            align_time_s=r.align_t - r.asked_t,
            start_time_s=None if r.contact_t is None else r.contact_t - r.align_t,
            failed=failed,
            type=r.kick.type,
            total_time_s=None if r.walking_t is None else r.walking_t - r.align_t,
        )

    def _watch_request(self, r: _Request) -> None:
        """The library kick's ball since the alignment: done once it has come to rest and the
        robot walks again (a ball that never moved: missed)."""
        assert r.ball0 is not None and r.align_t is not None
        d = self.scene.index.ball_dof
        speed = float(np.linalg.norm(self.data.qvel[d : d + 2]))
        if float(math.hypot(*(self._ball()[:2] - r.ball0[:2]))) > 0.01:
            r.moved = True
        if r.moved and speed < BALL_REST_SPEED_MPS:
            r.rest_since = self.t if r.rest_since is None else r.rest_since
        else:
            r.rest_since = None
        rested = r.rest_since is not None and self.t - r.rest_since >= BALL_REST_HOLD_S
        if r.walking_t is not None and rested:
            self._request = None
            self.kick_outcome = self._outcome(r, done=True)
        elif r.walking_t is not None and not r.moved and self.t - r.walking_t >= MISS_HOLD_S:
            why = "the foot missed the ball" if r.contact_t is None else "the ball barely moved"
            self._end_request(why, kicked=True)
        elif self.t - r.align_t > KICK_TIMEOUT_S:
            self._request = None
            self.kick_outcome = replace(self._outcome(r, done=True), timed_out=True)
        else:
            self.kick_outcome = self._outcome(r, done=False)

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
        cop = self.meter.cop(self.model, data)
        a = ix.ball_qpos
        r = self._request
        phase, err = "", None
        if r is not None:
            phase = "aligning" if not r.aligned else "kicking" if r.walking_t is None else "rolling"
            e = r.approach.align_error
            if phase == "aligning" and e is not None:
                err = (float(e[0]), float(e[1]), float(e[2]))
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
            kicking=bool(self.walk.kicking or r is not None),
            fell=self.fell,
            kick=self.kick_outcome,
            aligning=r.kick.name if r is not None and not r.aligned else "",
            align_error=err,
            phase=phase,
        )
