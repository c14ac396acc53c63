"""The balance rule of a ``preview`` kick file: its preview COM over the support polygon.

A preview kick is balanced dynamically by the ZMP preview sub-controller, not statically (its
first single-support element starts with the COM between the feet), so the stationary rule (the
kinematic COM inside the support polygon) does not apply. Instead the kick is played standing,
in its stance frame, as :mod:`designer.preview.kick_plan` plays it from the walk: from rest over the
middle of the feet, after ``LEAD_S`` of double support in which the preview controller may
shift the COM ahead of the first single support (in the walk, the step before the kick does
that: from rest, a single support from the first instant cannot be balanced), the ZMP
reference at each element's support polygon centre, and back to rest
over the last element's centre (equation 15's boundary terms, with the reference held there for
the preview horizon). Errors:

- the preview **COM** leaves the polygon of both soles (the support polygon of the stance,
  in which all the kick's COM motion must stay), at any sample;
- the preview **ZMP** (the cart-table ZMP of the planned COM, what the sub-controller asks of
  the ground) leaves the element's support polygon in a single-support element, apart from its
  first and last ``designer.preview.kick_plan.RAMP_S`` (lift-off and touch-down, where the reference
  ramps from and the controller's preview already leaves towards the next polygon, as the
  walk's ZMP trapezoid does in its double-support phases).

Margins m in the stance frame; times s from the kick's start.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import KickDesignerError, Problem
from ..frames import FloatArray
from ..kick.io import Kick
from ..kick.playable import walk_refusal
from ..motion.trajectory import Trajectory
from ..preview.boundary import solve_boundary
from ..preview.control import PreviewParams, PreviewRun
from ..preview.kick_plan import PREVIEW_S, RAMP_S, PreviewKickError, kick_samples, kick_support
from ..preview.standing_motion import kick_part, preview_kick_motion
from ..robot.platform import Robot
from ..walk.analytic_zmp import ComState
from ..walk.queue import Handover
from .support_polygon import polygon_margin, support_polygon
from .trajectory_checks import check_collisions, check_coupling, check_reach, check_speed

LEAD_S = 0.5
"""Double support (s) before the kick in the standing check, the reference at the feet's middle."""


def standing_preview(kick: Kick, robot: Robot, traj: Trajectory) -> tuple[PreviewRun, int]:
    """The preview COM of ``kick`` played standing in its stance frame (``traj`` generated at
    the control rate): the run (the kick's samples start at sample ``lead``) and ``lead``."""
    dt = 1.0 / robot.control_rate
    tau = robot.spec.walk.t_zmp_s
    left, right = traj.left_foot[0], traj.right_foot[0]
    mid = 0.5 * (left[:2] + right[:2])
    rest = ComState(position=mid, velocity=np.zeros(2), acceleration=np.zeros(2), zmp=mid)
    start = Handover(
        time=0.0,
        state=rest,
        left=(float(left[0]), float(left[1]), float(left[5])),
        right=(float(right[0]), float(right[1]), float(right[5])),
        torso_yaw=0.0,
        last_support=kick.kick_foot,
    )
    samples = kick_samples(kick, robot, start, traj)
    n = samples.n
    hold = max(2, round(PREVIEW_S / dt))
    lead = round(LEAD_S / dt)
    end = samples.reference[-1]
    reference = np.concatenate(
        [np.repeat(mid[None], lead, axis=0), samples.reference, np.repeat(end[None], hold, axis=0)]
    )
    goal = np.stack([end, np.zeros(2), np.zeros(2)])
    state = np.stack([mid, np.zeros(2), np.zeros(2)])
    params = PreviewParams(dt, tau, max(1, round(PREVIEW_S / dt)))
    return solve_boundary(params, reference, state, lead + n, goal), lead


def check_preview_balance(
    kick: Kick, robot: Robot, traj: Trajectory
) -> tuple[list[Problem], float | None, float | None]:
    """The errors of the module's rule for a ``preview`` kick, with the least COM margin in the
    feet's polygon and the least ZMP margin in single support (m; ``None`` when not computed).
    ``traj`` must be generated at the platform's control rate (else nothing is checked)."""
    if abs(traj.rate - robot.control_rate) > 1e-9:
        return [], None, None
    try:
        kick_support(kick)
    except PreviewKickError as exc:
        return [Problem("elements", str(exc))], None, None
    if robot.spec.walk.t_zmp_s <= 0:
        return [], None, None
    run, lead = standing_preview(kick, robot, traj)
    dt = 1.0 / robot.control_rate
    n = round(kick.duration / dt)
    idx = np.minimum(np.arange(n), len(traj.t) - 1)
    zmp: FloatArray = np.asarray(run.zmp[lead : lead + n])
    both = support_polygon(robot, "double", traj.left_foot[0], traj.right_foot[0])
    com_margin = polygon_margin(both, np.asarray(run.state[: lead + n, 0]))
    errors: list[Problem] = []
    k = int(np.argmin(com_margin))
    e = int(traj.element[idx[max(k - lead, 0)]])
    if com_margin[k] < 0:
        errors.append(
            Problem(
                f"elements[{e}].duration",
                f"preview centre of mass {-com_margin[k]:.3f} m outside the feet's support"
                f" polygon (t={(k - lead) * dt:.2f} s): the preview sub-controller cannot"
                f" balance it",
                element=e,
            )
        )
    ramp = max(1, round(RAMP_S / dt))
    zmp_min: float | None = None
    for i, element in enumerate(kick.elements):
        rows = np.flatnonzero(traj.element[idx] == i)
        if element.support == "double" or len(rows) <= 2 * ramp:
            continue
        rows = rows[ramp:-ramp]
        last = rows[-1]
        poly = support_polygon(robot, element.support, traj.left_foot[last], traj.right_foot[last])
        m = polygon_margin(poly, zmp[rows])
        j = int(np.argmin(m))
        zmp_min = float(m[j]) if zmp_min is None else min(zmp_min, float(m[j]))
        if m[j] < 0:
            errors.append(
                Problem(
                    f"elements[{i}].duration",
                    f"preview ZMP {-m[j]:.3f} m outside the support polygon ({element.support}"
                    f" support, t={rows[j] * dt:.2f} s): the preview sub-controller cannot keep"
                    f" it there",
                    element=i,
                )
            )
    return errors, float(com_margin.min()), zmp_min


def check_preview_motion(kick: Kick, robot: Robot) -> tuple[list[Problem], list[Problem]]:
    """(errors, warnings) of the preview kick along what the hybrid controller plays from
    standing (:func:`designer.preview.standing_motion.preview_kick_motion`, the kick's samples):
    reach and joint limits, coupled joints and the legs apart are errors, joint speeds beyond the
    servos' no-load speeds warnings. A preview kick's feet are the file's relative to the
    support foot and its torso the walk's posture plus the file's change from the stance, so
    these are checked on that motion, not on the element table (whose torso stands at the
    platform's stance height)."""
    refusal = walk_refusal(robot)
    if refusal is not None:
        return [Problem("robot", refusal)], []
    try:
        kick_support(kick)  # else check_preview_balance names the problem
    except PreviewKickError:
        return [], []
    try:
        motion = kick_part(preview_kick_motion(kick, robot))
    except KickDesignerError as exc:
        return [Problem("elements", str(exc))], []
    reach = check_reach(robot, motion)
    errors = [p for p in reach if p.severity == "error"]
    warnings = [p for p in reach if p.severity == "warning"]
    errors += check_coupling(robot, motion)
    # the swing is meant to be as fast as the servos go: they saturate there, and the
    # simulation plays what they reach (as for a walk-kick's strike)
    warnings += [replace(p, severity="warning") for p in check_speed(robot, motion)]
    errors += check_collisions(robot, motion)
    return errors, warnings
