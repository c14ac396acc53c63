"""A gizmo drag as a pose edit: the frame the gizmo is drawn in, snapping, and one axis at a
time (stance frame, m; poses are kick-file poses, m and degrees; quaternions viser's wxyz).

A gizmo is drawn at its body's target pose, oriented with the body (*local*) or with the world
axes (*world*). A drag moves it along one of the axes shown or turns it about one; the pose it
gives is the pose at the drag's start moved by the gizmo's change, expressed in the frame shown:
a component that did not change (below :data:`STILL_M` / :data:`STILL_RAD`, the page's float
rounding) is the start's, exactly, so that dragging the x arrow changes x only. With snapping
the change in the frame shown is a whole number of :data:`SNAP_M` and its turn a whole number of
:data:`SNAP_DEG`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from scipy.spatial.transform import Rotation

from designer.frames import FloatArray, matrix_to_rpy, rpy_to_matrix, wxyz_to_matrix

GizmoFrame = Literal["world", "local"]
GIZMO_FRAMES: tuple[GizmoFrame, ...] = get_args(GizmoFrame)

SNAP_M = 0.001
SNAP_DEG = 1.0
STILL_M = 1e-5
"""A position change below this (m) in the frame shown is no change (the page's float32)."""
STILL_RAD = 1e-4
"""A turn below this (rad) is no turn."""


@dataclass(frozen=True)
class DragStart:
    """A drag's start: the body's pose (m, degrees), and the gizmo's position (m) and
    orientation (3×3) as drawn then."""

    pose: tuple[float, ...]
    position: FloatArray
    rotation: FloatArray


def gizmo_rotation(pose: tuple[float, ...], frame: GizmoFrame) -> FloatArray:
    """The orientation (3×3) a gizmo is drawn with for ``pose``: the body's, or the world's."""
    if frame == "world":
        return np.eye(3)
    return rpy_to_matrix(np.radians(pose[3:6]))


def _snap(values: FloatArray, step: float) -> FloatArray:
    return np.asarray(np.round(values / step) * step, dtype=float)


def dragged_pose(
    start: DragStart, position: FloatArray, wxyz: FloatArray, snap: bool
) -> tuple[float, ...]:
    """The body pose (m, degrees) a gizmo at ``position``, ``wxyz`` gives, dragged from
    ``start``: its move and turn in the frame it is drawn in (``start.rotation``), still
    components kept exactly, snapped when asked."""
    axes = start.rotation
    move = axes.T @ (np.asarray(position, dtype=float) - start.position)  # in the frame shown
    move[np.abs(move) < STILL_M] = 0.0
    if snap:
        move = _snap(move, SNAP_M)
    turn = wxyz_to_matrix(wxyz) @ axes.T  # the gizmo's turn, in world axes
    rotvec = Rotation.from_matrix(axes.T @ turn @ axes).as_rotvec()  # in the frame shown
    rotvec[np.abs(rotvec) < STILL_RAD] = 0.0
    if snap:
        angle = float(np.linalg.norm(rotvec))
        if angle > 0.0:
            rotvec *= np.radians(_snap(np.array([np.degrees(angle)]), SNAP_DEG)[0]) / angle
    p0 = np.asarray(start.pose[:3], dtype=float)
    xyz = p0 + axes @ move
    xyz = np.where(move == 0.0, p0, xyz) if frame_is_world(axes) else xyz
    if not rotvec.any():
        rpy = tuple(float(v) for v in start.pose[3:6])
    else:
        R = (
            axes
            @ Rotation.from_rotvec(rotvec).as_matrix()
            @ axes.T
            @ rpy_to_matrix(np.radians(start.pose[3:6]))
        )
        rpy = tuple(float(v) for v in np.degrees(matrix_to_rpy(R)))
    return (*(float(v) for v in xyz), *rpy)


def frame_is_world(axes: FloatArray) -> bool:
    """True when ``axes`` (3×3) are the world's."""
    return bool(np.allclose(axes, np.eye(3)))
