"""Servos: platform gain and torque limit in the model, the speed limit on the goal, sensors."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from designer.frames import matrix_to_rpy, wxyz_to_matrix
from designer.platform import load_robot
from designer.sim.sensors import read_sensors
from designer.sim.servo import ServoBank, ServoParams, apply_back_emf, apply_servo_params
from designer.sim.world import scene_for


@pytest.fixture(scope="module")
def robot():
    return load_robot("darwin_op")


def test_params_come_from_the_platform(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    params = ServoParams.from_platform(robot, model.nu)
    apply_servo_params(model, params)
    s = robot.spec.servo
    assert np.allclose(model.actuator_gainprm[:, 0], s.kp)
    assert np.allclose(model.actuator_biasprm[:, 1], -s.kp)
    assert np.allclose(model.actuator_forcerange[:, 1], s.stall_torque_nm)
    scaled = params.scaled(np.full(model.nu, 1.1))
    assert np.allclose(scaled.kp, 1.1 * s.kp)
    assert scene.model.actuator_gainprm[0, 0] != pytest.approx(1.1 * s.kp)  # template untouched


def test_goal_moves_no_faster_than_the_speed_limit(robot) -> None:
    scene = scene_for(robot)
    nu = scene.model.nu
    params = ServoParams.from_platform(robot, nu)
    dt = 0.002
    bank = ServoBank(params, scene.index.act_of_joint, dt)
    bank.reset(np.zeros(nu))
    target = np.zeros(nu)
    target[0] = 1.0  # a far jump on one joint
    target[1] = 0.001  # a small one, reached at once
    rows = bank.ramp(target, 5)
    a0, a1 = scene.index.act_of_joint[0], scene.index.act_of_joint[1]
    step = robot.spec.servo.speed_limit_rad_s * dt
    assert np.allclose(np.diff(rows[:, a0]), step)
    assert rows[-1, a0] == pytest.approx(5 * step)
    assert np.allclose(rows[:, a1], 0.001)
    # the goal keeps moving from where it got to
    rows2 = bank.ramp(target, 5)
    assert rows2[-1, a0] == pytest.approx(10 * step)


def test_geared_joints_goals_move_at_their_own_speed_limit() -> None:
    nimbro = load_robot("nimbro_op2x")
    scene = scene_for(nimbro)
    params = ServoParams.from_platform(nimbro, scene.model.nu)
    j = nimbro.joint_names.index("right_hip_roll")
    k = nimbro.joint_names.index("right_knee_pitch")
    act = scene.index.act_of_joint
    assert params.speed_limit[act[j]] == pytest.approx(2.04)
    assert params.speed_limit[act[k]] == pytest.approx(4.08)
    bank = ServoBank(params, act, 0.002)
    bank.reset(np.zeros(len(nimbro.joint_names)))
    rows = bank.ramp(np.ones(len(nimbro.joint_names)), 5)
    assert rows[-1, act[j]] == pytest.approx(5 * 2.04 * 0.002)
    assert rows[-1, act[k]] == pytest.approx(5 * 4.08 * 0.002)


def test_back_emf_damping_is_stall_torque_over_no_load_speed(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    params = ServoParams.from_platform(robot, model.nu)
    dof = model.jnt_dofadr[model.actuator_trnid[:, 0]]
    assert np.allclose(model.dof_damping[dof], 0.3)  # darwin_op's model.xml
    apply_back_emf(model, params)
    assert np.allclose(model.dof_damping[dof], 2.5 / 5.76)
    # at the no-load speed the saturated drive torque and the damping cancel: the DC motor line
    assert params.torque_limit[0] - model.dof_damping[dof[0]] * 5.76 == pytest.approx(0.0)
    assert scene.model.dof_damping[dof[0]] == pytest.approx(0.3)  # template untouched


def test_torque_limit_caps_the_actuator_force(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    apply_servo_params(model, ServoParams.from_platform(robot, model.nu))
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    data.qpos[2] = 1.0  # floating in the air
    data.ctrl[:] = data.qpos[model.jnt_qposadr[model.actuator_trnid[:, 0]]] + 1.0  # far targets
    mujoco.mj_step(model, data)
    assert np.abs(data.actuator_force).max() == pytest.approx(robot.spec.servo.stall_torque_nm)


def test_imu_sensors_read_gravity_and_rotation(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    angle = math.radians(10)
    data.qpos[2] = 1.0
    data.qpos[3:7] = (math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)  # pitch 10°
    data.qvel[4] = 0.5  # pitch rate
    model.opt.gravity[:] = (0.0, 0.0, -9.81)
    mujoco.mj_forward(model, data)
    s = read_sensors(scene.index, data, 0.0)
    assert s.gyro[1] == pytest.approx(0.5, abs=1e-6)
    assert matrix_to_rpy(wxyz_to_matrix(s.quat))[1] == pytest.approx(angle, abs=1e-6)
    assert s.q.shape == (len(robot.joint_names),)
