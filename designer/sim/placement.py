"""Where a ball offset may put the ball: never into the robot's feet.

:func:`~designer.sim.world.place_ball` puts the ball touching the kick foot's edge that faces the
strike axis, shifted by the caller's offset (dx forward, dy left; m). An offset that moves the
ball back into the foot starts the simulation with the ball inside it (MuJoCo then pushes it out
at the first step). :func:`ball_offset_problem` checks an offset against both soles' outlines at
the stance pose (stance frame, m): the ball's centre must stay at least its radius from each
outline (the feet are treated as prisms at least a ball radius tall, the conservative case).
"""

from __future__ import annotations

import numpy as np

from ..frames import FloatArray
from ..kick.io import Kick
from ..motion.strike import strike_axis
from ..robot.platform import Robot

TOLERANCE_M = 1e-9


def _sole_outline(robot: Robot, side: str) -> FloatArray:
    """The ``side`` sole's outline (k, 2) at the stance pose, stance frame, m."""
    pose = robot.stance_pose(f"{side}_foot")
    yaw = np.radians(pose.yaw)
    R = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    return np.array([pose.x, pose.y]) + robot.foot_polygon(side) @ R.T


def _clearance(point: FloatArray, polygon: FloatArray) -> float:
    """Signed distance (m) from ``point`` to the convex ``polygon`` (counter-clockwise):
    positive outside, negative inside."""
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", point - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    dist = float(np.min(np.linalg.norm(a + t[:, None] * ab - point, axis=1)))
    cross = ab[:, 0] * (point[1] - a[:, 1]) - ab[:, 1] * (point[0] - a[:, 0])
    return -dist if bool(np.all(cross >= 0.0)) else dist


def ball_centre(robot: Robot, kick: Kick, offset: tuple[float, float]) -> FloatArray:
    """The ball's centre (x, y) at the stance pose for ``offset``, stance frame, m (as
    :func:`~designer.sim.world.place_ball` computes it)."""
    side = kick.kick_foot
    pose = robot.stance_pose(f"{side}_foot")
    centre = np.array([pose.x, pose.y])
    u = np.asarray(strike_axis(kick), dtype=float)
    reach = float(((_sole_outline(robot, side) - centre) @ u).max())
    return centre + (reach + robot.ball.diameter_m / 2) * u + np.asarray(offset, dtype=float)


def _worst(robot: Robot, kick: Kick, offset: tuple[float, float]) -> tuple[float, str]:
    r = robot.ball.diameter_m / 2
    point = ball_centre(robot, kick, offset)
    return min(
        (_clearance(point, _sole_outline(robot, side)) - r, side) for side in ("left", "right")
    )


def ball_offset_problem(robot: Robot, kick: Kick, offset: tuple[float, float]) -> str | None:
    """Why ``offset`` (dx forward, dy left; m) puts the ball into a foot, with the limit along
    the strike axis; None when the ball clears both feet."""
    overlap, side = _worst(robot, kick, offset)
    if overlap >= -TOLERANCE_M:
        return None
    u = np.asarray(strike_axis(kick), dtype=float)
    along = float(np.asarray(offset) @ u)
    rest = np.asarray(offset, dtype=float) - along * u
    lo, hi = along, max(along, 0.0) + 0.5  # lo: inside a foot; hi: clear of both
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if _worst(robot, kick, tuple(rest + mid * u))[0] >= -TOLERANCE_M:
            hi = mid
        else:
            lo = mid
    axis = "DX" if abs(u[0]) > 0.5 else "DY"
    sign = float(u[0] if axis == "DX" else u[1])
    limit = round(hi * sign, 4) + 0.0  # no "-0.0000"
    rule = f"{axis} ≥ {limit:.4f} m" if sign > 0 else f"{axis} ≤ {limit:.4f} m"
    r = robot.ball.diameter_m / 2
    return (
        f"--ball-offset {offset[0]:g} {offset[1]:g} puts the ball {-overlap * 1000:.1f} mm into "
        f"the {side} foot: the ball (radius {r:.4f} m) must clear both soles, so with this "
        f"{'DY' if axis == 'DX' else 'DX'} the limit is {rule} (0 0 touches the "
        f"{kick.kick_foot} foot's striking edge)"
    )
