"""The stationary kick's support-leg gyro channels derived from the model (issue 22): the
``[stabilizer]`` ``ankle``, ``knee`` (pitch rate) and ``ankle_roll``, ``hip_roll`` (roll rate)
gains and limits from the robot's mass, its COM over single support, its sole and its servos.

A body rolling (or pitching) at θ̇ about the support ankle moves its centre of mass at h·θ̇
(h: the COM's height over the ankle axis), so its capture point lies h·θ̇/ω beyond the COM
(ω = √(g/z), z the COM's height over the ground). The support leg stops the capture point when
it puts the centre of pressure there: a moment m·g·h·θ̇/ω on the sole. The leg's joints of one
plane are in series, so the offsets of its channels add up in that moment (measured: the knee
channel at 3.5× the ankle's capture gain alone puts the unpushed kick's centre of pressure on the
sole's edge, designer/sim/README.md); a position servo of stiffness kp turns an offset into
kp × offset, so the plane's channels together ask m·g·h/(kp·ω) rad per rad/s. The sole carries
that moment only while the centre of pressure stays on it: at most m·g·d, d the COM's least
distance over single support to the nearer sole edge across (roll) or along (pitch) the foot,
so the channels together ask at most m·g·d/kp rad; beyond it the foot only rocks on its edge.
Each plane's gain and limit are shared between its two channels in the ratio of the paper's
authors' BasicKick gains (Config_OP_Kick.lua: ankleImuParamX 0.2, kneeImuParamX 0.7;
ankleImuParamY 0.7, hipImuParamY 0.3; ../shared/upenn/authors_2012.toml).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..motion.trajectory import Trajectory
from ..motion.zmp import GRAVITY
from ..robot.ik import leg_geometry
from ..robot.platform import Robot

PITCH_SHARES = {"ankle": 0.2, "knee": 0.7}
"""The authors' kick pitch-rate gains (ankleImuParamX, kneeImuParamX): the split of the pitch
plane's gain and limit."""
ROLL_SHARES = {"ankle_roll": 0.7, "hip_roll": 0.3}
"""The authors' kick roll-rate gains (ankleImuParamY, hipImuParamY): the split in roll."""


@dataclass(frozen=True)
class DerivedChannel:
    """One channel from the model: ``gain`` rad per rad/s, ``max_deg`` its limit, deg."""

    gain: float
    max_deg: float


@dataclass(frozen=True)
class SupportFeedback:
    """The support leg's gyro channels derived from one kick's single support, and the figures
    they rest on (SI: kg, m, 1/s, N·m/rad). ``channels`` by ``[stabilizer]`` key."""

    mass_kg: float
    com_height_m: float  # z: the COM over the ground, mean over single support
    com_over_ankle_m: float  # h: the COM over the ankle axis
    omega: float  # √(g/z), 1/s
    kp: float  # the servo's position gain, N·m/rad
    edge_across_m: float  # least COM distance to the sole's nearer side edge
    edge_along_m: float  # least COM distance to the sole's heel or toe edge
    plane_gain: float  # m·g·h / (kp·ω): each plane's channels together, rad per rad/s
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


def _shared(gain: float, limit_deg: float, shares: dict[str, float]) -> dict[str, DerivedChannel]:
    total = sum(shares.values())
    return {k: DerivedChannel(gain * w / total, limit_deg * w / total) for k, w in shares.items()}


def support_feedback(robot: Robot, traj: Trajectory, supports: list[str]) -> SupportFeedback:
    """The support leg's channels for ``traj``'s single support (``supports``: one label per
    sample, ``left``, ``right`` or ``double``); :class:`ValueError` without single support."""
    labels = np.asarray(supports)
    sides = [s for s in ("left", "right") if (labels == s).any()]
    if not sides:
        raise ValueError("no single support: the support leg's channels rest on one foot")
    m, kp = robot.mass, robot.spec.servo.kp
    edges = [_edge_distances(robot, traj, side, labels == side) for side in sides]
    across, along = min(e[0] for e in edges), min(e[1] for e in edges)
    z = float(traj.com[labels != "double", 2].mean())
    h = z - min(-float(leg_geometry(robot, side).ankle_to_sole[2]) for side in sides)
    omega = math.sqrt(GRAVITY / z)
    gain = m * GRAVITY * h / (kp * omega)
    budget = m * GRAVITY / kp  # rad of offset per m of centre-of-pressure travel
    return SupportFeedback(
        mass_kg=m,
        com_height_m=z,
        com_over_ankle_m=h,
        omega=omega,
        kp=kp,
        edge_across_m=across,
        edge_along_m=along,
        plane_gain=gain,
        channels={
            **_shared(gain, math.degrees(budget * along), PITCH_SHARES),
            **_shared(gain, math.degrees(budget * across), ROLL_SHARES),
        },
    )
