"""A walk-kick file (format ``kick-designer.kick/2``) as the editor previews it: the walk
controller's play of its step sequence from a standing start, sampled like a generated kick.

:func:`walk_kick_preview` plays the file as :func:`designer.walk.kick_motion.walk_kick_motion`
does (the walk controller, open loop, the kick triggered at once, stepped until the kick's last
step has been played) and keeps, per control tick, the planned sole and torso poses beside the
joint targets, so that the editor's timeline, robot, plots and markers work on it as on an
element table: a :class:`~designer.motion.trajectory.Trajectory` whose "elements" are the steps
played (``start``, ``kick_support``, ``kick``, ``kick_after``...), its full-body COM (pinocchio) and
cart-table ZMP as :func:`designer.motion.trajectory.generate` computes them, plus the walk's own
plan: its analytic COM and reference ZMP (the trapezoid of paper eq. 3) and, per sample, the support
(double, or the foot in single support).

Frames and units: the stance frame of the standing start (origin on the ground between the
feet, x forward, y left, z up), m, rad, s from the start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from designer.cache import freeze
from designer.frames import FloatArray, IntArray, pose_to_transform
from designer.kick.io import Kick
from designer.motion.trajectory import Trajectory, center_of_mass
from designer.motion.zmp import cart_table_zmp
from designer.robot.platform import Robot
from designer.walk import WalkController
from designer.walk.align import STRIKE_DEPTH_M
from designer.walk.controller import joint_targets
from designer.walk.kick_motion import MAX_TICKS, WalkKickMotionError
from designer.walk.kick_spec import front_walk_kick
from designer.walk.sample import SUPPORTS, WalkPoses, concat_poses
from designer.walk.step import Step


@dataclass(frozen=True)
class WalkKickPreview:
    """The walk-kick's preview: ``traj`` its samples (``element`` = index into ``steps``,
    ``boundaries`` the steps' start times and the end, s); ``steps`` the steps played;
    ``support`` (n,) index into :data:`designer.walk.sample.SUPPORTS` (``double``, ``left``,
    ``right``); ``planned_com`` (n, 2) the walk's analytic COM and ``reference_zmp`` (n, 2) its
    ZMP reference, m; ``ball`` (3,) m where the kick step's foot meets the ball (centre), as
    ``play`` aims it (:mod:`designer.walk.align`)."""

    traj: Trajectory
    steps: tuple[Step, ...]
    support: IntArray
    planned_com: FloatArray
    reference_zmp: FloatArray
    ball: FloatArray

    def support_at(self, k: int) -> str:
        """The support of sample ``k``: ``double``, ``left`` or ``right``."""
        return SUPPORTS[int(self.support[k])]


def _ball(robot: Robot, kick: Kick, steps: tuple[Step, ...]) -> FloatArray:
    """The ball's centre where the kick step's foot strikes (its ``via`` pose, the toe
    ``STRIKE_DEPTH_M`` into the ball, as the aligner aims it); in front of the kick foot's
    start when the sequence has no strike."""
    r = robot.ball.diameter_m / 2
    toe = float(robot.foot_polygon(kick.kick_foot)[:, 0].max())
    via = next((s.via for s in steps if s.via is not None), None)
    if via is None:
        first = steps[0].foot_start(kick.kick_foot) if steps else (0.0, 0.0, 0.0)
        via = (first[0], first[1], first[2])
    reach = toe + r - STRIKE_DEPTH_M
    x = via[0] + reach * math.cos(via[2])
    y = via[1] + reach * math.sin(via[2])
    return np.array([x, y, r])


def walk_kick_preview(kick: Kick, robot: Robot) -> WalkKickPreview:
    """The walk-kick ``kick`` played by ``robot``'s walk controller from standing (see the
    module docstring; the same play as :func:`designer.walk.kick_motion.walk_kick_motion`, whose
    joint targets these are). :class:`~designer.walk.kick_motion.WalkKickMotionError` for a file
    without ``walk``; the walk's own errors (a platform without a walk) propagate."""
    if kick.walk is None:
        raise WalkKickMotionError(
            f"{kick.name}: not a walk-kick with a step sequence (format kick-designer.kick/2)"
        )
    walk = WalkController(robot, feedback=False)
    walk.kick(kick.kick_foot, front_walk_kick(kick.walk))
    samples: list[WalkPoses] = []
    ts: list[float] = []
    seen_kick = False
    for _ in range(MAX_TICKS):
        ts.append(walk.time)
        walk.step()
        assert walk.last_poses is not None
        samples.append(walk.last_poses)
        seen_kick = seen_kick or walk.kicking
        if seen_kick and not walk.kicking:
            break
    poses = concat_poses(samples)
    t = np.asarray(ts)
    q, legs = joint_targets(robot, poses, walk.compensate)
    played = walk.queue.played()
    steps = tuple(p.step for p in played)
    starts = np.array([p.time for p in played])
    index = np.clip(np.searchsorted(starts, t + 1e-9, side="right") - 1, 0, len(starts) - 1)
    used = int(index.max()) + 1
    boundaries = np.append(starts[:used], t[-1])
    com = center_of_mass(robot, pose_to_transform(poses.torso), q)
    traj = Trajectory(
        rate=float(robot.control_rate),
        t=t,
        joint_names=robot.joint_names,
        q=q,
        left_foot=poses.left,
        torso=poses.torso,
        right_foot=poses.right,
        com=com,
        zmp=cart_table_zmp(t, com),
        element=index.astype(int),
        boundaries=boundaries,
        legs=legs,
    )
    return freeze(
        WalkKickPreview(
            traj=traj,
            steps=steps[:used],
            support=poses.support.astype(int),
            planned_com=poses.com,
            reference_zmp=poses.zmp,
            ball=_ball(robot, kick, steps),
        )
    )
