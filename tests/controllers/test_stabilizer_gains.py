"""The support leg's gyro channels derived from the model (issue 22): darwin_op's
``[stabilizer]`` holds the derivation on its front kick, and the derivation follows the physics
(mass, servo stiffness, the sole's edges)."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from designer.controllers.sensitivity import support_labels
from designer.controllers.stabilizer_gains import PITCH_SHARES, ROLL_SHARES, support_feedback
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
    edge): 0.0617 rad per rad/s for each plane, 4.02 deg across and 4.48 deg along the foot."""
    robot, traj, supports = front
    derived = support_feedback(robot, traj, supports)
    assert derived.plane_gain == pytest.approx(0.0617, abs=5e-4)
    spec = robot.spec.stabilizer
    for name, channel in derived.channels.items():
        shipped = getattr(spec, name)
        assert shipped is not None, name
        assert shipped.gain == pytest.approx(channel.gain, rel=0.01), name
        assert shipped.max_deg == pytest.approx(channel.max_deg, abs=0.01), name


def test_each_plane_shares_the_capture_point_moment(front) -> None:
    robot, traj, supports = front
    d = support_feedback(robot, traj, supports)
    g = 9.81
    h = d.com_over_ankle_m
    assert d.plane_gain == pytest.approx(d.mass_kg * g * h / (d.kp * math.sqrt(g / d.com_height_m)))
    for shares, edge in ((PITCH_SHARES, d.edge_along_m), (ROLL_SHARES, d.edge_across_m)):
        assert sum(d.channels[k].gain for k in shares) == pytest.approx(d.plane_gain)
        limit = sum(d.channels[k].max_deg for k in shares)
        assert limit == pytest.approx(math.degrees(d.mass_kg * g * edge / d.kp))
    # the support sole: the COM's nearer edges lie inside ROBOTIS' 0.104 x 0.066 m box
    assert 0.0 < d.edge_across_m < 0.033 and 0.0 < d.edge_along_m < 0.052


def test_heavier_robot_or_softer_servo_asks_for_more(front) -> None:
    robot, traj, supports = front
    base = support_feedback(robot, traj, supports)
    heavy = support_feedback(dataclasses.replace(robot, mass=2 * robot.mass), traj, supports)
    servo = robot.spec.servo.model_copy(update={"kp": 2 * robot.spec.servo.kp})
    stiff = dataclasses.replace(robot, spec=robot.spec.model_copy(update={"servo": servo}))
    soft = support_feedback(stiff, traj, supports)
    for name, c in base.channels.items():
        assert heavy.channels[name].gain == pytest.approx(2 * c.gain)
        assert heavy.channels[name].max_deg == pytest.approx(2 * c.max_deg)
        assert soft.channels[name].gain == pytest.approx(c.gain / 2)


def test_no_single_support_is_an_error(front) -> None:
    robot, _, _ = front
    doc = json.loads(dump_kick(load_kick(KICK)))
    for e in doc["elements"]:
        e["support"] = "double"
    kick = kick_from_dict(doc)
    traj = generate(kick, robot)
    with pytest.raises(ValueError, match="no single support"):
        support_feedback(robot, traj, support_labels(kick, traj))
