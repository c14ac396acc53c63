"""designer.sim.loop.ImpactWindow: the one rule for finer physics steps near the ball that
simulate, walk --preview-kick and play share."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from designer import load_robot
from designer.errors import OptionError
from designer.sim.loop import IMPACT_SUBSTEPS, ImpactWindow
from designer.sim.world import TIMESTEP_S, Scene, scene_for


def _ball_at(
    scene: Scene, model: mujoco.MjModel, data: mujoco.MjData, xyz: tuple[float, float, float]
) -> None:
    a = scene.index.ball_qpos
    data.qpos[a : a + 3] = xyz
    data.qpos[a + 3 : a + 7] = (1.0, 0.0, 0.0, 0.0)
    mujoco.mj_forward(model, data)


def test_the_steps_are_finer_only_while_the_robot_could_meet_the_ball() -> None:
    robot = load_robot("darwin_op")
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    foot = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "r_foot")
    half_length = float(model.geom_size[foot][0])
    r = scene.ball_radius
    _ball_at(scene, model, data, (1.0, 1.0, r))  # far away
    window = ImpactWindow(data, scene.index)
    dt, n, near = window.steps(model, data, TIMESTEP_S, 8)
    assert (dt, n, near) == (TIMESTEP_S, 8, False) and model.opt.timestep == TIMESTEP_S
    # (the robot hangs at the model's origin pose: the ball 2 mm ahead of its foot's front face)
    x, y, z = (float(v) for v in data.geom_xpos[foot])
    _ball_at(scene, model, data, (x + half_length + r + 0.002, y, z))
    window = ImpactWindow(data, scene.index)
    dt, n, near = window.steps(model, data, TIMESTEP_S, 8)
    assert near and n == 8 * IMPACT_SUBSTEPS
    assert dt == pytest.approx(TIMESTEP_S / IMPACT_SUBSTEPS) and model.opt.timestep == dt
    assert not window.steps(model, data, TIMESTEP_S, 8, watch=False)[2]  # ball not in play
    assert np.isfinite(data.qpos).all()


def test_a_bad_substep_count_is_refused_by_name() -> None:
    robot = load_robot("darwin_op")
    scene = scene_for(robot)
    data = mujoco.MjData(scene.new_model())
    with pytest.raises(OptionError, match="impact_substeps 0: must be a whole number"):
        ImpactWindow(data, scene.index, 0)
