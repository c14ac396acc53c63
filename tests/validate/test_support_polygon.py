"""Support polygons of a kick's elements (designer.validate.support_polygon)."""

from __future__ import annotations

import numpy as np

from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from designer.validate.support_polygon import element_support_polygons, support_polygon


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
