"""Measured ZMP: the centre of pressure of the feet on the ground, and its support margin."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import mujoco
import numpy as np

from ..frames import FloatArray
from ..kick.io import Kick
from .world import Scene

MIN_FOOT_FORCE_FRACTION = 0.02  # of the robot's weight, for a foot to count as supporting
ZMP_SAMPLE_S = 0.02  # the measured ZMP margin is sampled at 50 Hz


def point_margin(polygon: Sequence[Sequence[float]], x: float, y: float) -> float:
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


def hull_margin(points: Sequence[Sequence[float]], x: float, y: float) -> float:
    """Signed distance (m, > 0 inside) of the point (x, y) to the convex hull of ``points``
    ((x, y) pairs, m): :func:`point_margin` on the hull's polygon, counter-clockwise.

    The hull by Andrew's monotone chain on the corners sorted by (x, y), a corner dropped when
    it does not turn the chain left (cross product ≤ 0): for the feet's 8 corners on every
    measured tick, in plain floats, where a Qhull call (scipy) costs ~100 µs. Corners in line
    (the feet's toes side by side) give the same edge line whichever of them the chain keeps."""
    pts = sorted(map(tuple, points))

    def chain(ordered: list[tuple[float, ...]]) -> list[tuple[float, ...]]:
        out: list[tuple[float, ...]] = []
        for px, py in ordered:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (py - ay) - (by - ay) * (px - ax) > 0.0:
                    break
                out.pop()
            out.append((px, py))
        return out[:-1]

    hull = chain(pts) + chain(pts[::-1])
    return point_margin(hull, x, y)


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

    def cop(
        self, model: mujoco.MjModel, data: mujoco.MjData, feet: FootContacts | None = None
    ) -> FloatArray:
        """The CoP now (2,), m, world frame, as :meth:`measure` gives it, without the margin."""
        rows, _, forces = feet if feet is not None else self.foot_contacts(model, data)
        force = np.array(forces)
        total = float(force.sum())
        if total <= self.min_force:
            return np.full(2, math.nan)
        out: FloatArray = force @ data.contact.pos[rows, :2] / total
        return out

    def measure(
        self, model: mujoco.MjModel, data: mujoco.MjData, feet: FootContacts | None = None
    ) -> tuple[FloatArray, float]:
        """(CoP (2,) m, margin m) now; NaNs when no foot bears weight. ``feet``: this state's
        :meth:`foot_contacts`, when the caller has them."""
        feet = feet if feet is not None else self.foot_contacts(model, data)
        cop = self.cop(model, data, feet)
        if math.isnan(cop[0]):
            return cop, math.nan
        sides, forces = feet.sides, feet.forces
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
        x, y = float(cop[0]), float(cop[1])
        if len(corners) == 1:
            return cop, point_margin(corners[0].tolist(), x, y)
        return cop, hull_margin(np.concatenate(corners).tolist(), x, y)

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
