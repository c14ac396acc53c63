"""The shipped kick library: every platform's kicks are valid; darwin_op has the paper's shape."""

import pytest

from designer.kick.io import load_kick
from designer.validate.report import check_file

from .conftest import KICKS, ROBOT_IDS


@pytest.mark.parametrize("robot_id", ROBOT_IDS)
def test_every_platform_has_a_valid_front_kick_pair(robot_id):
    for name in ("front_right", "front_left"):
        kick, report = check_file(KICKS / robot_id / f"{name}.json")
        assert report.ok, [p.format() for p in report.errors]
        assert kick is not None
        assert kick.robot == robot_id and kick.name == name


def test_darwin_front_kick_follows_the_authors_shape():
    kick = load_kick(KICKS / "darwin_op" / "front_right.json")
    assert kick.type == "stationary" and kick.kick_foot == "right"
    assert [e.support for e in kick.elements] == ["double"] + ["left"] * 5 + ["double"]
    assert len(kick.elements) == 7 and 2.9 <= kick.duration <= 3.5
    assert sum(e.profile in ("swing", "joint_swing") for e in kick.elements) == 1


def test_darwin_has_a_side_kick():
    kick, report = check_file(KICKS / "darwin_op" / "side_right.json")
    assert report.ok and kick is not None
    swing = next(e for e in kick.elements if e.profile == "swing")
    assert abs(swing.right_foot.y) > abs(swing.right_foot.x)
