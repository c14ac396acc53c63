"""server.simulation: what the editor's Simulate tab runs, the same functions as the CLI's."""

from __future__ import annotations

import pytest

from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.play import PlayError, play
from designer.sim.uncertainty import uncertainty_runs
from server import simulation

from ..conftest import KICKS


@pytest.mark.slow
def test_a_walk_kicks_uncertainty_is_its_plays() -> None:
    """A walk-kick's distance with its uncertainty is played (``play --uncertainty``): the
    nominal is the plain play's from :data:`server.simulation.PLAY_APPROACH_M`, each run is
    reported, and the range holds it."""
    robot = load_robot("darwin_op")
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    done: list[int] = []
    u = simulation.run_uncertainty(kick, robot, progress=done.append)
    assert u.nominal_m == play(kick, robot, simulation.PLAY_APPROACH_M).distance_m
    assert u.low_m < u.nominal_m < u.high_m
    assert len(done) == uncertainty_runs(robot)


def test_a_walk_kick_for_another_robot_is_refused_before_any_play() -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    with pytest.raises(PlayError, match="this play runs op3"):
        simulation.check_uncertainty_work(kick, load_robot("op3"))
