import json

from designer.kick.io import dump_kick, kick_from_dict, load_kick
from designer.kick.mirror import mirror_kick
from designer.robot.mirror_joints import mirror_joints
from designer.robot.platform import load_robot
from designer.validate.report import validate_kick

from ..conftest import KICKS
from .via_helpers import with_via


def test_mirror_swaps_sides_and_negates_lateral_values(front_right):
    left = mirror_kick(front_right)
    assert left.name == "front_left" and left.kick_foot == "left"
    for a, b in zip(front_right.elements, left.elements, strict=True):
        assert {a.support, b.support} <= {"left", "right", "double"}
        assert (a.support, b.support) in {
            ("left", "right"),
            ("right", "left"),
            ("double", "double"),
        }
        assert b.left_foot.y == -a.right_foot.y and b.left_foot.x == a.right_foot.x
        assert b.torso.roll == -a.torso.roll and b.torso.yaw == -a.torso.yaw
        assert b.torso.pitch == a.torso.pitch


def test_mirror_twice_is_identity(front_right):
    assert mirror_kick(mirror_kick(front_right)) == front_right


def test_shipped_left_kicks_are_mirrors_that_validate(robot):
    right = load_kick(KICKS / robot.id / "front_right.json")
    left = load_kick(KICKS / robot.id / "front_left.json")
    assert mirror_kick(right) == left
    assert validate_kick(left, robot).ok


def test_mirror_swaps_left_and_right_in_words(front_right):
    left = mirror_kick(front_right)
    assert "left foot" in left.description or "Left" in left.description
    assert left.elements[0].label == "shift torso over right foot"
    assert "right" not in left.elements[1].label


def test_joint_offsets_mirror_to_the_other_leg_with_roll_and_yaw_negated(front_right):
    kick = front_right
    offsets = {"r_hip_roll": -5.0, "r_knee": 3.0, "l_hip_yaw": 2.0}
    first = kick.elements[0].model_copy(update={"joint_offsets": offsets})
    kick = kick.model_copy(update={"format": "kick-designer.kick/3", "elements": [first]})
    mirrored = mirror_kick(kick)
    assert mirrored.elements[0].joint_offsets == {
        "l_hip_roll": 5.0,
        "l_knee": 3.0,
        "r_hip_yaw": -2.0,
    }
    assert mirror_kick(mirrored).elements[0].joint_offsets == offsets


def test_via_poses_mirror_to_the_other_foot_reflected(front_right):
    kick = with_via(front_right, 4, "right_foot", 0.5, y=-0.01, roll=4.0, yaw=3.0)
    kick = with_via(kick, 4, "torso", 0.3, y=0.01)
    mirrored = mirror_kick(kick)
    foot, torso = mirrored.elements[4].via
    source = kick.elements[4].via[0].pose
    assert foot.body == "left_foot" and foot.t == 0.5 and torso.body == "torso"
    assert (foot.pose.y, foot.pose.roll, foot.pose.yaw) == (-source.y, -source.roll, -source.yaw)
    assert foot.pose.x == source.x and foot.pose.pitch == source.pitch
    assert torso.pose.y == -kick.elements[4].via[1].pose.y
    assert mirror_kick(mirrored) == kick
    assert kick_from_dict(json.loads(dump_kick(mirrored))) == mirrored  # it obeys the via rules


def test_mirror_swaps_arm_targets_with_the_robots_signs(front_right):
    els = list(front_right.elements)
    els[2] = els[2].model_copy(
        update={"joint_targets": {"l_sho_pitch": -30.0, "r_sho_roll": -40.0, "head_pan": 10.0}}
    )
    kick = front_right.model_copy(update={"format": "kick-designer.kick/4", "elements": els})
    joints = mirror_joints(load_robot("darwin_op"))
    left = mirror_kick(kick, joints=joints)
    assert left.elements[2].joint_targets == {
        "r_sho_pitch": -30.0,
        "l_sho_roll": 40.0,
        "head_pan": -10.0,
    }
    assert mirror_kick(left, joints=joints) == kick
    # without a robot, by name: roll, yaw and pan negate
    assert mirror_kick(kick).elements[2].joint_targets == left.elements[2].joint_targets
