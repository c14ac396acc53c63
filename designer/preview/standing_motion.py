"""A preview kick's motion without a simulator: the hybrid controller's joint targets from a
standing start, what ``export`` writes for a kick file of type ``preview``.

:func:`preview_kick_motion` resets :class:`~designer.preview.hybrid.HybridController` standing
in the stance frame, triggers the file's kick at once (the walk starts in place, the kick takes
over at the end of the first walk step on the kick foot) and steps it open loop (no sensors)
until the walk has taken the COM back and played ``AFTER_STEPS`` steps after the kick, then stops
the walk and plays on until the robot stands. Its samples are a
:class:`~designer.motion.trajectory.Trajectory` at the platform's control rate, like a stationary
kick's (:func:`designer.motion.trajectory.generate`), so that
:func:`designer.tools.export.export_bytes` writes it in every format: ``q`` the controller's joint
targets (rad, model order; the walk's hip roll compensation included), the feet and torso poses (m,
rad) in the stance frame at the reset, ``com`` the planned COM (x, y of the walk's or the preview's
COM; z the cart-table height ``t_zmp² · g``), ``zmp`` the planned ZMP, ``element`` the kick element
played (-1 while walking), ``boundaries`` the kick's element start times and end on the trajectory's
clock.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..cache import readonly
from ..errors import KickDesignerError
from ..kick.io import Kick
from ..motion.trajectory import Trajectory
from ..robot.platform import Robot
from ..walk.controller import joint_targets
from ..walk.sample import WalkPoses, concat_poses
from .hybrid import HybridController

AFTER_STEPS = 2
"""Walk steps played after the kick before the walk is stopped."""
MAX_TICKS = 3000
"""Control ticks a preview kick may take from standing (30 s at 100 Hz: far beyond it)."""
GRAVITY = 9.81


class PreviewMotionError(KickDesignerError):
    """The hybrid controller did not finish the kick from standing (the message says why)."""


def preview_kick_motion(kick: Kick, robot: Robot) -> Trajectory:
    """The preview kick ``kick`` played by ``robot``'s hybrid controller from standing, as a
    trajectory at the control rate (see the module docstring). Raises
    :class:`designer.preview.kick_plan.PreviewKickError` for a kick the controller refuses and
    :class:`PreviewMotionError` if it has not finished within ``MAX_TICKS``."""
    h = HybridController(robot, feedback=False)
    h.reset()
    h.preview_kick(kick)
    q: list[np.ndarray] = []
    poses: list[WalkPoses] = []
    after = None
    stopped = False
    for _ in range(MAX_TICKS):
        out = h.step()
        assert h.last_poses is not None
        q.append(out)
        poses.append(h.last_poses)
        plan = h.plan
        if plan is not None and not h.kicking and after is None:
            after = len(h.queue.played())
        if after is not None and not stopped and len(h.queue.played()) >= after + AFTER_STEPS:
            h.stop()
            stopped = True
        if stopped and not h.active and h.current() is None:
            break
    else:
        raise PreviewMotionError(
            f"{kick.name}: the hybrid controller had not finished the kick after {MAX_TICKS}"
            " control ticks from standing"
        )
    plan = h.plan
    assert plan is not None
    all_poses = concat_poses(poses)
    _, legs = joint_targets(robot, all_poses, h.compensate)
    dt = 1.0 / robot.control_rate
    n = len(q)
    t = np.arange(n) * dt
    height = robot.spec.walk.t_zmp_s**2 * GRAVITY
    com = np.column_stack([all_poses.com, np.full(n, height)])
    edges = np.concatenate([[0.0], np.cumsum([e.duration for e in kick.elements])])
    boundaries = plan.start.time + edges
    k = np.rint((t - plan.start.time) / dt).astype(int)
    inside = (k >= 0) & (k < plan.switch)
    element = np.full(n, -1, dtype=int)
    element[inside] = plan.samples.element[k[inside]]
    return Trajectory(
        rate=float(robot.control_rate),
        t=readonly(t),
        joint_names=tuple(robot.joint_names),
        q=readonly(np.asarray(q)),
        left_foot=readonly(all_poses.left),
        torso=readonly(all_poses.torso),
        right_foot=readonly(all_poses.right),
        com=readonly(com),
        zmp=readonly(np.asarray(all_poses.zmp)),
        element=readonly(element),
        boundaries=readonly(boundaries),
        legs=legs,
    )


def kick_part(motion: Trajectory) -> Trajectory:
    """The samples of ``motion`` (a :func:`preview_kick_motion`) inside the kick (``element``
    ≥ 0): what the file's elements make the hybrid controller play, for validation."""
    rows = np.flatnonzero(np.asarray(motion.element) >= 0)

    def cut(a: np.ndarray | None) -> np.ndarray | None:
        return None if a is None else readonly(np.asarray(a)[rows])

    legs = {
        side: replace(
            sol,
            q=readonly(np.asarray(sol.q)[rows]),
            needed=readonly(np.asarray(sol.needed)[rows]),
            reachable=readonly(np.asarray(sol.reachable)[rows]),
            error_m=cut(sol.error_m),
            error_rad=cut(sol.error_rad),
        )
        for side, sol in motion.legs.items()
    }
    return replace(
        motion,
        t=readonly(np.asarray(motion.t)[rows]),
        q=readonly(np.asarray(motion.q)[rows]),
        left_foot=readonly(np.asarray(motion.left_foot)[rows]),
        torso=readonly(np.asarray(motion.torso)[rows]),
        right_foot=readonly(np.asarray(motion.right_foot)[rows]),
        com=readonly(np.asarray(motion.com)[rows]),
        zmp=readonly(np.asarray(motion.zmp)[rows]),
        element=readonly(np.asarray(motion.element)[rows]),
        legs=legs,
    )


def played_kick(kick: Kick, robot: Robot) -> Trajectory:
    """What the hybrid controller plays of ``kick``'s elements from standing (:func:`kick_part`
    of :func:`preview_kick_motion`) on the element table's clock: time 0 at the kick's first
    element, ``boundaries`` the elements' start times and the kick's end (s); poses in the
    stance frame at the reset (m, rad). A preview file's element poses are the walk's posture
    plus a change, relative to the support foot (:mod:`designer.preview.kick_plan`), so the table
    itself, solved at the platform's stance height, is no posture the robot takes (darwin_op's
    torso 0.314 m over the ground is beyond its legs' reach): this is what the editor shows."""
    part = kick_part(preview_kick_motion(kick, robot))
    t0 = float(part.t[0])
    return replace(
        part,
        t=readonly(np.asarray(part.t) - t0),
        boundaries=readonly(np.asarray(part.boundaries) - float(part.boundaries[0])),
    )
