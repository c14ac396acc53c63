"""The multibody ZMP (the centroidal momentum vectorised over the samples) against pinocchio: its
RNEA base wrench, and its centroidal momentum taken one sample at a time."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from designer.frames import pose_to_transform
from designer.kick.io import Kick, load_kick
from designer.motion.legs_model import legs_configurations, legs_model, thread_data
from designer.motion.trajectory import Trajectory, base_configuration, generate
from designer.motion.zmp import cart_table_zmp, multibody_zmp
from designer.robot.platform import Robot, load_robot
from designer.validate.report import trajectory_zmp

from ..conftest import KICKS


def _rnea_zmp(robot: Robot, t: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """ZMP from the free flyer's inverse-dynamics wrench (RNEA), interior samples only."""
    model = robot.pin_model
    data = model.createData()  # pinocchio's gravity: −9.81 m/s² along z
    out = []
    for k in range(1, len(t) - 1):
        h0, h1 = t[k] - t[k - 1], t[k + 1] - t[k]
        v0 = pin.difference(model, Q[k - 1], Q[k]) / h0
        v1 = pin.difference(model, Q[k], Q[k + 1]) / h1
        v = 0.5 * (v0 + v1)
        a = (v1 - v0) / (0.5 * (h0 + h1))
        tau = pin.rnea(model, data, Q[k], v, a)
        base = pin.XYZQUATToSE3(Q[k][:7])  # (rnea leaves data.oMi as it was)
        f = base.rotation @ tau[:3]
        n = base.rotation @ tau[3:6] + np.cross(base.translation, f)
        out.append((-n[1] / f[2], n[0] / f[2]))
    return np.array(out)


def _pinocchio_zmp(robot: Robot, t: np.ndarray, Q: np.ndarray, com: np.ndarray) -> np.ndarray:
    """The same ZMP with pinocchio's centroidal momentum, one sample at a time: velocities by
    ``pin.difference`` over each interval, ``pin.computeCentroidalMomentum`` at its midpoint
    (``pin.interpolate``), the rate at each sample from the neighbouring midpoints."""
    model = robot.pin_model
    data = thread_data(robot, model, "full")
    pairs = list(zip(Q[:-1], Q[1:], np.diff(t), strict=True))
    momentum = np.array(
        [
            pin.computeCentroidalMomentum(
                model, data, pin.interpolate(model, a, b, 0.5), pin.difference(model, a, b) / h
            ).vector
            for a, b, h in pairs
        ]
    )
    dt = np.diff(t)
    rate = np.empty((len(t), 6))
    rate[1:-1] = np.diff(momentum, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    rate[0], rate[-1] = rate[1], rate[-2]
    force_z = rate[:, 2] + robot.mass * 9.81
    px = com[:, 0] - (com[:, 2] * rate[:, 0] + rate[:, 4]) / force_z
    py = com[:, 1] - (com[:, 2] * rate[:, 1] - rate[:, 3]) / force_z
    return np.stack([px, py], axis=1)


SHIPPED = [
    p.relative_to(KICKS).as_posix()
    for rid in ("darwin_op", "op3", "nao")
    for p in sorted((KICKS / rid).glob("*.json"))
    if load_kick(p).elements  # walk-kick files have no element table to generate
]


def _configurations(robot: Robot, traj: Trajectory, arms: bool, turn: float) -> np.ndarray:
    """The trajectory's configurations, with the joints the legs model locks swinging through
    0.3 rad (``arms``) and the torso turning about all three axes by up to ``turn`` rad."""
    q = np.array(traj.q)
    phase = 2 * np.pi * traj.t / traj.t[-1]
    if arms:
        q[:, legs_model(robot).others] += 0.3 * np.sin(phase)[:, None]
    torso = pose_to_transform(np.asarray(traj.torso))
    wave = turn * np.sin(phase[:, None] * np.array([1.0, 2.0, 3.0]))
    torso[:, :3, :3] = (
        pose_to_transform(np.pad(wave, ((0, 0), (3, 0))))[:, :3, :3] @ (torso[:, :3, :3])
    )
    return robot.pin_configuration(base_configuration(torso), q)


def _check_against_pinocchio(robot: Robot, traj: Trajectory, Q: np.ndarray) -> None:
    data = robot.pin_model.createData()
    com = np.array([pin.centerOfMass(robot.pin_model, data, x) for x in Q])
    ours = multibody_zmp(robot, traj.t, Q, com)
    assert np.abs(ours - _pinocchio_zmp(robot, traj.t, Q, com)).max() < 1e-4
    assert np.ptp(ours, axis=0).max() > 5e-3  # the kick moves it: not two points standing still


@pytest.mark.parametrize("arms", [False, True], ids=["arms_at_stance", "arms_swinging"])
@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_kick_has_pinocchios_zmp(name: str, arms: bool) -> None:
    """Every shipped kick of darwin_op, op3 and nao (the numeric IK) at its control rate, on
    the legs-only model (the arms at the stance) and on the full one (the arms swinging):
    pinocchio's centroidal momentum taken one sample at a time gives the same ZMP within 0.1 mm
    (the same midpoint scheme: to 1e-7 m)."""
    robot = load_robot(name.split("/")[0])
    traj = generate(load_kick(KICKS / name), robot)
    _check_against_pinocchio(robot, traj, _configurations(robot, traj, arms, 0.0))


def test_a_turning_torso_gives_pinocchios_zmp(robot: Robot) -> None:
    """With the torso turning about all three axes (±0.1 rad, up to 2.5 rad/s) through every
    robot's front_right kick, the two still agree within 0.1 mm: the base's interval motion
    (the chord and the orientation's geodesic here, pinocchio's screw) differs by O(Δt²)."""
    traj = generate(load_kick(KICKS / robot.id / "front_right.json"), robot)
    _check_against_pinocchio(robot, traj, _configurations(robot, traj, True, 0.1))


@pytest.mark.parametrize("arms", ["stance", "moved"])
def test_multibody_zmp_matches_inverse_dynamics(robot: Robot, arms: str) -> None:
    """Every robot's front_right kick, on the legs-only model (the arms at the stance) and on
    the full one (an arm joint swinging through the kick): pinocchio's RNEA base wrench gives
    the same ZMP within 0.1 mm at every interior sample."""
    kick = load_kick(KICKS / robot.id / "front_right.json")
    traj = generate(kick, robot, rate=400)
    q = np.array(traj.q)
    if arms == "moved":
        legs = legs_model(robot)
        q[:, legs.others[0]] += 0.5 * np.sin(2 * np.pi * traj.t / traj.t[-1])
        assert legs_configurations(robot, robot.pin_configuration(np.zeros((1, 7)), q)) is None
    Q = robot.pin_configuration(base_configuration(pose_to_transform(np.asarray(traj.torso))), q)
    ours = multibody_zmp(robot, traj.t, Q)[1:-1]
    rnea = _rnea_zmp(robot, traj.t, Q)
    # two algorithms, two finite-difference stencils: the same point within 0.1 mm
    assert np.abs(ours - rnea).max() < 1e-4
    # and the strike moves it: the check is not of two points standing still
    assert np.ptp(rnea, axis=0).max() > 5e-3


def test_the_legs_only_model_gives_the_full_models_zmp(front_right: Kick, darwin: Robot) -> None:
    """With the arms at the stance the momentum is taken on the legs-only model: the full
    model's ZMP (the arms nudged by 1e-12 rad, which sends it there) to 1e-9 m."""
    traj = generate(front_right, darwin)
    base = base_configuration(pose_to_transform(np.asarray(traj.torso)))
    Q = darwin.pin_configuration(base, np.asarray(traj.q))
    nudged = np.array(traj.q)
    nudged[:, legs_model(darwin).others] += 1e-12
    Q_full = darwin.pin_configuration(base, nudged)
    assert legs_configurations(darwin, Q) is not None
    assert legs_configurations(darwin, Q_full) is None
    np.testing.assert_allclose(
        multibody_zmp(darwin, traj.t, Q), multibody_zmp(darwin, traj.t, Q_full), rtol=0, atol=1e-9
    )


def test_at_rest_the_zmp_is_below_the_com(darwin: Robot) -> None:
    q = np.repeat(darwin.q_stance[None], 5, axis=0)
    base = np.tile([0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 1.0], (5, 1))
    Q = darwin.pin_configuration(base, q)
    t = np.linspace(0.0, 0.04, 5)
    zmp = multibody_zmp(darwin, t, Q)
    data = darwin.pin_model.createData()
    com = pin.centerOfMass(darwin.pin_model, data, Q[0], False)
    np.testing.assert_allclose(zmp, np.tile(com[:2], (5, 1)), atol=1e-9)


def test_the_strike_moves_the_cart_table_zmp_far_more(front_right: Kick, darwin: Robot) -> None:
    """The cart-table model lumps the swinging leg at the COM's height: during the strike its
    ZMP runs centimetres further from the COM than the multibody one."""
    traj = generate(front_right, darwin)
    Q = darwin.pin_configuration(
        base_configuration(pose_to_transform(np.asarray(traj.torso))), np.asarray(traj.q)
    )
    strike = np.asarray(traj.element) == 4
    mb = multibody_zmp(darwin, traj.t, Q)[strike] - traj.com[strike, :2]
    ct = cart_table_zmp(traj.t, traj.com)[strike] - traj.com[strike, :2]
    assert np.linalg.norm(ct, axis=1).max() > np.linalg.norm(mb, axis=1).max() + 0.02


def test_a_trajectorys_own_com_gives_the_same_zmp(front_right: Kick, darwin: Robot) -> None:
    """Validation passes the generated trajectory's COM (on the legs-only model) instead of
    recomputing it: the same multibody ZMP."""
    traj = generate(front_right, darwin)
    Q = darwin.pin_configuration(
        base_configuration(pose_to_transform(np.asarray(traj.torso))), np.asarray(traj.q)
    )
    np.testing.assert_allclose(
        trajectory_zmp(darwin, traj), multibody_zmp(darwin, traj.t, Q), rtol=0, atol=1e-9
    )
