"""The front walk-kick (paper section IV): a support step and a kick step put into the step
queue, then walking resumes at the commanded velocity without stopping.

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

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .planner import StepPlanner
from .se2 import pose_global
from .step import Pose2, Side, Step, other


@dataclass(frozen=True)
class FrontWalkKick:
    """The front walk-kick's steps (m, s; the authors' periods and ZMP shift, the offsets fitted:
    see the module). ``kick_height`` the
    kick step's foot lift (m; ``None``: the walk's step height), ``strike_phase`` the
    single-support phase at which the foot meets the ball at its peak speed."""

    support_period: float = 0.30
    support_ahead: float = 0.06
    kick_period: float = 0.40
    kick_height: float | None = 0.03
    support_mod: tuple[float, float] = (0.02, 0.02)
    strike_ahead: float = 0.06
    land_ahead: float = 0.04
    after_ahead: float = 0.03
    strike_phase: float = 0.6


def _ahead(planner: StepPlanner, foot: ArrayLike, side: Side, x: float) -> Pose2:
    """The pose of foot ``side``'s partner ``x`` m ahead of ``foot`` at the walk's separation."""
    sign = 1.0 if other(side) == "left" else -1.0
    p = pose_global((x, sign * 2.0 * planner.spec.foot_y_m, 0.0), foot)
    return (float(p[0]), float(p[1]), float(p[2]))


def front_kick_steps(
    planner: StepPlanner,
    kick_foot: Side,
    left: ArrayLike,
    right: ArrayLike,
    torso: ArrayLike,
    kick: FrontWalkKick | None = None,
    support_target: Pose2 | None = None,
) -> list[Step]:
    """The three steps of a front walk-kick with ``kick_foot``, from feet ``left``, ``right``
    and torso point ``torso`` (planar poses): the first stands on ``kick_foot``.
    ``support_target``: where the support step puts the other foot (online alignment);
    ``None``: ``support_ahead`` in front of the kick foot."""
    k = kick or FrontWalkKick()
    feet = {"left": np.asarray(left, dtype=float), "right": np.asarray(right, dtype=float)}
    standing = other(kick_foot)
    steps = []
    # 1. support step: on the kick foot, the other foot lands ahead of it
    target = support_target or _ahead(planner, feet[kick_foot], kick_foot, k.support_ahead)
    s1 = planner.step_to(
        kick_foot, feet["left"], feet["right"], torso, target,
        period=k.support_period, kind="kick_support",
    )  # fmt: skip
    steps.append(s1)
    feet[standing] = np.asarray(target)
    # 2. kick step: on the other foot, the kick foot strikes at `via` and lands ahead
    via = _ahead(planner, feet[standing], standing, k.strike_ahead)
    land = _ahead(planner, feet[standing], standing, k.land_ahead)
    s2 = planner.step_to(
        standing, feet["left"], feet["right"], s1.torso_end, land,
        period=k.kick_period, step_height=k.kick_height, kind="kick",
        support_mod=k.support_mod, via=via, strike_phase=k.strike_phase,
    )  # fmt: skip
    steps.append(s2)
    feet[kick_foot] = np.asarray(land)
    # 3. the other foot closes up
    target = _ahead(planner, feet[kick_foot], kick_foot, k.after_ahead)
    s3 = planner.step_to(
        kick_foot, feet["left"], feet["right"], s2.torso_end, target, kind="kick_after"
    )
    steps.append(s3)
    return steps
