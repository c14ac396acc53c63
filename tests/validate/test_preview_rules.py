"""validate's balance rule for preview kicks: the preview COM, not the stationary COM rule."""

from __future__ import annotations

import numpy as np
import pytest

from designer import load_kick, load_robot, validate_kick
from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.validate.preview_rules import check_preview_balance, standing_preview

from ..conftest import KICKS

PREVIEWS = sorted(KICKS.glob("*/preview_*.json"))
RIGHT = KICKS / "darwin_op" / "preview_front_right.json"


@pytest.mark.parametrize("path", PREVIEWS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_shipped_preview_kicks_keep_the_preview_com_over_the_support(path) -> None:
    kick = load_kick(path)
    robot = load_robot(kick.robot)
    traj = generate(kick, robot)
    errors, com_min, zmp_min = check_preview_balance(kick, robot, traj)
    assert not errors
    assert com_min is not None and com_min > 0.0
    assert zmp_min is not None and zmp_min >= 0.0
    assert validate_kick(kick, robot, traj).ok


def test_the_stationary_com_rule_does_not_apply_to_a_preview_kick() -> None:
    """The preview kick lifts its foot with the COM still between the feet (the walk's COM is
    moving over): the stationary rule refuses that, the preview rule does not."""
    kick = load_kick(RIGHT)
    robot = load_robot(kick.robot)
    assert validate_kick(kick, robot).ok
    stationary = validate_kick(kick.model_copy(update={"type": "stationary"}), robot)
    assert any("centre of mass" in p.message for p in stationary.errors)


def test_the_standing_preview_starts_and_ends_at_rest() -> None:
    kick = load_kick(RIGHT)
    robot = load_robot(kick.robot)
    traj = generate(kick, robot)
    run, lead = standing_preview(kick, robot, traj)
    mid = 0.5 * (traj.left_foot[0, :2] + traj.right_foot[0, :2])
    np.testing.assert_allclose(run.state[0, 0], mid, atol=1e-12)
    n = round(kick.duration * robot.control_rate)
    end = run.state[lead + n]
    assert np.abs(end[1]).max() < 0.01 and np.abs(end[2]).max() < 0.1


def test_a_preview_kick_standing_on_its_kick_foot_is_invalid() -> None:
    data = load_kick(RIGHT).model_dump()
    data["elements"][3]["support"] = "right"
    kick = Kick.model_validate(data)
    report = validate_kick(kick, load_robot(kick.robot))
    assert any(
        p.path == "elements" and "stands on the left foot" in p.message for p in report.errors
    )
