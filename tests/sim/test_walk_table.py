"""``python -m designer.sim.walk_table``: item 3's command table."""

from __future__ import annotations

import pytest

from designer.robot.platform import load_robot
from designer.sim.walk_table import Row, Spec, commands, main, walk_row, within

FRACTIONS = (0.05, 0.1, 0.25, 0.5, 0.75, 1)


def test_the_commands_go_from_a_creep_to_each_limit():
    robot = load_robot("darwin_op")
    lo, hi = robot.spec.walk.velocity_limits
    table = commands(robot)
    assert len(table) == 24 and len(set(table)) == 24
    assert [c[0] for c in table if c[0]] == pytest.approx([f * hi[0] for f in FRACTIONS])
    assert sorted(c[1] for c in table if c[1]) == pytest.approx(
        sorted([f * lo[1] for f in FRACTIONS] + [f * hi[1] for f in FRACTIONS])
    )
    assert max(c[2] for c in table) == pytest.approx(hi[2])
    assert all(sum(1 for v in c if v) == 1 for c in table)  # one axis at a time


def test_the_bar_is_fifteen_percent_or_a_hundredth():
    assert within(0.10, 0.114) and not within(0.10, 0.116)
    assert within(0.0, 0.0099) and not within(0.0, -0.0101)
    assert within(1.0, 0.86) and not within(1.0, 0.84)
    row = Row("op3", (0.1, 0.0, 0.0), (0.1, 0.0, 0.0), fell=True)
    assert not row.ok and row.to_json()["ok"] is False
    assert Row("op3", (0.1, 0.0, 0.0), (0.11, 0.005, -0.009), fell=False).ok


def test_an_unknown_platform_is_refused(capsys: pytest.CaptureFixture[str]):
    assert main(["--robot", "no_such_robot"]) == 2
    assert "no_such_robot" in capsys.readouterr().err


@pytest.mark.slow
def test_a_row_is_walked_in_mujoco():
    row = walk_row(Spec("darwin_op", None, (0.06, 0.0, 0.0), None))
    assert row.ok and not row.fell
    assert row.achieved[0] == pytest.approx(0.06, abs=0.01)
