"""The measured centre of pressure's support polygon (designer.sim.support) on a real scene."""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from designer.sim import support
from designer.sim.support import HULL_STABLE_M, SupportMeter, stable_hull
from designer.sim.world import place_robot, scene_for
from designer.validate.support_polygon import polygon_margin


def test_the_double_support_hull_is_shared_by_every_meter_of_a_robot(
    front_right: Kick, darwin: Robot
) -> None:
    """Two runs' meters of one robot standing on both feet: the first finds which corners make
    the feet's hull (Qhull), the second reuses it; both give the margin of the exact hull."""
    scene = scene_for(darwin)
    model = scene.new_model()
    data = mujoco.MjData(model)
    traj = generate(front_right, darwin)
    place_robot(scene, model, data, traj.torso[0], traj.q[0])
    data.ctrl[scene.index.act_of_joint] = traj.q[0]
    mujoco.mj_step(model, data, nstep=300)
    weight = float(model.body_mass[1:].sum()) * 9.81
    support._HULLS.clear()
    first = SupportMeter(scene, weight).measure(model, data)
    assert len(support._HULLS) == 1
    second = SupportMeter(scene, weight).measure(model, data)
    assert len(support._HULLS) == 1  # the second meter found the first one's hull
    assert second[1] == first[1] > 0  # standing on both feet, the CoP inside
    corners = np.concatenate(
        [
            data.site_xpos[s, :2] + p @ data.site_xmat[s].reshape(3, 3)[:2, :2].T
            for s, p in zip(
                (scene.index.sole_sites["left"], scene.index.sole_sites["right"]),
                (darwin.foot_polygon("left"), darwin.foot_polygon("right")),
                strict=True,
            )
        ]
    )
    hull = corners[ConvexHull(corners).vertices]
    assert abs(first[1] - polygon_margin(hull, first[0][None])[0]) < 1e-12


def test_a_hull_choice_that_rounding_could_change_is_not_shared(darwin: Robot) -> None:
    """Two feet side by side, toes in line (a corner 0.4 mm beyond the line of the others): the
    hull's corner choice could change within the cache key's 1 mm, so it is not cached, and a
    placement seen first no longer decides the next one's hull (it did: 8 µm of ZMP margin
    between a fresh process and one that had simulated before); a clean square is cached."""
    square = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1], [0.05, 0.05]])
    assert sorted(stable_hull(square).tolist()) == [0, 1, 2, 3]
    right = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.06], [0.0, 0.06]]
    left = [[0.0, 0.08], [0.1004, 0.08], [0.1, 0.14], [0.0, 0.14]]
    toes = np.array(right + left)
    assert HULL_STABLE_M > 0.0004 and len(stable_hull(toes)) == 0
    inside = toes.copy()
    inside[5, 0] = 0.0996  # the same key to 1 mm, the corner now inside the hull
    meter = SupportMeter(scene_for(darwin), 1.0)
    support._HULLS.clear()
    meter._hull(toes)
    for points in (inside, toes):
        exact = points[ConvexHull(points).vertices]
        assert np.array_equal(meter._hull(points), exact)
