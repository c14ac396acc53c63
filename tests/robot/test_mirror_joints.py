import numpy as np
import pytest

from designer.robot.mirror_joints import mirror_joints
from designer.robot.platform import load_robot


def test_the_stance_is_its_own_mirror_image(robot):
    """Every platform's stance is symmetric: each joint's mirrored stance angle is its partner's."""
    mirror = mirror_joints(robot)
    assert set(mirror) == set(robot.joint_names)
    stance = dict(zip(robot.joint_names, np.degrees(robot.q_stance), strict=True))
    for name, (other, sign) in mirror.items():
        assert sign * stance[name] == pytest.approx(stance[other], abs=1e-9), name
        assert mirror[other] == (name, sign)  # an involution


def test_signs_follow_the_axes_not_the_names():
    """OP3's elbows turn about x (limits -10..160 and -160..10 degrees): their angles negate,
    though no word in 'l_el' says roll; NAO's shared HipYawPitch keeps its sign."""
    op3 = mirror_joints(load_robot("op3"))
    assert op3["l_el"] == ("r_el", -1.0) and op3["l_sho_pitch"] == ("r_sho_pitch", 1.0)
    assert op3["head_pan"] == ("head_pan", -1.0) and op3["head_tilt"] == ("head_tilt", 1.0)
    nao = mirror_joints(load_robot("nao"))
    assert nao["LHipYawPitch"] == ("RHipYawPitch", 1.0)
    assert nao["LElbowRoll"] == ("RElbowRoll", -1.0)
