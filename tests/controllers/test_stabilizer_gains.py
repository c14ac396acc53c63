"""The support leg's gyro channels derived from the model (issue 22): darwin_op's
``[stabilizer]`` holds the derivation on its front kick, and the derivation follows the physics
(mass, servo stiffness, the sole's edges)."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from designer.controllers.sensitivity import support_labels
from designer.controllers.stabilizer_gains import (
    PITCH_SHARES,
    ROLL_SHARES,
    main,
    support_feedback,
)
from designer.errors import KickDesignerError
from designer.kick.io import dump_kick, kick_from_dict, load_kick
from designer.motion.trajectory import generate
from designer.robot.platform import load_robot

from ..conftest import ROOT

KICK = ROOT / "kicks" / "darwin_op" / "front_right.json"


@pytest.fixture(scope="module")
def front():
    kick = load_kick(KICK)
    robot = load_robot(kick.robot)
    traj = generate(kick, robot)
    return robot, traj, support_labels(kick, traj)


def test_darwin_op_gains_are_the_derivation_on_its_front_kick(front) -> None:
    """ROBOTIS' model (2.925 kg, the COM 0.176 m over the ankle, 29.4 mm from the sole's inner
    edge, 32.7 mm from the heel): ``[stabilizer]`` holds what the model gives."""
    robot, traj, supports = front
    derived = support_feedback(robot, traj, supports)
    spec = robot.spec.stabilizer
    for name, channel in derived.channels.items():
        shipped = getattr(spec, name)
        assert shipped is not None, name
        assert shipped.gain == pytest.approx(channel.gain, rel=0.01), name
        assert shipped.max_deg == pytest.approx(channel.max_deg, abs=0.01), name


def test_each_plane_puts_the_cop_on_the_capture_point_up_to_the_edge(front) -> None:
    robot, traj, supports = front
    d = support_feedback(robot, traj, supports)
    reach = d.com_over_ankle_m / d.omega  # capture point offset per rad/s, m·s
    assert d.omega == pytest.approx(math.sqrt(9.81 / d.com_height_m))
    for shares, edge in ((PITCH_SHARES, d.edge_along_m), (ROLL_SHARES, d.edge_across_m)):
        ch = [d.channels[k] for k in shares]
        assert sum(c.gain * c.cop_m_per_rad for c in ch) == pytest.approx(reach)
        assert sum(math.radians(c.max_deg) * c.cop_m_per_rad for c in ch) == pytest.approx(edge)
        ratio = [w / sum(shares.values()) for w in shares.values()]
        gains = [c.gain / sum(x.gain for x in ch) for c in ch]
        assert gains == pytest.approx(ratio)
    # the support sole: the COM's nearer edges lie inside ROBOTIS' 0.104 x 0.066 m box
    assert 0.0 < d.edge_across_m < 0.033 and 0.0 < d.edge_along_m < 0.052


def test_the_ankle_moves_the_cop_as_its_servo_pushes(front) -> None:
    """An ankle offset moves the sole's centre of pressure by about kp / (m·g) per rad (the foot
    takes the servo's whole torque; measured in MuJoCo 10 ms after a 1 deg step: 6.9 mm in roll,
    6.7 mm in pitch, against 7.3); the knee and the hip roll move it by less (a hip roll offset
    turns the torso and the light leg more than it presses the sole)."""
    robot, traj, supports = front
    d = support_feedback(robot, traj, supports)
    direct = robot.spec.servo.kp / (robot.mass * 9.81)
    for ankle in ("ankle", "ankle_roll"):
        assert d.channels[ankle].cop_m_per_rad == pytest.approx(direct, rel=0.2)
    assert 0.0 < d.channels["knee"].cop_m_per_rad < 0.6 * d.channels["ankle"].cop_m_per_rad
    assert 0.0 < d.channels["hip_roll"].cop_m_per_rad < 0.2 * d.channels["ankle_roll"].cop_m_per_rad


def test_a_narrower_sole_limits_the_roll_channels_only(front) -> None:
    """The left sole's inner edge 10 mm farther out: the COM is 10 mm nearer the edge, the roll
    channels' limits shrink in that proportion, and no gain changes."""
    robot, traj, supports = front
    base = support_feedback(robot, traj, supports)
    poly = [[x, y + 0.010 if y < 0 else y] for x, y in robot.spec.foot.polygon]
    foot = robot.spec.foot.model_copy(update={"polygon": poly})
    narrow = dataclasses.replace(robot, spec=robot.spec.model_copy(update={"foot": foot}))
    d = support_feedback(narrow, traj, supports)
    assert d.edge_across_m == pytest.approx(base.edge_across_m - 0.010)
    scale = d.edge_across_m / base.edge_across_m
    for name, c in base.channels.items():
        assert d.channels[name].gain == pytest.approx(c.gain)
        expected = c.max_deg * (scale if name in ROLL_SHARES else 1.0)
        assert d.channels[name].max_deg == pytest.approx(expected)


def test_no_single_support_is_an_error(front) -> None:
    robot, _, _ = front
    doc = json.loads(dump_kick(load_kick(KICK)))
    for e in doc["elements"]:
        e["support"] = "double"
    kick = kick_from_dict(doc)
    traj = generate(kick, robot)
    with pytest.raises(KickDesignerError, match="no single support"):
        support_feedback(robot, traj, support_labels(kick, traj), kick.name)


def test_the_command_prints_the_channels(capsys, tmp_path) -> None:
    assert main([str(KICK), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    shipped = load_robot("darwin_op").spec.stabilizer.ankle_roll
    assert shipped is not None
    assert doc["channels"]["ankle_roll"]["gain"] == pytest.approx(shipped.gain, rel=0.01)
    assert main([str(KICK)]) == 0
    assert "hip_roll = { gain = 0.02" in capsys.readouterr().out
    assert main([str(tmp_path / "missing.json")]) == 1
    assert "no such file" in capsys.readouterr().err
