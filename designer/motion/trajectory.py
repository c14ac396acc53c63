"""Kick file → joint trajectory: interpolation, leg IK, full-body COM and ZMP of every sample."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from ..cache import freeze
from ..frames import (
    BoolArray,
    FloatArray,
    IntArray,
    matrix_to_xyzw,
    pose_to_transform,
    transform_to_pose,
)
from ..kick.io import BODIES, Kick
from ..kick.model import Pose
from ..kick.playable import check_playable
from ..limits import check_samples
from ..robot.ik import LegSolution, sole_in_torso, solver_for
from ..robot.platform import Robot
from .interpolate import (
    BRAKE_FRACTION,
    SWING_SPEEDUP,
    PoseTrajectory,
    boundary_velocities,
    element_shape,
    interpolate,
    keyframes,
    swing_shape,
)
from .legs_model import IDENTITY_BASE, legs_model, thread_data
from .zmp import cart_table_zmp


@dataclass(frozen=True)
class Trajectory:
    """A generated kick, sampled at ``rate`` Hz.

    ``t`` (n,) s; ``joint_names`` the model's actuated joints (``model.xml`` order); ``q`` (n, nj)
    joint angles, rad; ``left_foot``, ``torso``, ``right_foot`` (n, 6) poses in the stance frame
    (m, rad); ``com`` (n, 3) full-body centre of mass, m; ``zmp`` (n, 2) cart-table ZMP, m;
    ``element`` (n,) element index of each sample; ``boundaries`` element start times + end, s;
    ``legs`` the IK results (reach figures, reachable masks). Its arrays are read-only (a
    trajectory is shared by the threads of the editor and cached in plans): copy to change one.
    """

    rate: float
    t: FloatArray
    joint_names: tuple[str, ...]
    q: FloatArray
    left_foot: FloatArray
    torso: FloatArray
    right_foot: FloatArray
    com: FloatArray
    zmp: FloatArray
    element: IntArray
    boundaries: FloatArray
    legs: dict[str, LegSolution]

    @property
    def reachable(self) -> BoolArray:
        """(n,) True where both legs reach their targets."""
        return self.legs["left"].reachable & self.legs["right"].reachable

    def pose(self, body: str) -> FloatArray:
        return getattr(self, body)


def stance_of(robot: Robot) -> dict[str, Pose]:
    """The platform's stance poses of the left foot, torso and right foot (stance frame)."""
    return {b: robot.stance_pose(b) for b in BODIES}


def base_configuration(torso: FloatArray) -> FloatArray:
    """Free-flyer coordinates (n, 7: position, quaternion x y z w) of torso transforms (n, 4, 4)."""
    return np.concatenate([torso[:, :3, 3], matrix_to_xyzw(torso[:, :3, :3])], axis=1)


def center_of_mass(robot: Robot, torso: FloatArray, q: FloatArray) -> FloatArray:
    """Full-body COM (n, 3), m, in the frame of the torso transforms (n, 4, 4) (the stance frame
    for a kick), for joint angles (n, nj), rad.

    Pinocchio gives the COM in the torso frame (base at the identity: no quaternion per sample);
    the torso transforms carry it out, vectorised. The same figures, to rounding, as
    ``pin.centerOfMass`` with the free flyer at each torso pose. One pinocchio call a sample
    (≈ 1.5 µs): pinocchio 4 has no batched centre of mass (its ``ModelPool`` runs ABA, RNEA and
    collisions in parallel only). When every joint but the legs' stands at its stance angle (a
    kick, a walk), the call is on :func:`legs_model` (a fifth faster)."""
    legs = legs_model(robot)
    if np.array_equal(
        q[:, legs.others], np.broadcast_to(robot.q_stance[legs.others], (len(q), len(legs.others)))
    ):
        model, which = legs.model, "legs"
        Q = np.empty((len(q), model.nq))
        Q[:, :7] = IDENTITY_BASE
        Q[:, 7:] = q[:, legs.joints]
    else:
        model, which = robot.pin_model, "full"
        Q = robot.pin_configuration(IDENTITY_BASE[None], q)
    data = thread_data(robot, model, which)
    com = pin.centerOfMass
    local = np.array([com(model, data, qi, False) for qi in Q]).reshape(-1, 3)
    return torso[:, :3, 3] + (torso[:, :3, :3] @ local[:, :, None])[:, :, 0]


def _joint_trajectory(
    robot: Robot, path: PoseTrajectory, T: FloatArray
) -> tuple[FloatArray, dict[str, LegSolution]]:
    """Joint angles (n, nj) for a pose trajectory from its poses' transforms ``T`` (n, 3
    bodies, 4, 4): leg IK, other joints at their stance angles (a new, writable array)."""
    soles = {"left": T[:, 0], "right": T[:, 2]}
    legs = solver_for(robot).solve(T[:, 1], soles)
    q = np.repeat(robot.q_stance[None], len(path.t), axis=0)
    for side, sol in legs.items():
        q[:, robot.leg_index[side]] = sol.q
    return q, legs


def _joint_swings(
    kick: Kick, robot: Robot, key: FloatArray
) -> tuple[FloatArray, dict[int, tuple[FloatArray, FloatArray, bool]]]:
    """Boundary velocities for the Cartesian interpolation, and each ``joint_swing``'s kick-leg
    joint angles at its start and end (rad), by IK of the element's end poses, with whether both
    are reachable.

    After a joint swing the kick foot's follow-through is in joint space; its Cartesian velocity
    there is the one it has riding on the moving torso, so that the next element's IK starts at
    rest relative to the torso and joint velocities stay continuous."""
    velocities = boundary_velocities(kick, key)
    swings = [i for i, e in enumerate(kick.elements) if e.profile == "joint_swing"]
    if not swings:
        return velocities, {}
    body = BODIES.index(f"{kick.kick_foot}_foot")
    T = pose_to_transform(key)
    key_legs = solver_for(robot).solve(T[:, 1], {"left": T[:, 0], "right": T[:, 2]})
    q_key, ok = key_legs[kick.kick_foot].q, key_legs[kick.kick_foot].reachable
    ends: dict[int, tuple[FloatArray, FloatArray, bool]] = {}
    torso = BODIES.index("torso")
    eps = 1e-6  # s, finite-difference step
    for i in swings:
        before = pose_to_transform(key[i + 1, torso] - eps * velocities[i + 1, torso])
        riding = before @ np.linalg.inv(T[i + 1, torso]) @ T[i + 1, body]
        velocities[i + 1, body] = _pose_rate(key[i + 1, body], transform_to_pose(riding), eps)
        ends[i] = (q_key[i], q_key[i + 1], bool(ok[i] and ok[i + 1]))
    return velocities, ends


def _pose_rate(now: FloatArray, before: FloatArray, eps: float) -> FloatArray:
    d = now - before
    d[3:] = (d[3:] + np.pi) % (2 * np.pi) - np.pi
    return d / eps


def _apply_joint_swings(
    kick: Kick,
    robot: Robot,
    path: PoseTrajectory,
    q: FloatArray,
    legs: dict[str, LegSolution],
    ends: dict[int, tuple[FloatArray, FloatArray, bool]],
) -> tuple[PoseTrajectory, FloatArray, dict[str, LegSolution]]:
    """Make each ``joint_swing`` a joint-space motion of the kick leg (q0 → q1 on the swing
    profile, ending at joint speed q̇1 = 2·(q1 − q0)/d), followed in the next element by the
    joint-space follow-through ``T_b·q̇1·h10(t/T_b)`` on top of that element's IK (T_b a quarter of
    its duration); the kick foot's poses there become their forward kinematics.

    Returns new objects (pose trajectory, joint angles, leg solutions): ``path``, ``q`` and
    ``legs`` are left as they are."""
    side = kick.kick_foot
    body = BODIES.index(f"{side}_foot")
    # joints shared with the support leg (NAO's HipYawPitch) keep the Cartesian IK's value
    coupled = {n for pair in robot.spec.legs.coupled for n in pair}
    free = np.array([n not in coupled for n in getattr(robot.spec.legs, side)])
    cols = robot.leg_index[side][free]
    sol = legs[side]
    leg_q, reachable = sol.q.copy(), sol.reachable.copy()
    changed: list[IntArray] = []
    for i, (q0, q1, ends_ok) in ends.items():
        d = kick.elements[i].duration
        sel = np.flatnonzero(path.element == i)
        tau = (path.t[sel] - path.boundaries[i]) / d
        leg_q[np.ix_(sel, free)] = (q0 + (q1 - q0) * swing_shape(tau)[:, None])[:, free]
        reachable[sel] = ends_ok  # between two reachable configurations, or not
        changed.append(sel)
        if i + 1 < len(kick.elements):
            brake = BRAKE_FRACTION * kick.elements[i + 1].duration
            after = np.flatnonzero(
                (path.element == i + 1) & (path.t < path.boundaries[i + 1] + brake)
            )
            tb = (path.t[after] - path.boundaries[i + 1]) / brake
            h10 = tb - 6 * tb**3 + 8 * tb**4 - 3 * tb**5
            qd = SWING_SPEEDUP * (q1 - q0) / d
            leg_q[np.ix_(after, free)] += (brake * h10[:, None] * qd)[:, free]
            changed.append(after)
    sel = np.concatenate(changed)
    q = q.copy()
    q[np.ix_(sel, cols)] = leg_q[np.ix_(sel, free)]
    torso = pose_to_transform(path.poses[sel, 1])
    poses = path.poses.copy()
    poses[sel, body] = transform_to_pose(torso @ sole_in_torso(robot, side, leg_q[sel]))
    return (
        replace(path, poses=poses),
        q,
        {**legs, side: replace(sol, q=leg_q, reachable=reachable)},
    )


def joint_offsets(kick: Kick, robot: Robot, path: PoseTrajectory) -> FloatArray:
    """The elements' ``joint_offsets`` at each sample (n, joints), rad: each element moves them
    from the previous element's (0 before the first) to its own on its profile's shape
    (:func:`designer.motion.interpolate.element_shape`); joints the robot lacks are left out
    (validation reports them)."""
    names = {n: j for j, n in enumerate(robot.joint_names)}
    ends = np.zeros((len(kick.elements) + 1, len(names)))
    for i, e in enumerate(kick.elements):
        for name, deg in e.joint_offsets.items():
            if name in names:
                ends[i + 1, names[name]] = np.radians(deg)
    shape = element_shape(kick, path.t, path.element, path.boundaries)[:, None]
    return ends[path.element] + shape * (ends[path.element + 1] - ends[path.element])


def joint_targets(kick: Kick, robot: Robot, path: PoseTrajectory) -> tuple[IntArray, FloatArray]:
    """The columns (k,) of the joints the leg IK does not drive (arms, head) that an element's
    ``joint_targets`` names, and their angles at each sample (n, k), rad: each element moves
    them from the previous element's targets (the stance before the first) to its own with its
    profile's shape (:func:`designer.motion.interpolate.element_shape`); a joint an element does
    not name is at its stance angle there. Leg joints and joints the robot lacks are left out
    (validation reports them)."""
    column = {n: j for j, n in enumerate(robot.joint_names)}
    free = set(robot.free_joints)
    named = {n for e in kick.elements for n in e.joint_targets if n in free}
    cols = np.array(sorted(column[n] for n in named), dtype=np.intp)
    ends = np.repeat(robot.q_stance[cols][None], len(kick.elements) + 1, axis=0)
    where = {j: k for k, j in enumerate(cols)}
    for i, e in enumerate(kick.elements):
        for name, deg in e.joint_targets.items():
            if name in named:
                ends[i + 1, where[column[name]]] = np.radians(deg)
    shape = element_shape(kick, path.t, path.element, path.boundaries)[:, None]
    return cols, ends[path.element] + shape * (ends[path.element + 1] - ends[path.element])


def generate(kick: Kick, robot: Robot, rate: float | None = None) -> Trajectory:
    """Generate ``kick`` on ``robot`` at ``rate`` Hz (default: the platform's control rate).

    Raises :class:`designer.errors.WorkLimitError` beyond :data:`designer.limits.MAX_SAMPLES`,
    :class:`designer.errors.NotPlayableError` for a walk-kick file (no element table).
    Never raises for unreachable poses: those samples are marked in ``legs[side].reachable``
    and :func:`designer.validate.report.validate_kick` reports them.
    """
    if not kick.elements:  # a walk-kick file (format 2): no element table to generate
        check_playable(kick)
    rate = float(rate or robot.control_rate)
    check_samples(kick.duration, rate)
    stance = stance_of(robot)
    velocities, swing_ends = _joint_swings(kick, robot, keyframes(kick, stance))
    path = interpolate(kick, stance, rate, velocities)  # frozen with the trajectory
    T = pose_to_transform(path.poses)
    q, legs = _joint_trajectory(robot, path, T)
    if swing_ends:  # they move the kick foot, never the torso
        path, q, legs = _apply_joint_swings(kick, robot, path, q, legs, swing_ends)
    if any(e.joint_offsets for e in kick.elements):
        q = q + joint_offsets(kick, robot, path)
    if any(e.joint_targets for e in kick.elements):  # arms and head (format 4)
        cols, angles = joint_targets(kick, robot, path)
        q[:, cols] = angles
    com = center_of_mass(robot, T[:, 1], q)
    return freeze(
        Trajectory(
            rate=rate,
            t=path.t,
            joint_names=robot.joint_names,
            q=q,
            left_foot=path.poses[:, 0],
            torso=path.poses[:, 1],
            right_foot=path.poses[:, 2],
            com=com,
            zmp=cart_table_zmp(path.t, com),
            element=path.element,
            boundaries=path.boundaries,
            legs=legs,
        )
    )
