"""The walk-kicks (paper section IV): a support step and a kick step put into the step queue,
then walking resumes at the commanded velocity without stopping.

Front (:class:`WalkKick` ``kind="front"``, alias :data:`FrontWalkKick`): the kick foot swings
forward and meets the ball with its toe. Side (``kind="side"``, :func:`side_walk_kick`): "two
normal steps and one special step" (the paper): a support step that puts the standing foot
beside the kick foot, a kick step in which the kick foot swings outward, away from the standing
foot, and pushes the ball sideways with its outer edge (the ball leaves at 90° to the feet, to
the kick foot's side, like the stationary ``side_right`` kick), and the close-up step. The
authors' ``walkKickDef["SideLeft"/"SideRight"]`` sweep the other foot inward instead; here the
kick foot's path stays clear of the standing foot and the ball rolls away from both feet.

The step sequence is the paper's authors' ``walkKickDef["FrontLeft"/"FrontRight"]``
(Config_OP_Walk.lua): a 0.30 s support step on the kick foot in which the other foot lands
0.06 m ahead of it; a 0.40 s kick step on the other foot, its single-support ZMP moved 0.02 m
forward and 0.02 m outward (their ``supportMod``), in which the kick foot swings to a point
ahead of the support foot, meeting the ball there at its peak speed (``via``), and lands a
little behind it; then one normal-length step in which the support foot closes up. Offsets
are in the frame of the foot standing (x forward), the feet ``2·foot_y`` apart.

The authors strike 0.12 m ahead, land 0.09 m ahead, close to 0.04 m and lift the kick foot
0.05 m; at the walking body heights fitted in MuJoCo (darwin_op 0.25 m) a strike 0.10 m
ahead is beyond the leg's reach and the robot falls, 0.08 m misses the ball (the servo-limited
foot falls short of its target), so the defaults are fitted: strike 0.06 m, land 0.04 m, close
to 0.03 m, lift 0.03 m (darwin_op: the ball 0.17 m, op3: 0.6 m, no fall; designer/walk/README.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .planner import StepPlanner
from .se2 import pose_global, pose_relative
from .step import Pose2, Side, Step, other


@dataclass(frozen=True)
class WalkKick:
    """A walk-kick's steps (m, s; the authors' periods and ZMP shift, the offsets fitted: see
    the module). ``kind``: ``front`` (the ball leaves along the feet, hit by the toe) or
    ``side`` (outward from the kick foot, hit by its outer edge). Offsets are in the frame of
    the foot standing (x forward), ``*_out`` beyond the walk's separation ``2·foot_y`` away from
    the other foot. ``support_ahead``/``support_out``: where the support step puts the standing
    foot from the kick foot; ``strike_*``/``land_*``: where the kick foot meets the ball (at its
    peak speed, single-support phase ``strike_phase``) and lands, from the standing foot;
    ``after_ahead``: the close-up step puts the standing foot this far ahead of the kick foot.
    ``kick_height`` the kick step's foot lift (m; ``None``: the walk's step height);
    ``support_mod`` (forward, outward; m) moves the kick step's single-support ZMP."""

    support_period: float = 0.30
    support_ahead: float = 0.06
    kick_period: float = 0.40
    kick_height: float | None = 0.03
    support_mod: tuple[float, float] = (0.02, 0.02)
    strike_ahead: float = 0.06
    land_ahead: float = 0.04
    after_ahead: float = 0.03
    strike_phase: float = 0.6
    kind: Literal["front", "side"] = "front"
    support_out: float = 0.0
    strike_out: float = 0.0
    land_out: float = 0.0

    def ball_angle(self, kick_foot: Side) -> float:
        """The direction the ball leaves in, rad, from the standing foot's heading: 0 for a
        front kick, ±π/2 (toward the kick foot's side) for a side kick."""
        if self.kind == "front":
            return 0.0
        return math.pi / 2 if kick_foot == "left" else -math.pi / 2


FrontWalkKick = WalkKick
"""The front walk-kick's steps (the default :class:`WalkKick`)."""

SIDE_DEFAULTS: dict[str, float | tuple[float, float]] = {
    "support_ahead": 0.0,
    "strike_ahead": 0.0,
    "strike_out": 0.06,
    "land_ahead": 0.0,
    "land_out": 0.08,
    "after_ahead": 0.0,
    "support_mod": (0.0, 0.01),
}
"""The side walk-kick's offsets (fitted in MuJoCo, designer/walk/README.md): the standing foot
lands beside the kick foot, which swings 0.06 m straight outward to the ball and lands 0.08 m
out (beyond the strike: a landing short of it brakes and returns the foot faster than it
struck); the close-up step brings the standing foot back beside it. The kick step's ZMP 1 cm
outward, as darwin_op's front kick's."""


def side_walk_kick(**changes: Any) -> WalkKick:
    """The side walk-kick (:data:`SIDE_DEFAULTS` over :class:`WalkKick`'s periods), with
    ``changes``."""
    return WalkKick(**{"kind": "side", **SIDE_DEFAULTS, **changes})


def _beside(planner: StepPlanner, foot: ArrayLike, side: Side, x: float, out: float = 0.0) -> Pose2:
    """The pose of foot ``side``'s partner ``x`` m ahead of ``foot``, ``2·foot_y + out`` m to
    its side (away from ``foot``)."""
    sign = 1.0 if other(side) == "left" else -1.0
    p = pose_global((x, sign * (2.0 * planner.spec.foot_y_m + out), 0.0), foot)
    return (float(p[0]), float(p[1]), float(p[2]))


def walk_kick_steps(
    planner: StepPlanner,
    kick_foot: Side,
    left: ArrayLike,
    right: ArrayLike,
    torso: ArrayLike,
    kick: WalkKick | None = None,
    support_target: Pose2 | None = None,
) -> list[Step]:
    """The three steps of a walk-kick (front or side) with ``kick_foot``, from feet ``left``,
    ``right`` and torso point ``torso`` (planar poses): the first stands on ``kick_foot``.
    ``support_target``: where the support step puts the other foot (online alignment);
    ``None``: ``support_ahead``/``support_out`` from the kick foot."""
    k = kick or WalkKick()
    feet = {"left": np.asarray(left, dtype=float), "right": np.asarray(right, dtype=float)}
    standing = other(kick_foot)
    steps = []
    # 1. support step: on the kick foot, the other foot lands ahead of (or beside) it
    target = support_target or _beside(
        planner, feet[kick_foot], kick_foot, k.support_ahead, k.support_out
    )
    s1 = planner.step_to(
        kick_foot, feet["left"], feet["right"], torso, target,
        period=k.support_period, kind="kick_support",
    )  # fmt: skip
    steps.append(s1)
    feet[standing] = np.asarray(target)
    # 2. kick step: on the other foot, the kick foot strikes at `via` and lands
    x_strike = k.strike_ahead
    if k.kind == "side":  # straight outward from where the aligned support step left it
        x_strike += float(pose_relative(feet[kick_foot], feet[standing])[0]) + k.support_ahead
    via = _beside(planner, feet[standing], standing, x_strike, k.strike_out)
    if k.kind == "side":  # the outer edge aims the ball: the foot does not turn as it strikes
        via = (via[0], via[1], float(feet[kick_foot][2]))
    land = _beside(planner, feet[standing], standing, k.land_ahead, k.land_out)
    s2 = planner.step_to(
        standing, feet["left"], feet["right"], s1.torso_end, land,
        period=k.kick_period, step_height=k.kick_height, kind="kick",
        support_mod=k.support_mod, via=via, strike_phase=k.strike_phase,
    )  # fmt: skip
    steps.append(s2)
    feet[kick_foot] = np.asarray(land)
    # 3. the other foot closes up
    target = _beside(planner, feet[kick_foot], kick_foot, k.after_ahead)
    s3 = planner.step_to(
        kick_foot, feet["left"], feet["right"], s2.torso_end, target, kind="kick_after"
    )
    steps.append(s3)
    return steps


front_kick_steps = walk_kick_steps
"""The front walk-kick's steps (:func:`walk_kick_steps` of a front :class:`WalkKick`)."""
