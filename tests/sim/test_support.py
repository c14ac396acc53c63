"""The measured centre of pressure's support polygon (designer.sim.support) on a real scene."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.spatial import ConvexHull

from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from designer.sim.support import SupportMeter, hull_margin, point_margin
from designer.sim.world import place_robot, scene_for
from designer.validate.support_polygon import polygon_margin


def test_the_double_support_margin_is_that_of_the_feet_s_exact_hull(
    front_right: Kick, darwin: Robot
) -> None:
    """A robot standing on both feet: the measured margin is the CoP's distance to the edge of
    the hull of both soles' corners (Qhull's), the same for every meter."""
    scene = scene_for(darwin)
    model = scene.new_model()
    data = mujoco.MjData(model)
    traj = generate(front_right, darwin)
    place_robot(scene, model, data, traj.torso[0], traj.q[0])
    data.ctrl[scene.index.act_of_joint] = traj.q[0]
    mujoco.mj_step(model, data, nstep=300)
    weight = float(model.body_mass[1:].sum()) * 9.81
    meter = SupportMeter(scene, weight)
    first = meter.measure(model, data)
    second = SupportMeter(scene, weight).measure(model, data)
    assert second[1] == first[1] > 0  # standing on both feet, the CoP inside
    # the CoP alone (the recorder's) is the measurement's, bit for bit, from the same contacts
    assert np.array_equal(meter.cop(model, data), first[0])
    feet = meter.foot_contacts(model, data)
    # between the feet, the force-weighted mean of their contact points
    assert min(feet.sides) == 0 and max(feet.sides) == 1
    mean = np.average(data.contact.pos[feet.rows, :2], axis=0, weights=feet.forces)
    assert meter.cop(model, data, feet) == pytest.approx(mean, abs=1e-12)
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


def test_hull_margin_is_the_margin_of_qhull_s_hull() -> None:
    """Random corner sets and points in and out: the monotone chain's hull gives the margin of
    Qhull's hull bit for bit; and toes side by side (a corner 0.4 mm beyond the others' line, or
    0.4 mm inside it: Qhull's corner choice differs) each give their own exact hull's margin."""
    rng = np.random.default_rng(0)
    for _ in range(300):
        points = rng.uniform(-0.1, 0.1, size=(8, 2))
        x, y = rng.uniform(-0.12, 0.12, size=2)
        exact = points[ConvexHull(points).vertices]
        assert hull_margin(points.tolist(), x, y) == point_margin(exact.tolist(), x, y)
    right = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.06], [0.0, 0.06]]
    left = [[0.0, 0.08], [0.1004, 0.08], [0.1, 0.14], [0.0, 0.14]]
    toes = np.array(right + left)
    inside = toes.copy()
    inside[5, 0] = 0.0996
    for points in (toes, inside):
        exact = points[ConvexHull(points).vertices]
        for x, y in ((0.095, 0.07), (0.05, 0.07), (0.11, 0.07)):
            assert hull_margin(points.tolist(), x, y) == pytest.approx(
                point_margin(exact.tolist(), x, y), abs=1e-15
            )
    assert hull_margin(toes.tolist(), 0.1, 0.07) > hull_margin(inside.tolist(), 0.1, 0.07)


def test_no_cop_in_the_air(darwin: Robot) -> None:
    """A robot whose feet bear no weight has no CoP (NaN) and no margin."""
    scene = scene_for(darwin)
    model = scene.new_model()
    data = mujoco.MjData(model)
    torso = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # hung 1 m up: nothing touches the floor
    place_robot(scene, model, data, torso, np.zeros(model.nu))
    mujoco.mj_forward(model, data)
    meter = SupportMeter(scene, float(model.body_mass[1:].sum()) * 9.81)
    assert np.isnan(meter.cop(model, data)).all()
    cop, margin = meter.measure(model, data)
    assert np.isnan(cop).all() and np.isnan(margin)
