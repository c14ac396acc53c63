"""Support polygons of a kick's elements (designer.validate.support_polygon)."""

from __future__ import annotations

import numpy as np
import pytest

from designer.kick.io import Kick, load_kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot, load_robot
from designer.validate.support_polygon import (
    element_support_polygons,
    margins_in,
    polygon_margin,
    support_polygon,
)

from ..conftest import KICKS

SHIPPED = [
    p.relative_to(KICKS).as_posix()
    for p in sorted(KICKS.glob("*/*.json"))
    if load_kick(p).type == "stationary"
]


def test_a_trajectorys_element_polygons_are_found_once(front_right: Kick, darwin: Robot) -> None:
    """The editor's plots and its validation ask for the same trajectory's polygons: the second
    gets the first's (read-only); another trajectory of the same kick its own, equal ones."""
    traj = generate(front_right, darwin)
    first = element_support_polygons(front_right, darwin, traj)
    assert element_support_polygons(front_right, darwin, traj) is first
    assert len(first) == len(front_right.elements)
    for i, (sel, poly) in enumerate(first):
        np.testing.assert_array_equal(sel, np.flatnonzero(traj.element == i))
        assert not sel.flags.writeable and not poly.flags.writeable
        e, last = front_right.elements[i], sel[-1]
        want = support_polygon(darwin, e.support, traj.left_foot[last], traj.right_foot[last])
        np.testing.assert_array_equal(poly, want)
    again = generate(front_right, darwin)
    other = element_support_polygons(front_right, darwin, again)
    assert other is not first
    for (s1, p1), (s2, p2) in zip(first, other, strict=True):
        np.testing.assert_array_equal(s1, s2)
        np.testing.assert_array_equal(p1, p2)


@pytest.mark.parametrize("name", SHIPPED)
def test_margins_in_gives_polygon_margins_figures_bit_for_bit(name: str) -> None:
    """Every polygon's edges at once, for the COM and for points scattered around it in one
    call: each element's :func:`polygon_margin` (its own polygon only) to the last bit, inside
    and outside (the figures validation prints and the goldens hold)."""
    kick = load_kick(KICKS / name)
    robot = load_robot(kick.robot)
    traj = generate(kick, robot)
    polygons = element_support_polygons(kick, robot, traj)
    com = np.asarray(traj.com[:, :2])
    scattered = com + np.random.default_rng(0).normal(0.0, 0.05, com.shape)
    together = margins_in(polygons, np.stack([com, scattered]))
    for points, margins in zip((com, scattered), together, strict=True):
        want = np.empty(len(points))
        for sel, poly in polygons:
            want[sel] = polygon_margin(poly, points[sel])
        assert (want < 0).any() or points is com  # the scattered points leave the polygons
        np.testing.assert_array_equal(margins, want)
        np.testing.assert_array_equal(margins_in(polygons, points), want)
