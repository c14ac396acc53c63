"""Servos: platform gain and torque limit in the model, the speed limit on the goal, sensors."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from designer.errors import OptionError
from designer.frames import matrix_to_rpy, wxyz_to_matrix
from designer.robot.platform import load_robot
from designer.robot.servo_line import (
    ServoBank,
    ServoParams,
    check_servo_model,
    joint_speed_limits,
    motor_line,
)
from designer.sim.sensors import read_sensors
from designer.sim.servo import apply_servo_params
from designer.sim.world import scene_for

from ..conftest import ROOT


@pytest.fixture(scope="module")
def robot():
    return load_robot("darwin_op")


def test_params_come_from_the_platform(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    params = ServoParams.from_platform(robot, model.nu, "ideal")
    apply_servo_params(model, params)
    s = robot.spec.servo
    assert np.allclose(model.actuator_gainprm[:, 0], s.kp)
    assert np.allclose(model.actuator_biasprm[:, 1], -s.kp)
    assert np.allclose(model.actuator_forcerange[:, 1], s.stall_torque_nm)
    dof = model.jnt_dofadr[model.actuator_trnid[:, 0]]
    assert np.allclose(model.dof_damping[dof], 0.3)  # the ideal model keeps model.xml's joints
    scaled = params.scaled(np.full(model.nu, 1.1))
    assert np.allclose(scaled.kp, 1.1 * s.kp)
    assert scene.model.actuator_gainprm[0, 0] != pytest.approx(1.1 * s.kp)  # template untouched


def test_the_default_servo_is_the_mx28_motor_at_11_1_v(robot) -> None:
    """darwin_op's default servos: 2.3 N·m stall and 5.24 rad/s no-load (MX-28 at 11.1 V),
    back-EMF damping 2.3 / 5.24 N·m·s/rad, the README's armature and friction."""
    scene = scene_for(robot)
    model = scene.new_model()
    params = ServoParams.from_platform(robot, model.nu)
    assert params.model == "dc"
    apply_servo_params(model, params)
    dof = model.jnt_dofadr[model.actuator_trnid[:, 0]]
    assert np.allclose(model.actuator_forcerange[:, 1], 2.3)
    assert np.allclose(params.speed_limit, 5.24)
    assert np.allclose(model.dof_damping[dof], 2.3 / 5.24)
    # the estimate the walk was fitted under (BAM's identified MX-64 x 2.5 / 6.0, 0.005, lies in
    # its range 0.002-0.008: simulate --uncertainty)
    assert np.allclose(model.dof_armature[dof], 0.002)
    assert np.allclose(model.dof_frictionloss[dof], 0.04)
    assert scene.model.dof_damping[dof[0]] == pytest.approx(0.3)  # template untouched
    with pytest.raises(OptionError, match="servo_model 'x'"):
        check_servo_model("x")


def test_geared_multi_servo_joints_keep_their_multiples_under_the_dc_model() -> None:
    nimbro = load_robot("nimbro_op2x")
    nu = nimbro.mj_model.nu
    ideal = ServoParams.from_platform(nimbro, nu, "ideal")
    dc = ServoParams.from_platform(nimbro, nu)
    assert np.allclose(dc.torque_limit, ideal.torque_limit)  # [servo.motor] = [servo] at 12 V
    assert dc.damping is not None
    # hip roll: two servos through 2:1, 39.6 N·m and 2.04 rad/s: 19.4 N·m·s/rad (2 x 2² x 9.9/4.08)
    a = nimbro.joint_names.index("right_hip_roll")
    act = scene_for(nimbro).index.act_of_joint[a]
    assert dc.damping[act] == pytest.approx(2 * 2**2 * 9.9 / 4.08, rel=1e-3)


def _one_joint(params: ServoParams) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A flywheel (0.01 kg·m² about its hinge) on one position servo, no gravity."""
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.timestep = 1e-4
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    body = spec.worldbody.add_body(name="wheel")
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.05, 0.01, 0], mass=1.0)
    body.add_joint(name="j", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    body.mass, body.explicitinertial = 1.0, True
    body.inertia = [0.01, 0.01, 0.01]
    act = spec.add_actuator(name="servo", target="j", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_position(kp=1.0)
    model = spec.compile()
    apply_servo_params(model, params)
    return model, mujoco.MjData(model)


def _dc(kp: float = 12.0, friction: float = 0.0) -> ServoParams:
    one = np.ones(1)
    return ServoParams(
        kp=kp * one,
        torque_limit=2.3 * one,
        speed_limit=5.24 * one,
        damping=np.array([2.3 / 5.24]),
        armature=np.zeros(1),
        frictionloss=friction * one,
        model="dc",
    )


def test_dc_servo_torque_at_speed_follows_the_motor_line() -> None:
    """A saturated DC servo spinning up a flywheel: the torque it gives at each speed is
    τ_stall·(1 − ω/ω₀) (the flywheel's acceleration × inertia), and it tops out at ω₀."""
    params = _dc()
    model, data = _one_joint(params)
    data.ctrl[0] = 1e3  # far away: full duty all the way
    seen = []
    for _ in range(40):
        mujoco.mj_step(model, data, nstep=100)
        mujoco.mj_forward(model, data)  # acceleration at the present speed
        w = float(data.qvel[0])
        torque = float(data.qacc[0]) * 0.01  # what reaches the flywheel
        seen.append((w, torque))
        assert torque == pytest.approx(2.3 * (1 - w / 5.24), abs=2e-3)
        lo, hi = motor_line(params, np.array([w]))
        assert lo[0] - 1e-6 <= torque <= hi[0] + 1e-6
    assert seen[-1][0] == pytest.approx(5.24, rel=0.01)  # the no-load speed
    assert seen[0][1] > 1.4 and seen[-1][1] < 0.05  # it did sweep the line
    # the ideal model keeps the full 2.3 N·m at the same speeds: no such line
    ideal = ServoParams(kp=np.full(1, 12.0), torque_limit=np.full(1, 2.3), speed_limit=np.ones(1))
    model_i, data_i = _one_joint(ideal)
    model_i.dof_damping[0] = 0.0
    data_i.ctrl[0] = 1e3
    mujoco.mj_step(model_i, data_i, nstep=2000)
    mujoco.mj_forward(model_i, data_i)
    assert data_i.qvel[0] > 5.24 and data_i.qacc[0] * 0.01 == pytest.approx(2.3, rel=1e-3)


def test_dc_servo_holds_its_stall_torque_still_and_resists_being_back_driven() -> None:
    """Holding still under a load the servo has its full torque (the back-EMF needs motion);
    back-driven at ω < 0 against full duty, it resists with τ_stall·(1 + |ω|/ω₀)."""
    model, data = _one_joint(_dc())
    data.qfrc_applied[0] = -2.0  # a 2 N·m load, under the 2.3 N·m stall torque
    data.ctrl[0] = 0.0
    mujoco.mj_step(model, data, nstep=40000)
    assert abs(data.qvel[0]) < 1e-4  # held
    assert data.qpos[0] == pytest.approx(-2.0 / 12.0, rel=1e-2)  # at the P law's error
    assert data.actuator_force[0] == pytest.approx(2.0, rel=1e-3)
    # a 4 N·m load back-drives it: steady where 2.3·(1 + |ω|/5.24) = 4
    model, data = _one_joint(_dc())
    data.qfrc_applied[0] = -4.0
    data.ctrl[0] = 1e3
    mujoco.mj_step(model, data, nstep=40000)
    assert data.qvel[0] == pytest.approx(-5.24 * (4.0 / 2.3 - 1.0), rel=1e-2)


def test_goal_moves_no_faster_than_the_speed_limit(robot) -> None:
    scene = scene_for(robot)
    nu = scene.model.nu
    params = ServoParams.from_platform(robot, nu, "ideal")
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
    params = ServoParams.from_platform(nimbro, scene.model.nu, "ideal")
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


def test_torque_limit_caps_the_actuator_force(robot) -> None:
    scene = scene_for(robot)
    model = scene.new_model()
    apply_servo_params(model, ServoParams.from_platform(robot, model.nu, "ideal"))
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


def test_validation_and_sag_compensation_use_the_simulated_motor_figures(robot) -> None:
    """One source of truth, ``[servo.motor]``: validation's joint-speed limit is the DC servo's
    no-load speed at the pack voltage (5.24 rad/s, not the 12 V 5.76), and the sag compensation
    asks no servo for more than its stall torque there (2.3 N·m, not the 12 V 2.5)."""
    from designer.controllers.compensation import sag_offsets
    from designer.kick.io import kick_from_dict, load_kick
    from designer.motion.trajectory import generate
    from designer.validate.trajectory_checks import check_speed

    nu = robot.mj_model.nu
    dc = ServoParams.from_platform(robot, nu)
    act = scene_for(robot).index.act_of_joint
    assert np.allclose(joint_speed_limits(robot), 5.24)
    assert np.allclose(dc.speed_limit[act], joint_speed_limits(robot))
    assert np.allclose(joint_speed_limits(robot, "ideal"), 5.76)
    kp = np.full(len(robot.joint_names), robot.spec.servo.kp)
    assert np.allclose(sag_offsets(robot, np.full(len(kp), 5.0)), 2.3 / kp)
    assert np.allclose(dc.torque_limit[act], 2.3)

    doc = load_kick(ROOT / "kicks" / "darwin_op" / "side_right.json").model_dump()
    strike = next(i for i, e in enumerate(doc["elements"]) if e["profile"] == "swing")

    def peak(duration: float) -> tuple[float, list[str]]:
        doc["elements"][strike]["duration"] = round(duration, 4)
        traj = generate(kick_from_dict(doc), robot)
        fast = np.abs(np.gradient(traj.q, traj.t, axis=0))[traj.element == strike].max()
        return float(fast), [p.message for p in check_speed(robot, traj)]

    d = doc["elements"][strike]["duration"]
    top, _ = peak(d)
    top, problems = peak(d * top / 5.5)  # a joint at about 5.5 rad/s: within 12 V, not 11.1 V
    assert 5.3 < top < 5.7
    assert any("over the Dynamixel MX-28's 5.24 rad/s no-load speed" in m for m in problems)
