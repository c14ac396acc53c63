"""Leg inverse kinematics: from torso and sole poses to the six joint angles of each leg.

Two solvers, both vectorised over trajectory samples:

* :class:`AnalyticLegIK` — closed form for the standard six-joint leg: hip yaw (z), hip roll (x),
  hip pitch (y), knee (y), ankle pitch (y), ankle roll (x), with roll and pitch axes meeting at
  the hip point on the yaw axis, ankle pitch and roll meeting at the ankle point, and the leg
  straight along −z at q = 0. With ``r`` the hip position seen from the ankle in the foot frame,
  ``C = |r|``, thigh ``A`` and shank ``B``::

      knee        = π − acos((A² + B² − C²) / 2AB)
      ankle_roll  = atan2(r_y, r_z)
      ankle_pitch = −atan2(r_x, sign(r_z)·√(r_y² + r_z²)) − asin(A·sin(knee) / C)
      Rz(yaw)·Rx(roll)·Ry(pitch) = R_torsoᵀ · R_foot · Rx(−ankle_roll) · Ry(−knee − ankle_pitch)

* :class:`NumericLegIK` — damped least squares on pinocchio frame Jacobians, for legs that differ
  (NAO's shared HipYawPitch motor) or as a fallback; warm-started from the previous sample.

Poses are 4x4 transforms of the torso site and the sole sites in one common frame; angles rad.
"""

from __future__ import annotations

import itertools
import math
import threading
from collections import OrderedDict
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from ..cache import RobotCache, freeze, readonly
from ..errors import PlatformError
from ..frames import BoolArray, FloatArray, IntArray
from .platform import Robot

SIDES = ("left", "right")
ACCEPT_M = 1e-4  # numeric IK: largest sole position error accepted as reached, m
MEMO_SIZE = 50_000  # numeric IK: solutions remembered per solver (about 10 MB)
ACCEPT_RAD = 0.01  # numeric IK: largest sole rotation error accepted as reached, rad
_WEIGHTS = np.array([10.0, 10.0, 10.0, 1.0, 1.0, 1.0])  # leftover error goes to rotation
SUPPORT_WEIGHT = 100.0  # coupled legs: the support sole's residual over the one in the air
_AXES = ("z", "x", "y", "y", "y", "x")


@dataclass(frozen=True)
class LegSolution:
    """IK result for one leg over n samples.

    ``q`` (n, 6) rad in the platform's leg joint order; ``needed`` (n,) hip-to-ankle distance (m);
    ``reachable`` (n,) False where the pose is out of reach (``q`` then holds the leg stretched
    toward the target) or the solver did not converge. The numeric solver also gives the sole's
    remaining position (m) and rotation (rad) errors: coupled legs cannot always meet both feet
    exactly, and come within ``ACCEPT_M`` / ``ACCEPT_RAD``.
    """

    q: FloatArray
    needed: FloatArray
    reach: float
    reachable: BoolArray
    error_m: FloatArray | None = None
    error_rad: FloatArray | None = None


@dataclass(frozen=True)
class LegGeometry:
    """Standard-leg dimensions read from the model at q = 0 (metres, torso frame)."""

    hip: FloatArray  # hip point (roll/pitch axes) in the torso frame
    thigh: float
    shank: float
    ankle_to_sole: FloatArray  # sole site minus ankle point, foot frame

    @property
    def reach(self) -> float:
        return self.thigh + self.shank


def _axis_name(axis: FloatArray) -> str | None:
    for name, unit in zip("xyz", np.eye(3), strict=True):
        if np.allclose(axis, unit, atol=1e-9):
            return name
    return None


def leg_geometry(robot: Robot, side: str) -> LegGeometry:
    """Measure a standard six-joint leg; raise :class:`PlatformError` if the leg is not one."""
    m = robot.mj_model
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    names = getattr(robot.spec.legs, side)
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
    torso_body = m.jnt_bodyid[0]
    R0 = d.xmat[torso_body].reshape(3, 3)
    p0 = d.xpos[torso_body]
    anchors = np.array([R0.T @ (d.xanchor[j] - p0) for j in ids])
    axes = np.array([R0.T @ d.xaxis[j] for j in ids])
    where = f"{robot.folder / 'model.xml'}: {side} leg"
    for j, (name, axis, want) in enumerate(zip(names, axes, _AXES, strict=True)):
        if _axis_name(axis) != want:
            raise PlatformError(
                f"{where}: joint {j} {name!r} must turn about +{want} for ik=analytic"
            )
    hip = anchors[1]
    if not np.allclose(anchors[2], hip, atol=1e-9) or not np.allclose(
        anchors[0][:2], hip[:2], atol=1e-9
    ):
        raise PlatformError(f"{where}: hip yaw, roll and pitch axes must meet at one point")
    if not np.allclose(anchors[4], anchors[5], atol=1e-9):
        raise PlatformError(f"{where}: ankle pitch and roll axes must meet at one point")
    knee, ankle = anchors[3], anchors[4]
    if not (
        np.allclose(knee[:2], hip[:2], atol=1e-9) and np.allclose(ankle[:2], hip[:2], atol=1e-9)
    ):
        raise PlatformError(f"{where}: the straight leg must hang vertically below the hip")
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{side}_sole")
    sole = R0.T @ (d.site_xpos[site] - p0)
    if not np.allclose(R0.T @ d.site_xmat[site].reshape(3, 3), np.eye(3), atol=1e-9):
        raise PlatformError(f"{where}: site {side}_sole must be aligned with the torso at q = 0")
    return freeze(
        LegGeometry(
            hip=hip,
            thigh=float(hip[2] - knee[2]),
            shank=float(knee[2] - ankle[2]),
            ankle_to_sole=sole - ankle,
        )
    )


class AnalyticLegIK:
    """Closed-form IK of both legs of a standard-leg robot (see module docstring)."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.geometry = {side: leg_geometry(robot, side) for side in SIDES}

    def solve(self, torso: FloatArray, soles: dict[str, FloatArray]) -> dict[str, LegSolution]:
        """Joint angles of both legs for torso and sole transforms (n, 4, 4), in one vectorised
        pass over both legs' samples."""
        n = len(torso)
        legs = [self.geometry[side] for side in SIDES]
        both = self._solve(
            np.concatenate([torso, torso]),
            np.concatenate([soles[side] for side in SIDES]),
            np.repeat([g.hip for g in legs], n, axis=0),
            np.repeat([g.ankle_to_sole for g in legs], n, axis=0),
            np.repeat([g.thigh for g in legs], n),
            np.repeat([g.shank for g in legs], n),
        )
        return {
            side: LegSolution(
                q=both[0][k * n : (k + 1) * n],
                needed=both[1][k * n : (k + 1) * n],
                reach=g.reach,
                reachable=both[2][k * n : (k + 1) * n],
            )
            for k, (side, g) in enumerate(zip(SIDES, legs, strict=True))
        }

    @staticmethod
    def _solve(
        torso: FloatArray,
        sole: FloatArray,
        hip: FloatArray,
        ankle_to_sole: FloatArray,
        A: FloatArray,
        B: FloatArray,
    ) -> tuple[FloatArray, FloatArray, BoolArray]:
        """Joint angles (m, 6), the hip-to-ankle distance needed (m,) and reachability (m,) per
        sample, each with its own leg dimensions: hip point and ankle-to-sole offset (m, 3) and
        thigh and shank lengths (m,), metres.

        With r the hip point seen from the ankle in the foot frame, the knee closes the
        triangle thigh–shank–|r|, the ankle roll and pitch point the leg at the hip, and the hip
        takes the rest of the rotation ``Rtᵀ·Rf·Rx(−ankle_roll)·Ry(−knee−ankle_pitch)``, read as
        ``Rz(yaw)·Rx(roll)·Ry(pitch)`` (only the five entries that angles need are formed)."""
        Rt, pt = torso[:, :3, :3], torso[:, :3, 3]
        Rf, pf = sole[:, :3, :3], sole[:, :3, 3]
        hip_w = pt + np.einsum("nij,nj->ni", Rt, hip)
        ankle_w = pf - np.einsum("nij,nj->ni", Rf, ankle_to_sole)
        r = np.einsum("nji,nj->ni", Rf, hip_w - ankle_w)
        needed = np.sqrt(np.einsum("ni,ni->n", r, r))
        reachable = (needed <= A + B + 1e-12) & (needed >= np.abs(A - B))
        C = np.clip(needed, np.abs(A - B) + 1e-12, A + B)
        knee = np.pi - np.arccos(np.clip((A * A + B * B - C * C) / (2 * A * B), -1.0, 1.0))
        rx, ry, rz = r[:, 0], r[:, 1], r[:, 2]
        ankle_roll = np.arctan2(ry, rz)
        alpha = np.arcsin(np.clip(A * np.sin(knee) / C, -1.0, 1.0))
        ankle_pitch = -np.arctan2(rx, np.sign(rz) * np.hypot(ry, rz)) - alpha
        M = np.matmul(Rt.transpose(0, 2, 1), Rf)
        ca, sa = np.cos(ankle_roll), -np.sin(ankle_roll)
        b = -knee - ankle_pitch
        cb, sb = np.cos(b), np.sin(b)
        # R = M·Rx(a)·Ry(b), a = −ankle_roll: the entries R01, R11, R21, R20, R22
        r01 = M[:, 0, 1] * ca + M[:, 0, 2] * sa
        r11 = M[:, 1, 1] * ca + M[:, 1, 2] * sa
        r21 = M[:, 2, 1] * ca + M[:, 2, 2] * sa
        k2 = M[:, 2, 1] * sa - M[:, 2, 2] * ca
        r20 = M[:, 2, 0] * cb + k2 * sb
        r22 = M[:, 2, 0] * sb - k2 * cb
        yaw = np.arctan2(-r01, r11)
        roll = np.arctan2(r21, -r01 * np.sin(yaw) + r11 * np.cos(yaw))
        pitch = np.arctan2(-r20, r22)
        q = np.stack([yaw, roll, pitch, knee, ankle_pitch, ankle_roll], axis=1)
        return q, needed, reachable


class NumericLegIK:
    """Levenberg-Marquardt IK within joint limits, honouring coupled joints.

    Residuals are the soles' 6D errors ``log6(T_target⁻¹ · T_sole)`` in the torso frame (base at
    identity). Legs without coupled joints are solved one at a time (6 unknowns, 6 residuals);
    coupled legs (NAO's shared HipYawPitch) together, with one unknown per coupled pair; when
    one sole is flat on the ground (z = 0) and the other is not, the grounded sole's residual is
    weighted ``SUPPORT_WEIGHT`` times, so what the shared joint cannot meet goes to the foot in
    the air, never to the support foot. Each sample starts from the previous solution, then from
    fixed bent-knee seeds (not for a target no pose reaches: :meth:`beyond_reach`). Solutions
    are remembered per target (both soles in the torso frame, bit for bit, and which is on the
    ground), so regenerating a kick after an edit re-solves only the samples whose targets
    changed. One solve runs at a time (the pinocchio data is
    shared): threads queue on a lock.
    """

    def __init__(self, robot: Robot, tol: float = 1e-9, max_iter: int = 80) -> None:
        self.robot = robot
        self.model = robot.pin_model
        self.data = self.model.createData()
        self.tol = tol
        self.max_iter = max_iter
        self.frames = {
            side: self.model.getFrameId(f"{side}_sole", pin.FrameType.OP_FRAME) for side in SIDES
        }
        names = list(robot.spec.legs.left) + list(robot.spec.legs.right)
        self.v_index = np.array([self.model.joints[self.model.getJointId(n)].idx_v for n in names])
        self.q_index = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in names])
        free: list[int] = []
        E = np.zeros((12, 12))
        for i, name in enumerate(names):
            partner = next((a for a, b in robot.spec.legs.coupled if b == name), None)
            if partner is not None:
                E[i, names.index(partner)] = 1.0
            else:
                E[i, i] = 1.0
                free.append(i)
        expand = E[:, free]
        # groups of (sides, rows of the residual, the 12 -> group map)
        self.groups: list[tuple[tuple[str, ...], FloatArray]]
        if robot.spec.legs.coupled:
            self.groups = [(SIDES, expand)]
        else:
            self.groups = [(("left",), np.eye(12)[:, :6]), (("right",), np.eye(12)[:, 6:])]
        self.lower = np.array([robot.lower[robot.joint_names.index(n)] for n in names])
        self.upper = np.array([robot.upper[robot.joint_names.index(n)] for n in names])
        self.q_base = pin.neutral(self.model)
        self.q_base[robot.pin_q_index] = robot.q_stance
        seed = np.tile([0.0, 0.0, -0.4, 0.8, -0.4, 0.0], 2)  # knees bent: away from the singularity
        turned = [seed + np.tile([a, b, 0, 0, 0, 0], 2) for a in (-0.6, 0.6) for b in (-0.2, 0.2)]
        self.seeds = [np.clip(t, self.lower, self.upper) for t in (seed, *turned)]
        self.hips = {side: self._hip(side) for side in SIDES}
        self.chain_reach = {side: self._chain_reach(side) for side in SIDES}
        self.coupled = bool(robot.spec.legs.coupled)
        # residual weights per side, by support code (0 none or both, 1 left, 2 right on the
        # ground): only a coupled pair of legs has a leftover to place
        self._weights = tuple(
            {
                side: _WEIGHTS * (SUPPORT_WEIGHT if self.coupled and code == k else 1.0)
                for k, side in enumerate(SIDES, start=1)
            }
            for code in range(3)
        )
        shared = (self.v_index, self.q_index, self.groups, self.lower, self.upper)
        freeze((*shared, self.q_base, self.seeds, self.hips, self._weights))
        freeze(tuple(self.chain_reach.values()))
        self._lock = threading.Lock()
        self._memo: OrderedDict[bytes, tuple[FloatArray, list[tuple[float, float]]]] = OrderedDict()

    def _hip(self, side: str) -> FloatArray:
        jid = self.model.getJointId(getattr(self.robot.spec.legs, side)[2])
        pin.forwardKinematics(self.model, self.data, self.q_base)
        return self.data.oMi[jid].translation.copy()

    def _chain_reach(self, side: str) -> tuple[FloatArray, FloatArray, float]:
        """The ``side`` leg's first joint's origin (3,) in the torso frame (m), the transform
        (4, 4) from its sole frame to its last joint's frame, and the chain's largest reach
        (m): the sum of the distances between consecutive joint origins (each joint turns its
        link about an axis through its own origin, so by the triangle inequality no pose puts
        the last joint's origin farther than that from the first's); infinite (no bound known)
        when another joint lies between two of the leg's or the sole is not on the last's body."""
        ids = [self.model.getJointId(n) for n in getattr(self.robot.spec.legs, side)]
        pin.forwardKinematics(self.model, self.data, self.q_base)
        first = self.data.oMi[ids[0]].translation.copy()
        frame = self.model.frames[self.frames[side]]
        serial = all(self.model.parents[b] == a for a, b in itertools.pairwise(ids))
        reach = (
            sum(float(np.linalg.norm(self.model.jointPlacements[j].translation)) for j in ids[1:])
            if serial and frame.parentJoint == ids[-1]
            else math.inf
        )
        return first, frame.placement.inverse().homogeneous, reach

    def beyond_reach(self, rel: dict[str, FloatArray]) -> dict[str, BoolArray]:
        """Per side, the samples whose sole target ``rel[side]`` (n, 4, 4; torso frame) no joint
        angles reach: its last joint's origin farther from the first's than the chain's
        largest reach (:meth:`_chain_reach`; 1e-9 m of rounding allowed)."""
        out = {}
        for side, targets in rel.items():
            first, sole_to_last, reach = self.chain_reach[side]
            last = (targets @ sole_to_last)[:, :3, 3]
            out[side] = np.linalg.norm(last - first, axis=1) > reach + 1e-9
        return out

    def _residual(
        self,
        q12: FloatArray,
        sides: tuple[str, ...],
        targets: dict[str, pin.SE3],
        weights: dict[str, FloatArray],
    ) -> tuple[FloatArray, FloatArray]:
        """Weighted sole errors (6 per side) and their Jacobian w.r.t. the 12 leg joints."""
        q = self.q_base.copy()
        q[self.q_index] = q12
        pin.computeJointJacobians(self.model, self.data, q)  # forward kinematics included
        pin.updateFramePlacements(self.model, self.data)
        err = np.zeros(6 * len(sides))
        J = np.zeros((6 * len(sides), 12))
        for k, side in enumerate(sides):
            fid = self.frames[side]
            w = weights[side]
            dM = targets[side].actInv(self.data.oMf[fid])
            err[6 * k : 6 * k + 6] = w * pin.log6(dM).vector
            Jf = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL)
            J[6 * k : 6 * k + 6] = w[:, None] * (pin.Jlog6(dM) @ Jf[:, self.v_index])
        return err, J

    def solve(self, torso: FloatArray, soles: dict[str, FloatArray]) -> dict[str, LegSolution]:
        """Joint angles of both legs for torso and sole transforms (n, 4, 4)."""
        with self._lock:
            return self._solve(torso, soles)

    def _solve(self, torso: FloatArray, soles: dict[str, FloatArray]) -> dict[str, LegSolution]:
        n = torso.shape[0]
        inv = np.linalg.inv(torso)
        rel = {side: inv @ soles[side] for side in SIDES}
        both = np.concatenate([rel["left"], rel["right"]], axis=1)  # (n, 8, 4): the memo key
        # 1 / 2: the left / right sole is flat on the ground and the other is not (the support)
        support = np.zeros(n, dtype=np.uint8)
        if self.coupled:
            grounded = {
                side: (np.abs(soles[side][:, 2, 3]) < 1e-9) & (soles[side][:, 2, 2] > 1 - 1e-12)
                for side in SIDES
            }
            support[grounded["left"] & ~grounded["right"]] = 1
            support[grounded["right"] & ~grounded["left"]] = 2
        out = np.zeros((n, 12))
        err_m = {side: np.zeros(n) for side in SIDES}
        err_rad = {side: np.zeros(n) for side in SIDES}
        beyond = self.beyond_reach(rel)
        q12 = self.seeds[0].copy()
        for i in range(n):
            key = both[i].tobytes() + support[i].tobytes()
            hit = self._memo.get(key)
            if hit is None:
                weights = self._weights[support[i]]
                targets = {
                    s: pin.SE3(rel[s][i, :3, :3].copy(), rel[s][i, :3, 3].copy()) for s in SIDES
                }
                # warm start: the previous solution, extrapolated along the trajectory
                guess = 2 * out[i - 1] - out[i - 2] if i >= 2 else q12
                errors: list[tuple[float, float]] = []
                for sides, expand in self.groups:
                    # a group none of whose targets any pose reaches: the seeds cannot make it
                    # exact, the warm start's nearest pose is kept
                    seeded = not all(beyond[s][i] for s in sides)
                    q12, group_errors = self._solve_group(
                        guess, sides, expand, targets, weights, seeded
                    )
                    errors += group_errors
                    guess = q12
                hit = (readonly(q12.copy()), errors)
                self._memo[key] = hit
                if len(self._memo) > MEMO_SIZE:
                    self._memo.popitem(last=False)
            q12 = hit[0].copy()
            for side, (e_m, e_rad) in zip(SIDES, hit[1], strict=True):
                err_m[side][i], err_rad[side][i] = e_m, e_rad
            out[i] = q12
        return {
            side: LegSolution(
                q=out[:, 6 * k : 6 * k + 6],
                needed=np.linalg.norm(rel[side][:, :3, 3] - self.hips[side], axis=1),
                reach=self.robot.leg_length,
                reachable=(err_m[side] <= ACCEPT_M) & (err_rad[side] <= ACCEPT_RAD),
                error_m=err_m[side],
                error_rad=err_rad[side],
            )
            for k, side in enumerate(SIDES)
        }

    def _solve_group(
        self,
        q12: FloatArray,
        sides: tuple[str, ...],
        expand: FloatArray,
        targets: dict[str, pin.SE3],
        weights: dict[str, FloatArray],
        seeded: bool = True,
    ) -> tuple[FloatArray, list[tuple[float, float]]]:
        """Solve one group from the previous solution, then (``seeded``) from the seeds until
        one is exact."""
        cols: IntArray = expand.argmax(axis=0)  # the leg joint each unknown stands for
        touched = expand.any(axis=1)
        best: tuple[float, FloatArray, list[tuple[float, float]]] | None = None
        for start in (q12, *self.seeds) if seeded else (q12,):
            z, err = self._lm(q12, start[cols], sides, expand, cols, targets, weights)
            full = q12.copy()
            full[touched] = (expand @ z)[touched]
            errors = _split_errors(err, sides, weights)
            score = max(e_m / ACCEPT_M + e_rad / ACCEPT_RAD for e_m, e_rad in errors)
            if best is None or score < best[0]:
                best = (score, full, errors)
            if all(e_m < 1e-9 and e_rad < 1e-8 for e_m, e_rad in errors):
                break
        assert best is not None
        return best[1], best[2]

    def _lm(
        self,
        q12: FloatArray,
        z: FloatArray,
        sides: tuple[str, ...],
        expand: FloatArray,
        cols: IntArray,
        targets: dict[str, pin.SE3],
        weights: dict[str, FloatArray],
    ) -> tuple[FloatArray, FloatArray]:
        """Levenberg-Marquardt on the unknowns ``z`` (clipped to the joint limits); returns them
        and the final weighted residual. Stops at ``tol``, or when the cost stalls (a coupled leg
        whose target cannot be met exactly)."""
        lo, hi = self.lower[cols], self.upper[cols]
        touched = expand.any(axis=1)

        def full(zz: FloatArray) -> FloatArray:
            q = q12.copy()
            q[touched] = (expand @ zz)[touched]
            return q

        z = np.clip(z, lo, hi)
        err, J = self._residual(full(z), sides, targets, weights)
        cost = float(err @ err)
        damping = 1e-4
        for _ in range(self.max_iter):
            if cost < self.tol**2:
                break
            Jz = J @ expand
            step = np.linalg.solve(Jz.T @ Jz + damping * np.eye(Jz.shape[1]), Jz.T @ err)
            z_new = np.clip(z - step, lo, hi)  # stay within joint limits
            err_new, J_new = self._residual(full(z_new), sides, targets, weights)
            cost_new = float(err_new @ err_new)
            if cost_new < cost:
                stalled = cost - cost_new < 1e-9 * cost
                z, err, J, cost = z_new, err_new, J_new, cost_new
                damping = max(damping * 0.3, 1e-9)
                if stalled:
                    break
            else:
                damping *= 10.0
                if damping > 1e6:
                    break
        return z, err


def _split_errors(
    err: FloatArray, sides: tuple[str, ...], weights: dict[str, FloatArray]
) -> list[tuple[float, float]]:
    """(position m, rotation rad) error norms per side from a weighted residual."""
    out = []
    for k, side in enumerate(sides):
        e = err[6 * k : 6 * k + 6] / weights[side]
        out.append((float(np.linalg.norm(e[:3])), float(np.linalg.norm(e[3:]))))
    return out


def sole_in_torso(robot: Robot, side: str, q_leg: FloatArray) -> FloatArray:
    """Forward kinematics (pinocchio): sole transforms (n, 4, 4) in the torso frame for the
    ``side`` leg's joint angles ``q_leg`` (n, 6), rad; the other joints at their stance angles."""
    model = robot.pin_model
    data = _fk_data(robot)
    fid = model.getFrameId(f"{side}_sole", pin.FrameType.OP_FRAME)
    q = pin.neutral(model)
    q[robot.pin_q_index] = robot.q_stance
    cols = robot.pin_q_index[robot.leg_index[side]]
    out = np.empty((len(q_leg), 4, 4))
    for i, qi in enumerate(q_leg):
        q[cols] = qi
        pin.forwardKinematics(model, data, q)
        out[i] = pin.updateFramePlacement(model, data, fid).homogeneous
    return out


_FK = threading.local()


def _fk_data(robot: Robot) -> pin.Data:
    """This thread's pinocchio data for :func:`sole_in_torso` on ``robot`` (scratch space; one
    robot's kept, a ``createData()`` costs ~80 µs)."""
    held: tuple[object, pin.Data] | None = getattr(_FK, "data", None)
    if held is None or held[0] != robot.key:
        held = _FK.data = (robot.key, robot.pin_model.createData())
    return held[1]


def make_ik(robot: Robot) -> AnalyticLegIK | NumericLegIK:
    """The solver the platform asks for (``legs.ik``)."""
    return AnalyticLegIK(robot) if robot.spec.legs.ik == "analytic" else NumericLegIK(robot)


SOLVER_CACHE_ROBOTS = 8
"""Robots whose IK solver is kept (least recently used first out)."""

_SOLVERS: RobotCache[AnalyticLegIK | NumericLegIK] = RobotCache(
    "IK solvers", 1, SOLVER_CACHE_ROBOTS
)


def solver_for(robot: Robot) -> AnalyticLegIK | NumericLegIK:
    """The cached solver of ``robot`` (keyed by :attr:`Robot.key`, built once, thread-safe)."""
    return _SOLVERS.get(robot, lambda: make_ik(robot))
