"""Measured ZMP: the centre of pressure of the feet on the ground, and its support margin."""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from ..cache import RobotCache, readonly
from ..frames import FloatArray, IntArray
from ..kick.io import Kick
from .world import Scene

MIN_FOOT_FORCE_FRACTION = 0.02  # of the robot's weight, for a foot to count as supporting
ZMP_SAMPLE_S = 0.02  # the measured ZMP margin is sampled at 50 Hz
HULLS_PER_ROBOT = 4096
"""Which corners make the two feet's convex hull (:meth:`SupportMeter._hull`), kept per robot
across runs by the feet's relative placement (a kick's double supports need about 11)."""

_HULLS: RobotCache[IntArray] = RobotCache("double-support hull vertices", HULLS_PER_ROBOT, 8)


def point_margin(polygon: list[list[float]], x: float, y: float) -> float:
    """Signed distance (m) of the point (x, y) inside a counter-clockwise convex polygon, > 0
    inside: the same quantity as :func:`designer.validate.support_polygon.polygon_margin`, for one
    point and a handful of vertices, where plain floats beat numpy's per-call overhead."""
    best = math.inf
    x0, y0 = polygon[-1]
    for x1, y1 in polygon:
        ex, ey = x1 - x0, y1 - y0
        best = min(best, (ex * (y - y0) - ey * (x - x0)) / math.hypot(ex, ey))
        x0, y0 = x1, y1
    return best


HULL_STABLE_M = 0.002
"""A corner this near the line through a hull edge (m) could be in or out of the hull once the
corners move by the cache key's 1 mm rounding (:meth:`SupportMeter._hull`)."""


def stable_hull(points: FloatArray) -> IntArray:
    """Indices of the convex hull's vertices of ``points`` (n, 2) m, counter-clockwise, if every
    other corner lies farther than :data:`HULL_STABLE_M` from the lines through the hull's
    edges (the choice holds under the cache's rounding); else an empty array. With ROBOTIS'
    soles (darwin_op) the feet's toe corners lie nearly in line: the choice taken from the
    first run's corners made a trial's ZMP margin differ by 8 µm between a fresh worker and a
    process that had simulated before."""
    vertices = np.asarray(ConvexHull(points).vertices, dtype=np.intp)
    a = points[vertices]
    edge = np.roll(a, -1, axis=0) - a
    rel = points[None, :, :] - a[:, None, :]
    cross = edge[:, None, 0] * rel[..., 1] - edge[:, None, 1] * rel[..., 0]
    dist = np.abs(cross) / np.linalg.norm(edge, axis=1)[:, None]
    ends = np.zeros(dist.shape, dtype=bool)
    k = np.arange(len(vertices))
    ends[k, vertices] = True
    ends[k, np.roll(vertices, -1)] = True
    stable = bool(np.all(ends | (dist > HULL_STABLE_M)))
    return vertices if stable else np.zeros(0, dtype=np.intp)


def single_support_spans(kick: Kick) -> tuple[tuple[float, float, str], ...]:
    """(start s, end s, support side) of each element of ``kick`` that stands on one foot, in
    kick time (0 at the kick command)."""
    spans = []
    t = 0.0
    for element in kick.elements:
        if element.support in ("left", "right"):
            spans.append((t, t + element.duration, str(element.support)))
        t += element.duration
    return tuple(spans)


class FootContacts(NamedTuple):
    """The feet's contacts with the floor at one state: their ``rows`` in ``data.contact``, their
    ``sides`` (0 left, 1 right) and normal ``forces`` (N), in MuJoCo's contact order."""

    rows: list[int]
    sides: list[int]
    forces: list[float]


class SupportMeter:
    """Centre of pressure and support margin of one scene, read from MuJoCo's contacts."""

    def __init__(self, scene: Scene, weight_n: float) -> None:
        self.scene = scene
        ix = scene.index
        ngeom = scene.model.ngeom
        # side_of_pair[g1, g2]: 0 left foot, 1 right foot on the floor, -1 any other contact
        self.side_of_pair = np.full((ngeom, ngeom), -1, dtype=np.int8)
        for k, side in enumerate(("left", "right")):
            feet = np.asarray(ix.foot_geoms[side], dtype=int)
            self.side_of_pair[ix.floor_geom, feet] = k
            self.side_of_pair[feet, ix.floor_geom] = k
        self._pairs: list[list[int]] = self.side_of_pair.tolist()
        self.sites = [ix.sole_sites["left"], ix.sole_sites["right"]]
        self.polygons = [scene.robot.foot_polygon(side) for side in ("left", "right")]
        self.min_force = MIN_FOOT_FORCE_FRACTION * weight_n
        self._f = np.zeros(6)

    def foot_contacts(self, model: mujoco.MjModel, data: mujoco.MjData) -> FootContacts:
        """The feet's contacts with the floor now (MuJoCo's contact order)."""
        rows: list[int] = []
        sides: list[int] = []
        forces: list[float] = []
        n = data.ncon
        if n:
            pairs, f = self._pairs, self._f
            # plain lists: a handful of contacts, where numpy's per-call cost rules
            for i, (g1, g2) in enumerate(data.contact.geom[:n].tolist()):
                side = pairs[g1][g2]
                if side >= 0:
                    mujoco.mj_contactForce(model, data, i, f)
                    rows.append(i)
                    sides.append(side)
                    forces.append(float(f[0]))
        return FootContacts(rows, sides, forces)

    def measure(
        self, model: mujoco.MjModel, data: mujoco.MjData, feet: FootContacts | None = None
    ) -> tuple[FloatArray, float]:
        """(CoP (2,) m, margin m) now; NaNs when no foot bears weight. ``feet``: this state's
        :meth:`foot_contacts`, when the caller has them."""
        rows, sides, forces = feet if feet is not None else self.foot_contacts(model, data)
        force = np.array(forces)
        total = float(force.sum())
        if total <= self.min_force:
            return np.full(2, math.nan), math.nan
        cop = force @ data.contact.pos[rows, :2] / total
        per_foot = [0.0, 0.0]  # summed in contact order, as numpy.bincount does
        for side, x in zip(sides, forces, strict=True):
            per_foot[side] += x
        corners = [
            data.site_xpos[site, :2] + poly @ data.site_xmat[site].reshape(3, 3)[:2, :2].T
            for k, (site, poly) in enumerate(zip(self.sites, self.polygons, strict=True))
            if per_foot[k] > self.min_force
        ]
        if not corners:  # weight spread thin over both feet (a robot landing or falling)
            return cop, math.nan
        polygon = corners[0] if len(corners) == 1 else self._hull(np.concatenate(corners))
        return cop, point_margin(polygon.tolist(), float(cop[0]), float(cop[1]))

    def single_support(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        side: str,
        feet: FootContacts | None = None,
    ) -> tuple[float, float]:
        """(margin m, tilt deg) of the ``side`` foot standing alone now (``feet`` as in
        :meth:`measure`).

        margin: the signed distance (> 0 inside) of the centre of pressure of the foot's ground
        contacts to the edge of its sole outline, both in the sole's own plane (0 when the foot
        rocks on an edge: the pressure is all on it); tilt: the angle between the sole's normal
        and the vertical. Both NaN unless the foot bears weight and the other foot none (over
        ``MIN_FOOT_FORCE_FRACTION`` of the robot's weight)."""
        rows, sides, forces = feet if feet is not None else self.foot_contacts(model, data)
        k = 0 if side == "left" else 1
        force = [0.0, 0.0]
        mx = my = 0.0
        pos = data.contact.pos
        for i, on, f in zip(rows, sides, forces, strict=True):
            force[on] += f
            if on == k:
                px, py = pos[i, :2].tolist()
                mx, my = mx + f * px, my + f * py
        if force[k] <= self.min_force or force[1 - k] > self.min_force:
            return math.nan, math.nan
        site = self.sites[k]
        R = data.site_xmat[site].reshape(3, 3)
        # the centre of pressure (on the ground) seen from the sole, in the sole's plane
        cop = np.array([mx / force[k], my / force[k], 0.0])
        local = R.T @ (cop - data.site_xpos[site])
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, float(R[2, 2])))))
        margin = point_margin(self.polygons[k].tolist(), float(local[0]), float(local[1]))
        return margin, tilt

    def _hull(self, points: FloatArray) -> FloatArray:
        """Convex hull of both feet's corners; which corners make the hull is cached for the
        robot (every run's meter shares it) while the corners keep their places relative to each
        other to 1 mm, unless that choice could change within the 1 mm (:func:`stable_hull`):
        then Qhull finds it from the exact corners each time (the hull itself always uses the
        exact corners), so no figure depends on which run saw the placement first."""
        key = np.round(points - points[0], 3).tobytes()
        vertices = _HULLS.get(self.scene.robot, lambda: readonly(stable_hull(points)), key)
        return points[vertices if len(vertices) else ConvexHull(points).vertices]
