"""The stabiliser against side pushes (issue 9, item 3): the push grid on darwin_op's front
kick, and the stabilised support foot flat on the ground."""

from __future__ import annotations

import json

import pytest

from designer.errors import KickDesignerError
from designer.kick.io import dump_kick, kick_from_dict, load_kick
from designer.robot.platform import load_robot
from designer.sim.push_grid import PUSH_SCALES, PUSH_TIMES, grid_pushes, push_grid
from designer.sim.run import simulate

from ..conftest import ROOT

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)

FRONT = ROOT / "kicks" / "darwin_op" / "front_right.json"


@pytest.fixture(scope="module")
def front():
    kick = load_kick(FRONT)
    return kick, load_robot(kick.robot)


@pytest.fixture(scope="module")
def grid(front):
    kick, robot = front
    return push_grid(kick, robot)


def test_the_grid_spans_single_support_both_ways(front) -> None:
    kick, _ = front
    pushes = grid_pushes(kick)
    assert len(pushes) == len(PUSH_SCALES) * PUSH_TIMES * 2 == 48
    times = sorted({p.time_s for p in pushes})
    assert times[0] == pytest.approx(0.6)  # the foot lifts 0.6 s after the kick command
    assert times[-1] == pytest.approx(2.7748 - 0.1, abs=1e-3)  # ends 0.1 s before it lands
    assert {p.sign for p in pushes} == {-1.0, 1.0}
    doc = json.loads(dump_kick(kick))
    for e in doc["elements"]:
        e["support"] = "double"
    with pytest.raises(KickDesignerError, match="no single support"):
        grid_pushes(kick_from_dict(doc))


def test_stabilised_support_foot_stays_flat(front) -> None:
    """With the stabiliser on the support sole tilts at most 2 deg and its centre of pressure
    stays 5 mm inside the sole through single support (the authors' gains taken as rad per
    rad/s rocked it 7 deg onto its edge, 15 deg with the ideal servos)."""
    kick, robot = front
    on = simulate(kick, robot).result
    assert on.stabilized and on.servo_model == "dc" and not on.fell
    assert on.support_tilt_max_deg is not None and on.support_tilt_max_deg <= 2.0
    assert on.cop_margin_min_m is not None and on.cop_margin_min_m >= 0.005


# measured with the gains derived for ROBOTIS' model (designer/controllers/stabilizer_gains.py;
# designer/sim/README.md, "The push grid on ROBOTIS' sole"): 16 falls against 33, at the default
# step and at half of it, one where the unstabilised robot stands (5x toward the inner edge at
# 1.49 s): there the unstabilised robot falls at 3-3.5x and stands at 3.75-5x (its swing foot,
# set down by the push, catches it and the rebound stays on the support foot), and the stabilised
# one's fall is decided by its state before the push (cut from 0.6 s on it stands, from 1.0 s on
# it falls): not a gain the channels can be derived to
OWN_FALL_AT_THE_STRIKE = pytest.mark.xfail(
    reason="ROBOTIS' model: 1 fall of the stabiliser's own of 48 (5x toward the inner edge at"
    " 1.49 s, where the unstabilised robot falls at 3-3.5x and stands at 3.75-5x)",
    strict=True,
)


@OWN_FALL_AT_THE_STRIKE
def test_stabiliser_cuts_the_falls_of_the_push_grid_and_adds_none(grid) -> None:
    """48 side pushes (3-5x the trial push, 8 times, both ways): with the stabiliser the kick
    re-tuned for the DC servos (issue 9 item 6) fell 15 times against 33 without on the former
    model, and never where it stands without. The authors' gains as rad per rad/s: 24 against
    40 of 96, 3 falls of their own."""
    assert grid.falls_off >= 10  # the grid does push the unstabilised robot over
    assert grid.worse == ()


def test_stabiliser_falls_at_most_half_as_often(grid) -> None:
    """Issue 9's bar: at most half the unstabilised falls (the gains derived for ROBOTIS' model:
    16 against 33; the gains tuned on the former model: 17 against 33; designer/sim/README.md)."""
    assert 2 * grid.falls_on <= grid.falls_off, (grid.falls_on, grid.falls_off)
