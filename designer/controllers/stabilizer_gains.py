"""The stationary kick's support-leg gyro channels derived from the model (issue 22): the
``[stabilizer]`` ``ankle``, ``knee`` (pitch rate) and ``ankle_roll``, ``hip_roll`` (roll rate)
gains and limits from the robot's mass, inertia and COM over single support, its sole and its
servos.

A body rolling (or pitching) at θ̇ about the support ankle moves its centre of mass at h·θ̇
(h: the COM's height over the ankle axis), so its capture point lies h·θ̇/ω beyond the COM
(ω = √(g/z), z the COM's height over the ground). The support leg stops the capture point when
it puts the centre of pressure there, h·θ̇/ω off the COM. A channel's offset δ (rad) makes its
servo push kp·δ at once; how far that moves the support sole's centre of pressure, s (m per rad),
is the rigid-contact response of the whole body to that torque (pinocchio's mass matrix and sole
Jacobian, the sole fixed, at rest): at the ankle nearly kp/(m·g), at the knee and the hip roll a
part of it. The plane's two channels, shared in the ratio r of the paper's authors' BasicKick gains
(Config_OP_Kick.lua: ankleImuParamX 0.2, kneeImuParamX 0.7; ankleImuParamY 0.7, hipImuParamY 0.3;
../shared/upenn/authors_2012.toml), then have the gains r·(h/ω)/Σ r·s rad per rad/s. The sole
carries the shift only while the centre of pressure stays on it, d: the COM's least distance over
single support to the nearer sole edge across (roll) or along (pitch) the foot; the channels'
limits r·d/Σ r·s keep it there (beyond it the foot only rocks on its edge).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass

import numpy as np
import pinocchio as pin

from ..errors import KickDesignerError
from ..frames import FloatArray, IntArray, pose_to_transform
from ..kick.io import load_kick
from ..motion.trajectory import Trajectory, base_configuration, generate
from ..motion.zmp import GRAVITY
from ..robot.ik import leg_geometry
from ..robot.platform import Robot, load_robot
from .compensation import joint_servo_figures
from .sensitivity import support_labels
from .stationary import LEG_SLOTS

PITCH_SHARES = {"ankle": 0.2, "knee": 0.7}
"""The authors' kick pitch-rate gains (ankleImuParamX, kneeImuParamX): the pitch plane's split."""
ROLL_SHARES = {"ankle_roll": 0.7, "hip_roll": 0.3}
"""The authors' kick roll-rate gains (ankleImuParamY, hipImuParamY): the split in roll."""
_JOINTS = {
    "ankle": "ankle_pitch",
    "knee": "knee",
    "ankle_roll": "ankle_roll",
    "hip_roll": "hip_roll",
}
_SAMPLES = 12  # single-support samples the sole response is averaged over


@dataclass(frozen=True)
class DerivedChannel:
    """One channel from the model: ``gain`` rad per rad/s, ``max_deg`` its limit, deg, and
    ``cop_m_per_rad``: the support sole's centre-of-pressure shift per rad of its offset."""

    gain: float
    max_deg: float
    cop_m_per_rad: float


@dataclass(frozen=True)
class SupportFeedback:
    """The support leg's gyro channels derived from one kick's single support, and the figures
    they rest on (SI: kg, m, 1/s). ``channels`` by ``[stabilizer]`` key."""

    mass_kg: float
    com_height_m: float  # z: the COM over the ground, mean over single support
    com_over_ankle_m: float  # h: the COM over the ankle axis
    omega: float  # √(g/z), 1/s
    edge_across_m: float  # least COM distance to the sole's nearer side edge
    edge_along_m: float  # least COM distance to the sole's heel or toe edge
    channels: dict[str, DerivedChannel]


def _edge_distances(
    robot: Robot, traj: Trajectory, side: str, on: np.ndarray
) -> tuple[float, float]:
    """The COM's least distance (m) over the samples ``on`` to the ``side`` sole's nearer edge
    across and along the foot (the sole frame: x forward, y left)."""
    foot = traj.pose(f"{side}_foot")[on]
    rel = traj.com[on, :2] - foot[:, :2]
    c, s = np.cos(foot[:, 5]), np.sin(foot[:, 5])
    x = c * rel[:, 0] + s * rel[:, 1]
    y = -s * rel[:, 0] + c * rel[:, 1]
    poly = robot.foot_polygon(side)
    across = np.minimum(y - poly[:, 1].min(), poly[:, 1].max() - y)
    along = np.minimum(x - poly[:, 0].min(), poly[:, 0].max() - x)
    return float(across.min()), float(along.min())


def sole_response(robot: Robot, traj: Trajectory, side: str, samples: IntArray) -> FloatArray:
    """The ``side`` sole's centre-of-pressure shift (m per rad of servo offset; columns x, y in
    the world-aligned sole frame) for each leg joint of that side (rows in the platform's leg
    order), the sole fixed and the body at rest, averaged over the sample indices ``samples``."""
    model = robot.pin_model
    data = model.createData()
    frame = model.getFrameId(f"{side}_sole", pin.FrameType.OP_FRAME)
    cols = robot.leg_index[side]
    v_index = [model.joints[model.getJointId(robot.joint_names[c])].idx_v for c in cols]
    kp = joint_servo_figures(robot)[0][cols]
    Q = robot.pin_configuration(
        base_configuration(pose_to_transform(traj.torso[samples])), traj.q[samples]
    )
    out = np.zeros((len(cols), 2))
    for q in Q:
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        MinvJt = np.linalg.solve(M, J.T)
        # the sole's wrench on the robot per unit joint torque: -(J M^-1 J^T)^-1 J M^-1
        W = -np.linalg.solve(J @ MinvJt, MinvJt.T)[:, v_index]
        out += np.stack([W[4], -W[3]], axis=1) * kp[:, None]  # (m_y, -m_x) / F_z: the CoP shift
    return out / (len(Q) * robot.mass * GRAVITY)


def _plane(
    shares: dict[str, float], s: dict[str, float], reach: float, edge: float
) -> dict[str, DerivedChannel]:
    """One plane's channels: ``reach`` the capture point's offset per rad/s (h/ω, m·s),
    ``edge`` the sole left (m), ``s`` each channel's CoP shift per rad (signed as its plane's
    ankle's)."""
    lever = sum(w * s[k] for k, w in shares.items())
    return {
        k: DerivedChannel(w * reach / lever, math.degrees(w * edge / lever), s[k])
        for k, w in shares.items()
    }


def support_feedback(
    robot: Robot, traj: Trajectory, supports: list[str], kick_name: str = ""
) -> SupportFeedback:
    """The support leg's channels for ``traj``'s single support (``supports``: one label per
    sample, ``left``, ``right`` or ``double``); :class:`KickDesignerError` naming ``kick_name``
    without single support."""
    labels = np.asarray(supports)
    sides = [s for s in ("left", "right") if (labels == s).any()]
    if not sides:
        raise KickDesignerError(
            f"kick {kick_name!r}: no single support: the support leg's channels rest on one foot"
        )
    edges = [_edge_distances(robot, traj, side, labels == side) for side in sides]
    across, along = min(e[0] for e in edges), min(e[1] for e in edges)
    z = float(traj.com[labels != "double", 2].mean())
    h = z - min(-float(leg_geometry(robot, side).ankle_to_sole[2]) for side in sides)
    omega = math.sqrt(GRAVITY / z)
    side = sides[0]
    on = np.flatnonzero(labels == side)
    response = sole_response(
        robot, traj, side, on[np.linspace(0, len(on) - 1, _SAMPLES).astype(int)]
    )
    s = {}
    for plane, ankle in ((0, "ankle"), (1, "ankle_roll")):
        sign = math.copysign(1.0, response[LEG_SLOTS[_JOINTS[ankle]], plane])
        for key in PITCH_SHARES if plane == 0 else ROLL_SHARES:
            s[key] = sign * float(response[LEG_SLOTS[_JOINTS[key]], plane])
    return SupportFeedback(
        mass_kg=robot.mass,
        com_height_m=z,
        com_over_ankle_m=h,
        omega=omega,
        edge_across_m=across,
        edge_along_m=along,
        channels={
            **_plane(PITCH_SHARES, s, h / omega, along),
            **_plane(ROLL_SHARES, s, h / omega, across),
        },
    )


def main(argv: list[str] | None = None) -> int:
    """``python -m designer.controllers.stabilizer_gains KICK.json [--json]``: the channels
    derived on a kick, as ``[stabilizer]`` lines (or JSON), with the figures they rest on."""
    ap = argparse.ArgumentParser(
        prog="python -m designer.controllers.stabilizer_gains", description=__doc__
    )
    ap.add_argument("kick", metavar="KICK.json")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    try:
        kick = load_kick(args.kick)
        robot = load_robot(kick.robot)
        traj = generate(kick, robot)
        derived = support_feedback(robot, traj, support_labels(kick, traj), kick.name)
    except KickDesignerError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(asdict(derived), indent=2))
        return 0
    figures = {k: v for k, v in asdict(derived).items() if k != "channels"}
    print("# " + ", ".join(f"{k} {v:.4g}" for k, v in figures.items()))
    for name, c in derived.channels.items():
        print(
            f"{name} = {{ gain = {c.gain:.4f}, max_deg = {c.max_deg:.2f} }}"
            f"  # CoP {c.cop_m_per_rad * math.pi / 180 * 1000:.2f} mm per deg"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
