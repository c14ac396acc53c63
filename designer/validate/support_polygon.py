"""Support polygons of a kick's feet on the ground (m, stance frame) and the signed margin of
ground points inside them (m, positive inside)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from ..cache import RobotCache, readonly
from ..frames import FloatArray, IntArray, pose_to_transform
from ..kick.io import Kick
from ..motion.trajectory import Trajectory
from ..robot.platform import Robot

SUPPORT_POLYGONS_PER_ROBOT = 512
"""Support polygons :func:`support_polygon` keeps per robot (by support and sole poses: an edit
that moves no foot, and every sample of a double support whose feet stand still, reuse them)."""

_SUPPORT_POLYGONS: RobotCache[FloatArray] = RobotCache(
    "support polygons", SUPPORT_POLYGONS_PER_ROBOT, 8
)


def support_polygon(robot: Robot, support: str, left: FloatArray, right: FloatArray) -> FloatArray:
    """Support polygon vertices (k, 2) in the ground plane for sole poses (6,) in m/rad
    (read-only: shared)."""
    key = (
        support,
        *np.asarray(left, dtype=float).tolist(),
        *np.asarray(right, dtype=float).tolist(),
    )
    return _SUPPORT_POLYGONS.get(robot, lambda: _support_polygon(robot, support, left, right), key)


def _support_polygon(robot: Robot, support: str, left: FloatArray, right: FloatArray) -> FloatArray:
    points = []
    for side, pose in (("left", left), ("right", right)):
        if support in (side, "double"):
            T = pose_to_transform(pose)
            poly = robot.foot_polygon(side)
            points.append(poly @ T[:2, :2].T + T[:2, 3])
    pts = np.concatenate(points)
    return readonly(pts if len(points) == 1 else convex_hull(pts))


def polygon_margin(vertices: FloatArray, points: FloatArray) -> FloatArray:
    """Signed distance (n,) of points (n, 2) inside a convex polygon whose vertices (k, 2) run
    counter-clockwise: > 0 inside (the distance to the nearest edge), m.

    With unit outward edge normals n_j, margin = −max_j n_j·(p − v_j).
    """
    normals, offsets = edge_planes(vertices)
    return -(points @ normals.T - offsets).max(axis=1)


def edge_planes(vertices: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The unit outward normals n_j (k, 2) of a counter-clockwise convex polygon's edges and
    their offsets n_j·v_j (k,), m: a point p is inside where every n_j·p − n_j·v_j ≤ 0."""
    return _planes(vertices, np.roll(vertices, -1, axis=0))


def _planes(vertices: FloatArray, following: FloatArray) -> tuple[FloatArray, FloatArray]:
    """:func:`edge_planes` of the edges from ``vertices`` (k, 2) to ``following`` (k, 2)."""
    edges = following - vertices
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return normals, np.einsum("kd,kd->k", normals, vertices)


def convex_hull(points: FloatArray) -> FloatArray:
    """Vertices (k, 2) of the convex hull of ground points (n, 2), counter-clockwise (Qhull)."""
    return points[ConvexHull(points).vertices]


ELEMENT_POLYGONS_PER_ROBOT = 8
"""Trajectories whose :func:`element_support_polygons` are kept per robot (the editor's plots
and its validation ask for the same trajectory's, one after the other)."""

_ELEMENT_POLYGONS: RobotCache[tuple[Kick, Trajectory, list[tuple[IntArray, FloatArray]]]] = (
    RobotCache("element support polygons", ELEMENT_POLYGONS_PER_ROBOT, 8)
)


def element_support_polygons(
    kick: Kick, robot: Robot, traj: Trajectory
) -> list[tuple[IntArray, FloatArray]]:
    """Per element: its samples (indices) and its support polygon (k, 2), m, from the sole poses
    at the element's end (a supporting foot does not move, see
    :func:`designer.validate.report.check_support`). Kept for the last few trajectories of the
    robot (by identity: an entry holds its kick and trajectory, whose ids no other object then
    takes); read-only: shared."""
    held = _ELEMENT_POLYGONS.get(
        robot,
        lambda: (kick, traj, _element_support_polygons(kick, robot, traj)),
        (id(kick), id(traj)),
    )
    if held[0] is kick and held[1] is traj:
        return held[2]
    return _element_support_polygons(kick, robot, traj)


def _element_support_polygons(
    kick: Kick, robot: Robot, traj: Trajectory
) -> list[tuple[IntArray, FloatArray]]:
    out = []
    for i, element in enumerate(kick.elements):
        sel = readonly(np.flatnonzero(traj.element == i))
        if sel.size:
            last = sel[-1]
            poly = support_polygon(
                robot, element.support, traj.left_foot[last], traj.right_foot[last]
            )
            out.append((sel, poly))
    return out


def margins_in(polygons: list[tuple[IntArray, FloatArray]], points: FloatArray) -> FloatArray:
    """Margin (…, n) of ground points (…, n, 2) inside the support polygons of
    :func:`element_support_polygons` (each over its samples), m: :func:`polygon_margin`'s
    figures, every polygon's edges at once."""
    vertices = np.concatenate([poly for _, poly in polygons])
    sizes = np.array([len(poly) for _, poly in polygons])
    owner = np.repeat(np.arange(len(polygons)), sizes)
    following = np.arange(1, len(vertices) + 1)
    following[np.cumsum(sizes) - 1] -= sizes  # each polygon's last vertex closes on its first
    normals, offsets = _planes(vertices, vertices[following])
    polygon = np.empty(points.shape[-2], dtype=np.intp)
    for k, (sel, _) in enumerate(polygons):
        polygon[sel] = k
    distance = points @ normals.T - offsets
    # another element's edges do not bound a sample's margin
    return -np.where(owner[None, :] != polygon[:, None], -np.inf, distance).max(axis=-1)
