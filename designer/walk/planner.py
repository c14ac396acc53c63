"""The step planner: where the next step goes for an omnidirectional velocity command.

A command ``(vx, vy, vyaw)`` (m/s, m/s, rad/s) in the frame of the feet's midpoint is clamped to
the platform's velocity limits and reached at most at its acceleration limits (both from
``[walk]``: :attr:`designer.robot.platform.WalkSpec.velocity_limits`, ``acceleration_limits``; the
velocity changes once per step, by at most ``acceleration·t_step``). A step of period ``T`` at
velocity ``v`` moves the feet's midpoint by ``d = v·T``: the swing foot lands where the support
foot is carried by ``d`` about the walk's centre line (``support ⊕ (0, ±foot_y) ⊕ d/2 ⊕ d/2 ⊕
(0, ±foot_y)``), clamped relative to the support foot to the stance limits (forward reach, feet
separation, splay). Sideways and turning, only the foot on the side of the motion can lead:
it takes ``2·d_y`` (``2·d_yaw``) and the other foot closes up. Over two steps the midpoint then
moves by the mean of their ``d``: the commanded velocity, never beyond the limits. The torso
point ``C`` of a double
support is the midpoint of the two support points (``support_x``, ``±support_y`` from each sole),
the single-support ZMP the support foot's. Poses are planar (:mod:`designer.walk.se2`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray
from ..robot.platform import WalkSpec
from .clearance import clearing_shift, placed
from .se2 import interpolate, pose_global, pose_relative
from .step import Pose2, Side, Step, other
from .walk_errors import WalkCommandError

TURN_SLOWDOWN_RAD = 0.6
"""The authors' ``vaFactor`` (rad per step; UPennalizers ``Walk.lua`` ``set_velocity``): turning
at ``a`` rad per step the planar step may be at most ``(1 − |a|/TURN_SLOWDOWN_RAD)`` of the
forward limit long."""


def _pose(a: ArrayLike) -> Pose2:
    v = np.asarray(a, dtype=float)
    return (float(v[0]), float(v[1]), float(v[2]))


@dataclass(frozen=True)
class StepPlanner:
    """Plans steps for ``spec`` (a platform's ``[walk]``; needs its limits); with ``soles``
    (the left and right sole outlines (k, 2) m in their sole frames, a platform's
    :meth:`~designer.robot.platform.Robot.foot_polygon`) a walking step's swing foot is moved
    outward until its sole does not overlap the support sole (:meth:`swing_target`)."""

    spec: WalkSpec
    soles: tuple[FloatArray, FloatArray] | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        self.spec.require_limits()

    @property
    def period(self) -> float:
        return self.spec.t_step_s

    def clamp(self, command: ArrayLike) -> FloatArray:
        """``command`` (3,) clamped to the velocity limits, then, as the authors' walk does
        (``set_velocity``: "slow down when turning"), its planar part scaled so that its
        magnitude stays within the forward limit times ``1 − |vyaw·t_step| /``
        :data:`TURN_SLOWDOWN_RAD`: walking forward and sideways at once (an approach to the
        ball) never steps further than walking straight, and less while turning. Refuses
        non-finite values."""
        c = np.asarray(command, dtype=float)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise WalkCommandError(
                f"command {np.asarray(command).tolist()}: must be 3 finite numbers (vx m/s,"
                " vy m/s, vyaw rad/s)"
            )
        lo, hi = self.spec.velocity_limits
        out = np.clip(c, lo, hi)
        factor = max(0.0, 1.0 - abs(float(out[2])) * self.period / TURN_SLOWDOWN_RAD)
        magnitude = float(np.hypot(out[0], out[1]))
        top = float(hi[0]) * factor
        if magnitude > top:
            out[:2] *= top / magnitude
        return np.asarray(out)

    def ramp(self, current: ArrayLike, command: ArrayLike) -> FloatArray:
        """The next step's velocity: ``current`` moved toward the clamped ``command`` by at most
        ``acceleration·t_step`` per component."""
        cur = np.asarray(current, dtype=float)
        dv = self.spec.acceleration_limits * self.period
        return np.asarray(cur + np.clip(self.clamp(command) - cur, -dv, dv))

    def support_point(self, side: Side, foot: ArrayLike) -> FloatArray:
        """The single-support ZMP point (3,) of sole pose ``foot`` (3,): ``(support_x_m,
        ±support_y_m)`` in the sole's frame, + for the left foot, so a positive ``support_y_m``
        moves it outward, as the authors' walk does (UPennalizers ``Walk_2015.lua``:
        ``pose_global({supportX, supportY, 0}, uLeft)``, ``{supportX, -supportY, 0}`` for
        ``uRight``)."""
        sy = self.spec.support_y_m if side == "left" else -self.spec.support_y_m
        return pose_global((self.spec.support_x_m, sy, 0.0), foot)

    def torso_point(self, left: ArrayLike, right: ArrayLike, shift: float = 0.5) -> FloatArray:
        """The torso point C (3,) between two support points (``shift`` 0: left, 1: right)."""
        a, b = self.support_point("left", left), self.support_point("right", right)
        return interpolate([shift], a, b)[0]

    def stance(self, origin: ArrayLike = (0.0, 0.0, 0.0)) -> tuple[FloatArray, FloatArray]:
        """Left and right sole poses (3,) of the walk's stance about the planar pose ``origin``."""
        y = self.spec.foot_y_m
        return pose_global((0.0, y, 0.0), origin), pose_global((0.0, -y, 0.0), origin)

    def support_mod(self, support: Side, velocity: ArrayLike) -> tuple[float, float]:
        """The authors' velocity-based support point modulation (BasicWalk ``supportMod``) for a
        step at ``velocity`` (3,) m/s: (x forward, y outward from the body's middle), m, as
        :meth:`step_to` takes it (:class:`~designer.robot.platform.WalkSpec`)."""
        sp = self.spec
        d = np.asarray(velocity, dtype=float) * self.period
        x, y = 0.0, 0.0
        if d[0] > sp.support_front_from_m:
            x = sp.support_front_m
        elif d[0] < 0.0:
            x = sp.support_back_m
        if abs(d[1]) > sp.support_side_from_m:
            x, y = sp.support_side_x_m, float(np.sign(d[1])) * sp.support_side_y_m
        outward = 1.0 if support == "left" else -1.0
        return x, outward * y

    def swing_target(
        self, support: Side, left: ArrayLike, right: ArrayLike, velocity: ArrayLike
    ) -> FloatArray:
        """Where the swing foot lands (3,) at ``velocity`` (3,), within the stance limits; with
        ``soles``, moved outward until its sole does not overlap the support sole, and by
        as much again as the support foot was moved when it was placed from the swing foot's
        start (at the same velocity), so a turn does not drift to the side of the moved foot."""
        swing = other(support)
        sign = 1.0 if swing == "left" else -1.0
        base = np.asarray(left if support == "left" else right, dtype=float)
        rel = self._limited(support, base, velocity)
        if self.soles is not None:
            start = np.asarray(left if swing == "left" else right, dtype=float)
            given_back = self._clearing(swing, self._limited(swing, start, velocity))
            rel[1] += sign * (self._clearing(support, rel) + given_back)
        return pose_global(rel, base)

    def _limited(self, support: Side, foot: FloatArray, velocity: ArrayLike) -> FloatArray:
        """The swing foot's landing (3,) at ``velocity`` relative to support sole pose ``foot``
        (3,), within the stance limits."""
        sp = self.spec
        d = np.asarray(velocity, dtype=float) * self.period
        sign = 1.0 if other(support) == "left" else -1.0
        # sideways and turning, the leading foot takes two steps' worth, the trailing one closes
        for k in (1, 2):
            d[k] = 2.0 * d[k] if sign * d[k] > 0 else 0.0
        centre = pose_global((0.0, sign * sp.foot_y_m, 0.0), foot)
        ahead = pose_global(0.5 * d, pose_global(0.5 * d, centre))
        target = pose_global((0.0, sign * sp.foot_y_m, 0.0), ahead)
        rel = pose_relative(target, foot)
        rel[0] = np.clip(rel[0], *sp.stance_limit_x_m)
        lo_y, hi_y = sp.stance_limit_y_m
        rel[1] = sign * np.clip(sign * rel[1], lo_y, hi_y)
        lo_a, hi_a = np.radians(sp.stance_limit_yaw_deg)
        rel[2] = sign * np.clip(sign * rel[2], lo_a, hi_a)
        return rel

    def _clearing(self, support: Side, rel: FloatArray) -> float:
        """How far (m) the swing foot at ``rel`` (3,) from the support sole must move outward
        so that the soles do not overlap."""
        fixed, moving = self._outlines(support)
        sign = 1.0 if support == "right" else -1.0
        return clearing_shift(fixed, placed(moving, rel), (0.0, sign))

    def _outlines(self, support: Side) -> tuple[FloatArray, FloatArray]:
        """(support sole outline, swing sole outline) (k, 2) m in their sole frames."""
        assert self.soles is not None
        left, right = self.soles
        return (left, right) if support == "left" else (right, left)

    def step(
        self,
        support: Side,
        left: ArrayLike,
        right: ArrayLike,
        torso: ArrayLike,
        velocity: ArrayLike,
        *,
        period: float | None = None,
        step_height: float | None = None,
        kind: str = "walk",
        together: bool = False,
    ) -> Step:
        """The step on ``support`` from feet ``left``, ``right`` and torso point ``torso`` (3,)
        at ``velocity`` (3,); ``together`` closes the feet (the swing foot beside the support
        foot at ``2·foot_y``) instead, for stopping."""
        left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
        swing = other(support)
        if together:
            sign = 1.0 if swing == "left" else -1.0
            base = left if support == "left" else right
            target = pose_global((0.0, sign * 2 * self.spec.foot_y_m, 0.0), base)
        else:
            target = self.swing_target(support, left, right, velocity)
        mod = (0.0, 0.0) if together else self.support_mod(support, velocity)
        return self.step_to(
            support, left, right, torso, target, period=period, step_height=step_height,
            kind=kind, support_mod=mod,
        )  # fmt: skip

    def step_to(
        self,
        support: Side,
        left: ArrayLike,
        right: ArrayLike,
        torso: ArrayLike,
        target: ArrayLike,
        *,
        period: float | None = None,
        step_height: float | None = None,
        kind: str = "walk",
        support_mod: tuple[float, float] = (0.0, 0.0),
        via: ArrayLike | None = None,
        strike_phase: float = 0.6,
    ) -> Step:
        """The step on ``support`` that puts the swing foot at planar pose ``target`` (3,), no
        limits applied; ``support_mod`` (x forward, y outward from the body's middle; m) moves
        the single-support ZMP point in the support sole's frame; ``via`` makes it a kick step
        (:class:`~designer.walk.step.Step`)."""
        left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
        swing = other(support)
        base = left if support == "left" else right
        outward = 1.0 if support == "left" else -1.0
        point = pose_global(
            (support_mod[0], outward * support_mod[1], 0.0), self.support_point(support, base)
        )
        zmp = (float(point[0]), float(point[1]))
        left_end = target if swing == "left" else left
        right_end = target if swing == "right" else right
        return Step(
            support=support,
            period=self.period if period is None else period,
            left_start=_pose(left),
            right_start=_pose(right),
            left_end=_pose(left_end),
            right_end=_pose(right_end),
            torso_start=_pose(torso),
            torso_end=_pose(self.torso_point(left_end, right_end)),
            zmp=zmp,
            step_height=self.spec.step_height_m if step_height is None else step_height,
            ph_single=self.spec.ph_single,
            kind=kind,
            via=None if via is None else _pose(via),
            strike_phase=strike_phase,
        )
