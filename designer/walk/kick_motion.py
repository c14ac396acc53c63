"""A walk-kick file's motion without a simulator: the walk controller's joint targets from a
standing start, and the checks ``validate`` runs on them.

:func:`walk_kick_motion` starts :class:`~designer.walk.WalkController` standing in the stance
frame, triggers the file's kick at once and steps it open loop (no sensors) until the kick's
last step has been played: the start step, at most one normal step, the support, kick and
close-up steps. That joint trajectory (rad, model joint order, at the control rate) is what
``export`` writes for a walk-kick and what :func:`check_walk_kick` checks: every sample within
the legs' reach and joint limits, joint speeds within the servos' no-load speeds, each step's
swing foot (and the kick foot at the strike) within the walk's stance limits (``[walk]``
``stance_limit_x_m`` ahead, ``stance_limit_y_m`` apart) along the sequence, front or side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import KickDesignerError, Problem
from ..frames import FloatArray
from ..kick.io import Kick
from ..robot.platform import Robot
from ..robot.servo_line import joint_speed_limits
from . import WalkController
from .controller import joint_targets
from .kick_spec import front_walk_kick
from .se2 import pose_relative
from .step import Step

MAX_TICKS = 5000
"""Control ticks a walk-kick may take from standing (far beyond the five steps it needs)."""


class WalkKickMotionError(KickDesignerError):
    """The file is not a walk-kick with a step sequence (format 2)."""


@dataclass(frozen=True)
class WalkKickMotion:
    """Joint targets ``q`` (n, nj) rad at times ``t`` (n,) s from a standing start, the
    ``reachable`` (n,) flag of the legs' IK, ``beyond`` (n,) m how far the farther leg's target
    lies beyond the leg's length (negative within it), the kick's ``steps`` and their start
    times (s)."""

    t: FloatArray
    q: FloatArray
    reachable: np.ndarray
    steps: tuple[Step, ...]
    step_times: tuple[float, ...]
    beyond: FloatArray


def walk_kick_motion(kick: Kick, robot: Robot) -> WalkKickMotion:
    """The walk-kick ``kick`` played by the walk controller of ``robot`` from standing (see the
    module docstring); :class:`WalkKickMotionError` for a file without ``walk``."""
    if kick.walk is None:
        raise WalkKickMotionError(
            f"{kick.name}: not a walk-kick with a step sequence (format kick-designer.kick/2)"
        )
    walk = WalkController(robot, feedback=False)
    walk.kick(kick.kick_foot, front_walk_kick(kick.walk))
    ts, qs, ok, beyond = [], [], [], []
    seen_kick = False
    for _ in range(MAX_TICKS):
        t = walk.time
        walk.step()
        assert walk.last_poses is not None
        q, legs = joint_targets(robot, walk.last_poses, walk.compensate)
        ts.append(t)
        qs.append(q[0])
        ok.append(bool(all(sol.reachable[0] for sol in legs.values())))
        beyond.append(max(float(sol.needed[0]) - sol.reach for sol in legs.values()))
        seen_kick = seen_kick or walk.kicking
        if seen_kick and not walk.kicking:
            break
    played = walk.queue.played()
    return WalkKickMotion(
        t=np.asarray(ts),
        q=np.asarray(qs),
        reachable=np.asarray(ok),
        steps=tuple(p.step for p in played),
        step_times=tuple(float(p.time) for p in played),
        beyond=np.asarray(beyond),
    )


_STEP_PATHS = {
    "kick_support": "walk.support_step.ahead",
    "kick": "walk.kick_step.swing.land_ahead",
    "kick_after": "walk.close_step.ahead",
}
_PERIOD_PATHS = {
    "kick_support": "walk.support_step.period",
    "kick": "walk.kick_step.period",
    "kick_after": "walk.close_step.ahead",  # the close-up step runs at the walk's period
}
"""The file's field a speed warning names for a peak in each kind of step (steps of the walk
itself, before and after the sequence, name ``walk``)."""
_OUT_PATHS = {
    "kick_support": "walk.support_step.out",
    "kick": "walk.kick_step.swing.land_out",
    "kick_after": "walk.close_step.ahead",
}


def _step_at(motion: WalkKickMotion, t: float) -> int:
    """The index of the step of ``motion`` playing at ``t`` (s from standing)."""
    return max(0, int(np.searchsorted(motion.step_times, t, side="right")) - 1)


def _reach_problems(motion: WalkKickMotion, robot: Robot, straighten: bool) -> list[Problem]:
    """Problems of ``motion``: the first sample the IK cannot reach (with ``straighten``, format
    3 ``beyond_reach``, a warning naming the shortfall when every such target only lies beyond
    the leg's length: the leg straightens toward it), each joint beyond its limits (its worst
    value, degrees)."""
    problems: list[Problem] = []
    if not motion.reachable.all():
        bad = ~motion.reachable
        s = int(np.flatnonzero(bad)[0])
        if straighten and bool((motion.beyond[bad] > 0).all()):
            worst = int(np.flatnonzero(bad)[np.argmax(motion.beyond[bad])])
            problems.append(
                Problem(
                    "walk",
                    f"beyond {robot.id}'s reach by up to {motion.beyond[worst]:.3f} m (at "
                    f"t={motion.t[worst]:.2f} s from standing, first at t={motion.t[s]:.2f} s):"
                    " the leg straightens toward the target (beyond_reach 'straighten')",
                    severity="warning",
                )
            )
        else:
            path, step = _step_field(motion, s)
            problems.append(
                Problem(
                    path,
                    f"unreachable for {robot.id} at t={motion.t[s]:.2f} s from standing (the "
                    f"{step})",
                )
            )
    for j, name in enumerate(robot.joint_names):
        col = motion.q[:, j]
        lo, hi = robot.lower[j], robot.upper[j]
        if col.min() < lo - 1e-9 or col.max() > hi + 1e-9:
            s = int(col.argmin() if col.min() < lo - 1e-9 else col.argmax())
            path, step = _step_field(motion, s)
            problems.append(
                Problem(
                    path,
                    f"joint {name} would reach {np.degrees(col[s]):.1f}° at t={motion.t[s]:.2f} s"
                    f" from standing (the {step}), its limit is "
                    f"[{np.degrees(lo):.1f}, {np.degrees(hi):.1f}]°",
                )
            )
    return problems


def _step_field(motion: WalkKickMotion, s: int) -> tuple[str, str]:
    """The file's fields that shape the step playing at sample ``s`` (``walk`` for the walk's
    own steps) and the step's name."""
    step = motion.steps[_step_at(motion, float(motion.t[s]))]
    return _STEP_GROUPS.get(step.kind, "walk"), step.name


_STEP_GROUPS = {
    "kick_support": "walk.support_step",
    "kick": "walk.kick_step.swing",
    "kick_after": "walk.close_step",
}
"""The file's fields (a group) that shape each kind of step of the sequence."""


def _speed_warnings(motion: WalkKickMotion, robot: Robot) -> list[Problem]:
    """A warning per joint whose target turns faster than its servo's no-load speed (rad/s),
    at its fastest sample, naming the step."""
    warnings: list[Problem] = []
    if len(motion.t) <= 1:
        return warnings
    limits = joint_speed_limits(robot)  # the DC servo's, as check_speed judges a table's
    speed = np.abs(np.diff(motion.q, axis=0)) / np.diff(motion.t)[:, None]
    for j, name in enumerate(robot.joint_names):
        top = float(speed[:, j].max())
        if top > limits[j] * (1 + 1e-6):
            s = int(speed[:, j].argmax())
            step = motion.steps[_step_at(motion, float(motion.t[s]))]
            warnings.append(
                Problem(
                    _PERIOD_PATHS.get(step.kind, "walk"),
                    f"joint {name}'s target turns at {top:.2f} rad/s at t={motion.t[s]:.2f} s"
                    f" from standing (the {step.name}), over its servo's no-load speed"
                    f" of {limits[j]:.2f} rad/s: the servo lags its target there",
                    severity="warning",
                )
            )
    return warnings


def _stance_problems(step: Step, robot: Robot) -> list[Problem]:
    """Errors of a walk-kick's support, kick or close-up ``step`` (others pass): its swing
    foot's landing and its strike point beyond the platform's stance limits (m, relative to
    the support foot)."""
    path = _STEP_PATHS.get(step.kind)
    if path is None:
        return []
    problems: list[Problem] = []
    sp = robot.spec.walk
    base = step.foot_end(step.support)
    rel = pose_relative(step.foot_end(step.swing), base)
    lo_x, hi_x = sp.stance_limit_x_m
    if not lo_x - 1e-9 <= rel[0] <= hi_x + 1e-9:
        problems.append(
            Problem(
                path,
                f"the {step.kind} step puts the {step.swing} foot {rel[0]:.3f} m ahead of the"
                f" {step.support} foot: {robot.id}'s stance_limit_x_m is [{lo_x}, {hi_x}] m",
            )
        )
    sign = 1.0 if step.swing == "left" else -1.0
    lo_y, hi_y = sp.stance_limit_y_m
    apart = sign * float(rel[1])
    if not lo_y - 1e-9 <= apart <= hi_y + 1e-9:
        problems.append(
            Problem(
                _OUT_PATHS[step.kind],
                f"the {step.kind} step puts the feet {apart:.3f} m apart: {robot.id}'s "
                f"stance_limit_y_m is [{lo_y}, {hi_y}] m",
            )
        )
    if step.via is None:
        return problems
    via = pose_relative(step.via, base)
    if not lo_x - 1e-9 <= via[0] <= hi_x + 1e-9:
        problems.append(
            Problem(
                "walk.kick_step.swing.strike_ahead",
                f"the strike point {via[0]:.3f} m ahead of the {step.support} foot: "
                f"{robot.id}'s stance_limit_x_m is [{lo_x}, {hi_x}] m",
            )
        )
    apart = sign * float(via[1])
    if not lo_y - 1e-9 <= apart <= hi_y + 1e-9:
        problems.append(
            Problem(
                "walk.kick_step.swing.strike_out",
                f"the strike point {apart:.3f} m beside the {step.support} foot: "
                f"{robot.id}'s stance_limit_y_m is [{lo_y}, {hi_y}] m",
            )
        )
    return problems


def check_walk_kick(
    kick: Kick, robot: Robot
) -> tuple[list[Problem], list[Problem], WalkKickMotion]:
    """(errors, warnings, motion) of the walk-kick ``kick`` on ``robot``: errors for reach and
    joint limits along the whole sequence and the steps' stance limits; a joint target turning
    faster than its servo's no-load speed (at the supply voltage, as
    :func:`designer.validate.trajectory_checks.check_speed` judges an element table's:
    :func:`designer.robot.servo_line.joint_speed_limits`) is a warning (the strike is meant to be as
    fast as the servos go: they saturate, and ``play`` simulates what they reach). Each names
    its field, value and rule."""
    motion = walk_kick_motion(kick, robot)
    reach = _reach_problems(motion, robot, kick.beyond_reach == "straighten")
    problems = [p for p in reach if p.severity == "error"]
    warnings = [p for p in reach if p.severity == "warning"] + _speed_warnings(motion, robot)
    stance = [p for step in motion.steps for p in _stance_problems(step, robot)]
    if kick.stance_limits == "warning":  # format 3: the authors' walk does not clamp these
        warnings += [
            Problem(p.path, f"{p.message} (stance_limits 'warning')", severity="warning")
            for p in stance
        ]
    else:
        problems += stance
    return problems, warnings, motion
