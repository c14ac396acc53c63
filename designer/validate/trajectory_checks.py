"""The checks of a generated trajectory that every kick type's rule shares
(:mod:`designer.validate.report`, :mod:`designer.validate.preview_rules`): reach and joint limits,
joints driven by one motor, joint speeds, and the legs apart. Each problem names the element's JSON
path, the bad value and the rule; angles in the messages are degrees, speeds rad/s."""

from __future__ import annotations

import math
import threading

import mujoco
import numpy as np

from ..cache import RobotCache, freeze, thread_scratch
from ..errors import CancelledError, Problem
from ..frames import BoolArray, FloatArray
from ..kick.io import MAX_DURATION_S, Kick
from ..motion.trajectory import Trajectory, generate
from ..robot.platform import Robot
from ..robot.servo_line import joint_speed_limits


def element_path(i: int, body: str | None = None) -> str:
    """The JSON path of element ``i`` of a kick file (of its ``body`` when given)."""
    return f"elements[{i}]" + (f".{body}" if body else "")


def joint_path(robot: Robot, i: int, name: str) -> str:
    """The JSON path a joint's problem in element ``i`` names: the foot of its leg for a leg
    joint (the IK drives it from that pose), else the element's ``joint_targets`` entry."""
    for side in ("left", "right"):
        if name in getattr(robot.spec.legs, side):
            return element_path(i, f"{side}_foot")
    return element_path(i, f"joint_targets.{name}")


def time_of(traj: Trajectory, sample: int) -> str:
    """``t=… s``: the time of ``sample`` of ``traj``, as problem messages give it."""
    return f"t={traj.t[sample]:.2f} s"


def _first_per_element(traj: Trajectory, mask: BoolArray) -> list[int]:
    """The first flagged sample of each element that has one."""
    samples = np.flatnonzero(mask)
    if samples.size == 0:
        return []
    _, first = np.unique(traj.element[samples], return_index=True)
    return [int(s) for s in samples[first]]


def _unreachable(robot: Robot, traj: Trajectory, side: str, straighten: bool) -> list[Problem]:
    """One problem per element where ``side``'s leg misses its target: an error, or with
    ``straighten`` (format 3 ``beyond_reach``) a warning naming the shortfall when the target
    only lies beyond the leg's length (the leg then points straight at it)."""
    sol = traj.legs[side]
    body = f"{side}_foot"
    problems = []
    for s in _first_per_element(traj, ~sol.reachable):
        i = int(traj.element[s])
        in_element = (traj.element == i) & ~sol.reachable
        worst = float(sol.needed[in_element].max())
        if worst > sol.reach and straighten:
            t = traj.t[in_element]
            problems.append(
                Problem(
                    element_path(i, body),
                    f"beyond {robot.id}'s reach by {worst - sol.reach:.3f} m (the leg would "
                    f"need {worst:.3f} m, its reach is {sol.reach:.3f} m, for {t[-1] - t[0]:.2f}"
                    f" s from t={t[0]:.2f} s): the leg straightens toward the target "
                    "(beyond_reach 'straighten')",
                    severity="warning",
                    element=i,
                )
            )
            continue
        if worst > sol.reach:
            rule = f"the leg would need {worst:.3f} m, its reach is {sol.reach:.3f} m"
        else:
            rule = f"no leg configuration reaches the pose ({time_of(traj, s)})"
        problems.append(
            Problem(element_path(i, body), f"unreachable for {robot.id}: {rule}", element=i)
        )
    return problems


def straightened(robot: Robot, traj: Trajectory) -> BoolArray:
    """Samples (n,) where a leg is only beyond its length: with ``beyond_reach`` 'straighten'
    its joint angles (the leg pointing at the target) are what is played."""
    out = np.ones(len(traj.t), dtype=bool)
    for sol in traj.legs.values():
        out &= sol.reachable | (sol.needed > sol.reach)
    return out


def check_reach(robot: Robot, traj: Trajectory, straighten: bool = False) -> list[Problem]:
    """Every sample reachable by both legs, within joint limits (and warnings of IK residuals).
    ``straighten``: a leg asked only beyond its length is a warning, and its straightened joint
    angles are held to the limits too."""
    problems = []
    for side in ("left", "right"):
        sol = traj.legs[side]
        body = f"{side}_foot"
        problems += _unreachable(robot, traj, side, straighten)
        if sol.error_rad is not None and sol.error_m is not None:
            off = sol.reachable & ((sol.error_rad > 1e-4) | (sol.error_m > 1e-6))
            for s in _first_per_element(traj, off):
                i = int(traj.element[s])
                sel = (traj.element == i) & sol.reachable
                problems.append(
                    Problem(
                        element_path(i, body),
                        f"met only within {sol.error_m[sel].max() * 1000:.2f} mm and "
                        f"{np.degrees(sol.error_rad[sel].max()):.2f}°: {robot.id}'s coupled hip "
                        f"joints cannot reach both feet exactly",
                        severity="warning",
                        element=i,
                    )
                )
    ok = (straightened(robot, traj) if straighten else traj.reachable)[:, None]
    low = (traj.q < robot.lower - 1e-9) & ok
    high = (traj.q > robot.upper + 1e-9) & ok
    for j, name in enumerate(robot.joint_names):
        bad = low[:, j] | high[:, j]
        for s in _first_per_element(traj, bad):
            i = int(traj.element[s])
            in_element = traj.element == i
            values = np.degrees(traj.q[in_element, j])
            worst = values.min() if low[in_element, j].any() else values.max()
            problems.append(
                Problem(
                    joint_path(robot, i, name),
                    f"joint {name} would reach {worst:.1f}°, its limit is "
                    f"[{np.degrees(robot.lower[j]):.1f}, {np.degrees(robot.upper[j]):.1f}]°",
                    element=i,
                )
            )
    return problems


def check_coupling(robot: Robot, traj: Trajectory) -> list[Problem]:
    """Joints driven by one motor (``legs.coupled``) hold the same angle at every sample."""
    problems = []
    for a, b in robot.spec.legs.coupled:
        ia, ib = robot.joint_names.index(a), robot.joint_names.index(b)
        apart = np.abs(traj.q[:, ia] - traj.q[:, ib]) > 1e-9
        for s in _first_per_element(traj, apart):
            i = int(traj.element[s])
            problems.append(
                Problem(
                    element_path(i),
                    f"joints {a} and {b} share one motor but would differ by "
                    f"{np.degrees(abs(traj.q[s, ia] - traj.q[s, ib])):.2f}° ({time_of(traj, s)})",
                    element=i,
                )
            )
    return problems


def joint_speeds(
    robot: Robot, traj: Trajectory, straighten: bool = False, jumps: BoolArray | None = None
) -> FloatArray:
    """Each joint's speed (n, nj), rad/s, at each sample of ``traj``; 0 next to a sample whose
    leg misses its target (reported by :func:`check_reach`: a stretched leg says nothing of
    speed; with ``straighten`` the straightened legs' speeds count) and at ``jumps`` (n,), where
    a ``step`` element sets its targets (their jump is :func:`check_steps`'s)."""
    speed = np.abs(np.gradient(traj.q, traj.t, axis=0))
    bad = ~(straightened(robot, traj) if straighten else traj.reachable)
    if jumps is not None:
        bad = bad | jumps
    speed[bad | np.roll(bad, 1) | np.roll(bad, -1)] = 0.0
    return speed


def kick_joint_speeds(kick: Kick, robot: Robot, traj: Trajectory) -> FloatArray:
    """The joint speeds (n, nj), rad/s, that validation judges for ``kick``'s ``traj``
    (:func:`joint_speeds` with the kick's ``beyond_reach`` rule and its ``step`` elements'
    jumps left out)."""
    steps = [i for i, e in enumerate(kick.elements) if e.profile == "step"]
    return joint_speeds(robot, traj, kick.beyond_reach == "straighten", step_jumps(traj, steps))


MAX_SPEED_SEARCHES = 8
"""Joint-speed problems of one kick whose fixing duration is searched (the others say only to
lengthen the element)."""
SEARCH_STEP_S = 0.001
"""The searched duration's resolution, s."""


def least_duration(
    kick: Kick,
    robot: Robot,
    i: int,
    j: int,
    limit: float,
    cancel: threading.Event | None = None,
) -> float | None:
    """The least duration (s, to :data:`SEARCH_STEP_S`) of element ``i`` of ``kick``, the other
    elements unchanged, at which joint ``j`` stays within ``limit`` (rad/s) through element
    ``i`` (each candidate generated: its profiles and the legs' IK; its speeds as
    :func:`check_speed` judges them), None when none up to the format's
    :data:`designer.kick.io.MAX_DURATION_S` does (the speed comes from elsewhere).

    Raises :class:`designer.errors.CancelledError` when ``cancel`` is set before a candidate."""
    straighten = kick.beyond_reach == "straighten"
    steps = [k for k, e in enumerate(kick.elements) if e.profile == "step"]

    def fast(duration: float) -> bool:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"the search of elements[{i}]'s least duration was cancelled")
        # the kick up to the element after i: element i's samples and their speeds are those of
        # the whole kick (an element moves from its predecessor's end velocity to its own; the
        # next one's first sample closes i's last difference), the rest is not generated
        elements = list(kick.elements[: i + 2])
        elements[i] = elements[i].model_copy(update={"duration": duration})
        traj = generate(kick.model_copy(update={"elements": elements}), robot)
        speed = joint_speeds(robot, traj, straighten, step_jumps(traj, steps))
        return bool(speed[traj.element == i, j].max() > limit)

    lo = kick.elements[i].duration
    hi = lo
    while fast(hi):
        if hi >= MAX_DURATION_S:
            return None
        lo, hi = hi, min(2.0 * hi, MAX_DURATION_S)
    while hi - lo > SEARCH_STEP_S:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if fast(mid) else (lo, mid)
    return math.ceil(hi / SEARCH_STEP_S - 1e-9) * SEARCH_STEP_S


UNSEARCHED_FIX = "lengthen the element or shorten the motion"
"""What a speed problem says to do when its least duration is not searched."""


def _speed_fix(
    kick: Kick | None,
    robot: Robot,
    i: int,
    j: int,
    limit: float,
    cancel: threading.Event | None = None,
) -> str:
    """What a speed problem of element ``i``'s joint ``j`` says to do: lengthen the element to
    the least duration that fixes it when ``kick`` is given (:func:`least_duration`)."""
    if kick is None:
        return UNSEARCHED_FIX
    least = least_duration(kick, robot, i, j, limit, cancel)
    if least is None:
        return (
            "no duration of this element alone brings it under (the speed comes from the "
            "elements around it): shorten the motion"
        )
    return (
        f"lengthen elements[{i}] from {kick.elements[i].duration:g} s to at least {least:.3f} s,"
        " or shorten the motion"
    )


def check_speed(
    robot: Robot,
    traj: Trajectory,
    straighten: bool = False,
    jumps: BoolArray | None = None,
    saturate: bool = False,
    kick: Kick | None = None,
    cancel: threading.Event | None = None,
) -> list[Problem]:
    """Joint speeds within the servo's no-load speed: the DC motor's at the platform's supply
    voltage (:func:`designer.robot.servo_line.joint_speed_limits`, what the simulated servo
    reaches). ``jumps`` (n,): samples where a ``step`` element sets its targets (their jump is
    :func:`check_steps`'s); ``straighten``: the straightened legs' speeds count; ``saturate``
    (format 3 ``joint_speed``): warnings, the servos lagging their targets. Given the ``kick``
    ``traj`` was generated from, an error says the least duration of its element that fixes it
    (the first :data:`MAX_SPEED_SEARCHES` of them; ``cancel`` as in :func:`least_duration`)."""
    if len(traj.t) < 2:
        return []
    speed = joint_speeds(robot, traj, straighten, jumps)
    limits = joint_speed_limits(robot)
    over = speed > limits
    problems: list[Problem] = []
    for j in np.flatnonzero(over.any(axis=0)):
        name = robot.joint_names[j]
        limit = float(limits[j])
        whose = (
            f"joint's {limit:.2f} rad/s"
            if name in robot.spec.servo.joint_speed_limits
            else f"{robot.spec.servo.name}'s {limit:.2f} rad/s"
        )
        for s in _first_per_element(traj, over[:, j]):
            i = int(traj.element[s])
            peak = float(speed[traj.element == i, j].max())
            searched = kick if len(problems) < MAX_SPEED_SEARCHES else None
            fix = (
                "the servo lags its target (joint_speed 'saturate')"
                if saturate
                else _speed_fix(searched, robot, i, int(j), limit, cancel)
            )
            problems.append(
                Problem(
                    element_path(i, "duration"),
                    f"joint {name} would turn at {peak:.2f} rad/s, over the {whose} no-load"
                    f" speed: {fix}",
                    severity="warning" if saturate else "error",
                    element=i,
                )
            )
    return problems


def _leg_geoms(model: mujoco.MjModel, first_joint: str) -> set[int]:
    root = model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, first_joint)]
    bodies = {root}
    for b in range(model.nbody):
        parent = b
        while parent > 0:
            if parent == root:
                bodies.add(b)
                break
            parent = model.body_parentid[parent]
    return {
        g for g in range(model.ngeom) if model.geom_bodyid[g] in bodies and model.geom_contype[g]
    }


_ACROSS: RobotCache[BoolArray] = RobotCache("legs' geom pairs")
MJ_DATA_ROBOTS = 8
"""Robots whose MuJoCo data :func:`check_collisions` keeps per thread (a new ``MjData`` of a
robot costs about as much as the check of a kick's samples)."""


def _across(robot: Robot) -> BoolArray:
    """``robot``'s geom pairs (ngeom, ngeom) of a left-leg geom and a right-leg geom (read-only,
    kept per robot)."""

    def build() -> BoolArray:
        model = robot.mj_model
        left = list(_leg_geoms(model, robot.spec.legs.left[0]))
        right = list(_leg_geoms(model, robot.spec.legs.right[0]))
        across = np.zeros((model.ngeom, model.ngeom), dtype=bool)
        across[np.ix_(left, right)] = True
        across |= across.T
        return freeze(across)

    return _ACROSS.get(robot, build)


def check_collisions(robot: Robot, traj: Trajectory) -> list[Problem]:
    """The legs (feet included) do not touch each other at any sample (MuJoCo collision)."""
    model = robot.mj_model
    held: tuple[mujoco.MjModel, mujoco.MjData] = thread_scratch(
        "collision data", robot.key, lambda: (model, mujoco.MjData(model)), MJ_DATA_ROBOTS
    )
    data = held[1] if held[0] is model else mujoco.MjData(model)
    across = _across(robot)
    n = len(traj.t)
    hits = np.zeros(n, dtype=bool)
    depth = np.zeros(n)
    data.qpos[:7] = (0, 0, 0, 1, 0, 0, 0)  # self-collision does not depend on the base pose
    joints, kinematics, collision = data.qpos[7:], mujoco.mj_kinematics, mujoco.mj_collision
    for s, q in enumerate(traj.q):
        joints[:] = q
        kinematics(model, data)
        collision(model, data)
        if data.ncon:
            pairs = data.contact.geom[: data.ncon]
            mask = across[pairs[:, 0], pairs[:, 1]]
            if mask.any():
                hits[s] = True
                depth[s] = float(-data.contact.dist[: data.ncon][mask].min())
    problems = []
    for s in _first_per_element(traj, hits):
        i = int(traj.element[s])
        problems.append(
            Problem(
                element_path(i),
                f"the legs collide ({time_of(traj, s)}, "
                f"{depth[traj.element == i].max() * 1000:.1f} mm deep): move the feet apart",
                element=i,
            )
        )
    return problems


def step_jumps(traj: Trajectory, steps: list[int]) -> BoolArray:
    """Samples (n,) where an element of ``steps`` (the ``step`` profile's elements) begins: its
    targets jump there."""
    jumps = np.zeros(len(traj.t), dtype=bool)
    for i in steps:
        first = np.flatnonzero(traj.element == i)
        if first.size and first[0] > 0:
            jumps[first[0]] = True
    return jumps


def check_steps(
    robot: Robot, traj: Trajectory, steps: list[int], durations: list[float]
) -> list[Problem]:
    """A warning per ``step`` element (indices ``steps``, their ``durations`` s): how far its
    targets jump and the time the fastest joint needs at the servo's no-load speed (the servos
    saturate on purpose, as a keyframe engine's; ``simulate`` shows what they reach)."""
    limits = joint_speed_limits(robot)
    problems = []
    for i, duration in zip(steps, durations, strict=True):
        first = np.flatnonzero(traj.element == i)
        if not first.size or first[0] == 0:
            continue
        s = int(first[0])
        jump = np.abs(traj.q[s] - traj.q[s - 1])
        j = int(np.argmax(jump / limits))
        need = float(jump[j] / limits[j])
        late = (
            f", longer than the element's {duration:.2f} s: the servos do not get there"
            if need > duration
            else ""
        )
        problems.append(
            Problem(
                element_path(i, "profile"),
                f"'step': the targets jump at {time_of(traj, s)}, joint {robot.joint_names[j]} by "
                f"{np.degrees(jump[j]):.1f}°, which takes it {need:.2f} s at its no-load "
                f"{limits[j]:.2f} rad/s{late}",
                severity="warning",
                element=i,
            )
        )
    return problems
