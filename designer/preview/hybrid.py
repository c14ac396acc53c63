"""The hybrid controller (paper section V): the analytic walk with the ZMP preview kick.

:class:`HybridController` has the other controllers' shape: :meth:`~HybridController.reset`,
then :meth:`~HybridController.step` once every ``1 / control_rate`` s, which returns the joint
targets (rad, ``robot.joint_names`` order); no simulator inside. It walks with a
:class:`~designer.walk.WalkController` (its commands pass through: :meth:`set_command`,
:meth:`start`, :meth:`stop`). :meth:`~HybridController.preview_kick` triggers a kick file of type
``preview``: at the end of the next walk step on the kick foot (so that the kick stands on the
other foot) the walk hands its COM over (eq. 13) to the ZMP preview sub-controller, which plays
the kick's long step (:func:`designer.preview.kick_plan.plan_preview_kick`: feet from the file's
elements, ZMP reference at the support polygon's centre, equation 15 towards the walk's state)
and hands the COM back (eq. 14) to the walk, which walks on at its command, all without
stopping. The plan is made when the walk hands over (one tick of a few ms), and once more
if the caller moves its strike (:meth:`~HybridController.aim_strike`: the ball seen from the
landed support foot, before the wind-up); the kick's
ticks then only index it and add the walk's gyro feedback and, from the strike on, the torso's
posture feedback (:mod:`designer.preview.posture`), which goes on into the walk, faded out over
its first two resumed steps.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from ..feedback.protocol import SensorSample
from ..frames import FloatArray
from ..kick.io import Kick
from ..motion.trajectory import Trajectory, generate
from ..preview.handover import walk_jerk
from ..preview.kick_plan import (
    PreviewKickError,
    PreviewKickPlan,
    aim_strike,
    kick_support,
    plan_preview_kick,
    strike_element,
)
from ..robot.platform import Robot
from ..walk import WalkController
from ..walk.kick_steps import FrontWalkKick
from ..walk.queue import Played, StepQueue
from ..walk.sample import SUPPORTS, WalkPoses
from ..walk.se2 import wrap
from ..walk.step import Pose2, Side, Step
from .posture import PostureFeedback

Mode = Literal["walk", "handing_over", "preview"]


class HybridController:
    """Walks ``robot`` and plays preview kicks in the walk (see the module). ``compensate``,
    ``com_match``, ``feedback``: the walk's options (:class:`~designer.walk.WalkController`);
    the hip roll compensation and the gyro feedback apply to the kick too."""

    def __init__(
        self,
        robot: Robot,
        compensate: bool = True,
        com_match: bool = False,
        feedback: bool = True,
    ) -> None:
        self.robot = robot
        self.walk = WalkController(robot, compensate, com_match, feedback)
        self.posture = PostureFeedback(robot) if feedback else None
        self.compensate = compensate
        self.dt = self.walk.dt
        self.reset()

    # --- the walk's interface -------------------------------------------------------------
    def reset(self, origin: ArrayLike = (0.0, 0.0, 0.0), command: ArrayLike = (0, 0, 0)) -> None:
        """Stand still in the walk's stance about planar pose ``origin`` (m, m, rad)."""
        self.walk.reset(origin, command)
        self.mode: Mode = "walk"
        self._kick: Kick | None = None
        self._trajectory: Trajectory | None = None
        self.plan: PreviewKickPlan | None = None
        self.plans: list[PreviewKickPlan] = []
        self._k = 0
        self._fade: tuple[float, float] | None = None  # the posture's fade: start, length (s)
        self.last_poses: WalkPoses | None = None
        if self.posture is not None:
            self.posture.reset()

    def set_command(self, vx: float, vy: float, vyaw: float) -> None:
        self.walk.set_command(vx, vy, vyaw)

    def start(self) -> None:
        self.walk.start()

    def stop(self) -> None:
        self.walk.stop()

    def kick(
        self, foot: Side, kick: FrontWalkKick | None = None, support_target: Pose2 | None = None
    ) -> None:
        """The walk's own front walk-kick (paper IV), unchanged: see
        :meth:`designer.walk.WalkController.kick`."""
        self.walk.kick(foot, kick, support_target)

    @property
    def queue(self) -> StepQueue:
        """The walk's step queue."""
        return self.walk.queue

    @property
    def active(self) -> bool:
        return self.walk.active or self.mode != "walk"

    def poses(self) -> WalkPoses:
        """Sole and torso poses now (one sample), the walk's or the kick's."""
        if self.mode == "preview" and self.plan is not None:
            return _sample(self.plan.poses, min(self._k, self.plan.switch - 1))
        return self.walk.poses()

    def current(self) -> Played | None:
        return self.walk.current() if self.mode == "walk" else None

    @property
    def time(self) -> float:
        """Controller time, s since :meth:`reset` (the walk's clock)."""
        if self.mode == "preview" and self.plan is not None:
            return self.plan.start.time + self._k * self.dt
        return self.walk.time

    # --- the preview kick -----------------------------------------------------------------
    def preview_kick(self, kick: Kick, trajectory: Trajectory | None = None) -> None:
        """Trigger ``kick`` (type ``preview``): it starts at the end of the next walk step on the
        kick foot (or the one after, when that step ends at this tick); the walk is started
        when standing. ``trajectory``: the kick generated at the control rate (default: here)."""
        if kick.type != "preview":
            raise PreviewKickError(f"type: {kick.type!r}: a preview kick has type 'preview'")
        if kick.robot != self.robot.id:
            raise PreviewKickError(f"robot: {kick.robot!r}: this controller drives {self.robot.id}")
        if self.kicking:
            raise PreviewKickError("kick: a preview kick is already under way")
        kick_support(kick)
        self._kick = kick
        self._trajectory = trajectory or generate(kick, self.robot, self.robot.control_rate)
        self.walk.start()

    @property
    def kicking(self) -> bool:
        """True from :meth:`preview_kick` until the walk has taken the COM back."""
        return self._kick is not None or self.mode != "walk"

    def strike_step(self) -> Step | None:
        """The planned kick's strike as a step with ``via`` (the kick foot's planar pose where
        it meets the ball), once planned; ``None`` before."""
        return self.plan.strike_step() if self.plan is not None and self.kicking else None

    def aim_strike(self, offset: ArrayLike) -> bool:
        """Move the planned kick's strike by ``offset`` (2,; m forward, m left in its support
        sole's frame; :func:`designer.preview.kick_plan.aim_strike`): the ball seen from the
        landed support foot lies that far from where the plan meets it. Only before the kick
        foot starts toward the strike (the element before the strike element); True if the
        plan was made again."""
        plan = self.plan
        if plan is None or self.mode == "walk" or self._trajectory is None:
            return False
        traj = self._trajectory
        rise = float(traj.boundaries[max(strike_element(plan.kick) - 1, 0)])
        if self.mode == "preview" and self._k * self.dt >= rise:
            return False
        self.plan = aim_strike(
            plan, self.robot, offset, compensate=self.compensate, trajectory=traj
        )
        self.plans[-1] = self.plan
        return True

    def _try_hand_over(self) -> None:
        kick = self._kick
        walk = self.walk
        current = walk.queue.current
        if kick is None or current is None or current.step.kind != "walk":
            return
        if current.step.support != kick.kick_foot:
            return
        t_end = current.time + current.step.period
        if t_end - walk.time < 1e-9:
            return  # ends now: too late to plan for it
        handover = walk.hand_over()
        jerk = walk_jerk(handover.state, list(current.segment.n), walk.spec.t_zmp_s)
        self.plan = plan_preview_kick(
            kick,
            self.robot,
            handover,
            walk.planner,
            list(walk.velocity),
            jerk,
            compensate=self.compensate,
            trajectory=self._trajectory,
        )
        self.plans.append(self.plan)
        self._kick = None  # the trajectory stays: aim_strike plans with it
        self.mode = "handing_over"

    def step(self, sensors: SensorSample | None = None) -> FloatArray:
        """One control tick: the joint targets (nj,) rad for now, then time moves on by ``dt``.
        ``sensors`` (``gyro`` rad/s, IMU frame) feed the walk's gyro feedback, in the kick too."""
        if self.mode == "walk" and self._kick is not None:
            self._try_hand_over()
        if sensors is not None and self.posture is not None:
            self.posture.observe(sensors)
        plan = self.plan
        # the first tick at or after the handover (a step's end falls between two ticks when
        # the step period is not a whole number of control periods: op3's 0.30 s at 8 ms)
        at_switch = plan is not None and self.walk.time >= plan.start.time - 1e-9
        if self.mode == "handing_over" and at_switch:
            self.mode = "preview"
            self._k = 0
        if self.mode == "preview" and plan is not None:
            if self._k >= plan.switch:
                steps = plan.resume_steps[:2]
                self.walk.resume(plan.finish, steps, plan.velocity)
                self.mode = "walk"
                self._fade = (self.walk.time, sum(s.period for s in steps))
            else:
                return self._preview_step(plan, sensors)
        t = self.walk.time
        out = self.walk.step(sensors)
        self.last_poses = self.walk.last_poses
        if self._fade is not None:
            start, length = self._fade
            weight = 1.0 - (t - start) / length if length > 0 else 0.0
            if weight <= 0.0:
                self._fade = None
            elif sensors is not None and self.posture is not None and self.last_poses:
                out += self.posture.correction(self.last_poses, weight, self.compensate)
        return out

    def _preview_step(self, plan: PreviewKickPlan, sensors: SensorSample | None) -> FloatArray:
        k = self._k
        p = plan.poses
        self.last_poses = _sample(p, k)
        out = np.array(plan.q[k], dtype=float)
        fb = self.walk.feedback
        if sensors is not None and fb is not None and fb.enabled:
            code = int(p.support[k])
            support: Side | None = None if code == 0 else SUPPORTS[code]  # type: ignore[assignment]
            if support is None:
                yaw = float(wrap(0.5 * (p.left[k, 5] + p.right[k, 5]) - p.torso[k, 5]))
            else:
                foot = p.left if support == "left" else p.right
                yaw = float(wrap(foot[k, 5] - p.torso[k, 5]))
            fb.apply(out, sensors.gyro, yaw, support)
        if sensors is not None and self.posture is not None and k >= plan.samples.strike:
            out += self.posture.correction(self.last_poses, 1.0, self.compensate)
        self._k += 1
        return out


def _sample(p: WalkPoses, k: int) -> WalkPoses:
    """Sample ``k`` of ``p`` as one-sample poses."""
    return WalkPoses(
        t=p.t[k : k + 1],
        left=p.left[k : k + 1],
        torso=p.torso[k : k + 1],
        right=p.right[k : k + 1],
        com=p.com[k : k + 1],
        com_velocity=p.com_velocity[k : k + 1],
        zmp=p.zmp[k : k + 1],
        support=p.support[k : k + 1],
        single=p.single[k : k + 1],
        support_side=p.support_side[k : k + 1],
    )
