"""The simulated world: scene contents, placement at stance, and the ball's rolling resistance."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.robot.platform import list_robots, load_robot
from designer.sim.world import (
    BALL,
    FLOOR,
    park_ball,
    place_ball,
    place_robot,
    scene_for,
    toe_line,
)


def _stance_kick(robot_id: str) -> Kick:
    robot = load_robot(robot_id)
    poses = {b: robot.stance_pose(b).model_dump() for b in ("left_foot", "torso", "right_foot")}
    return Kick.model_validate(
        {
            "format": "kick-designer.kick/1",
            "name": "stand",
            "robot": robot_id,
            "type": "stationary",
            "kick_foot": "right",
            "elements": [{"support": "double", "duration": 0.2, **poses}],
        }
    )


def test_scene_has_ball_of_platform_size_and_turf() -> None:
    robot = load_robot("darwin_op")
    scene = scene_for(robot)
    m = scene.model
    ball = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, BALL)
    assert m.geom_size[ball, 0] == pytest.approx(robot.ball.diameter_m / 2)
    body = m.geom_bodyid[ball]
    assert m.body_mass[body] == pytest.approx(robot.ball.mass_kg)
    # sliding and torsional friction; the rolling resistance is loop.RollingResistance's torque
    assert m.geom_condim[ball] == 4 and m.pair_dim[0] == 4
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, FLOOR) >= 0
    assert m.npair == 1
    assert 0.001 <= m.opt.timestep <= 0.002
    assert scene_for(robot) is scene  # cached


@pytest.mark.parametrize("robot_id", list_robots())
def test_robot_stands_settled_at_stance_with_ball_at_toe(robot_id: str) -> None:
    robot = load_robot(robot_id)
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    traj = generate(_stance_kick(robot_id), robot)
    place_robot(scene, model, data, traj.torso[0], traj.q[0])
    park_ball(scene, data)
    for side in ("left", "right"):
        assert data.site_xpos[scene.index.sole_sites[side]][2] == pytest.approx(0.0, abs=1e-6)
    data.ctrl[:] = 0.0
    data.ctrl[scene.index.act_of_joint] = traj.q[0]
    mujoco.mj_step(model, data, nstep=300)
    torso = data.site_xpos[scene.index.torso_site]
    assert torso[2] == pytest.approx(traj.torso[0, 2], rel=0.05)  # servo sag only
    centre = place_ball(scene, model, data, "right", (0.0, 0.0))
    toe_x, foot_y = toe_line(scene, data, "right")
    assert centre[0] == pytest.approx(toe_x + scene.ball_radius, abs=1e-5)
    assert centre[1] == pytest.approx(foot_y, abs=1e-5)
    assert centre[2] == pytest.approx(scene.ball_radius)


def test_surface_friction_governs_the_feet_and_the_ball_its_robot_contacts() -> None:
    """The floor's priority gives the surface's friction to foot contacts (MuJoCo would take the
    larger of the two geoms'); the ball's priority gives its own contact to the robot."""
    robot = load_robot("darwin_op")
    m = scene_for(robot).model
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, FLOOR)
    ball = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, BALL)
    feet = scene_for(robot).index.foot_geoms["right"]
    assert m.geom_priority[floor] > m.geom_priority[feet].max()
    assert m.geom_priority[ball] > m.geom_priority[floor]
    assert m.geom_friction[floor, 0] == pytest.approx(robot.surface.sliding_friction.nominal)
    assert m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL  # MuJoCo's default: the walk's


def test_point_margin_matches_the_validators_margin():
    import numpy as np

    from designer.sim.support import point_margin
    from designer.validate.support_polygon import convex_hull, polygon_margin

    rng = np.random.default_rng(4)
    poly = convex_hull(rng.uniform(-0.1, 0.1, size=(12, 2)))
    for p in rng.uniform(-0.15, 0.15, size=(20, 2)):
        expected = polygon_margin(poly, p[None])[0]
        assert abs(point_margin(poly.tolist(), float(p[0]), float(p[1])) - expected) < 1e-12


def test_support_meter_with_the_weight_spread_thin_over_both_feet() -> None:
    """Neither foot over the support threshold while both together are (a landing or falling
    robot): a centre of pressure, no margin, no exception."""
    from designer.sim.support import SupportMeter

    robot = load_robot("darwin_op")
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    traj = generate(_stance_kick("darwin_op"), robot)
    place_robot(scene, model, data, traj.torso[0], traj.q[0])
    data.ctrl[scene.index.act_of_joint] = traj.q[0]
    mujoco.mj_step(model, data, nstep=300)
    weight = float(model.body_mass[1:].sum()) * 9.81
    meter = SupportMeter(scene, weight)
    cop, margin = meter.measure(model, data)
    assert np.all(np.isfinite(cop)) and margin > 0  # standing on both feet
    meter.min_force = 0.6 * weight  # each foot carries about half
    cop, margin = meter.measure(model, data)
    assert np.all(np.isfinite(cop)) and np.isnan(margin)
