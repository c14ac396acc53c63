"""Converged contact (issue 9, item 1): the physics step, the finer steps around the impact,
and the distance check against a 4x finer step; where the strike axis comes from (item 8)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from designer.cli import main
from designer.errors import OptionError
from designer.kick.io import kick_from_dict, load_kick
from designer.motion.strike import strike_axis
from designer.robot.platform import load_robot
from designer.sim.convergence import OFFSETS_M, convergence
from designer.sim.loop import IMPACT_SUBSTEPS
from designer.sim.run import SimOptions, simulate
from designer.sim.world import TIMESTEP_S

from ..conftest import ROOT

FRONT = ROOT / "kicks" / "darwin_op" / "front_right.json"
SIDE = ROOT / "kicks" / "darwin_op" / "side_right.json"


def test_darwin_front_kick_distance_holds_at_a_4x_finer_step() -> None:
    """Forward ball offsets 0/3/6/10 mm: the default step's distance within 3 % of a step 4x
    finer (at the old 2 ms step without finer impact steps, 2.38/2.67/1.81/2.65 m against
    2.19/2.12/2.21/2.05 m at 0.5 ms: up to 26 % off)."""
    kick = load_kick(FRONT)
    c = convergence(kick, load_robot(kick.robot))
    assert c.offsets_m == OFFSETS_M and c.timestep_s == TIMESTEP_S and c.refine == 4
    assert c.within(0.03), list(zip(c.coarse_m, c.fine_m, strict=True))
    # the kick re-tuned for the DC servos (issue 9 item 6) rolls 1.65 m touching the toe and
    # farther with the ball deeper (the kick tuned for the ideal servos: 1.30-1.38 m)
    assert min(c.coarse_m) >= 1.5


def test_timestep_reaches_mujoco_and_bad_ones_are_refused() -> None:
    kick = load_kick(FRONT)
    robot = load_robot(kick.robot)
    short = SimOptions(time_limit_s=0.3, impact_substeps=1)
    a = simulate(kick, robot, short).result
    b = simulate(kick, robot, SimOptions(time_limit_s=0.3, impact_substeps=1, timestep=0.002))
    assert a.sim_time_s == pytest.approx(0.3, abs=0.011)
    assert a.to_json() != b.result.to_json()  # the step changes the numbers: it was used
    for bad in (0.0, -0.001, 0.02, float("nan"), 1e-7):
        with pytest.raises(OptionError) as err:
            simulate(kick, robot, SimOptions(timestep=bad))
        assert err.value.field == "timestep" and "timestep" in str(err.value)
    for bad_substeps in (0, 1000):
        with pytest.raises(OptionError) as err:
            simulate(kick, robot, SimOptions(impact_substeps=bad_substeps))
        assert err.value.field == "impact_substeps"


def test_impact_substeps_change_the_strike_only() -> None:
    """Finer steps near the ball: the kick's start time and fall are the same, the distance
    differs (the impact is resolved), and the default uses them."""
    kick = load_kick(FRONT)
    robot = load_robot(kick.robot)
    assert SimOptions().impact_substeps == IMPACT_SUBSTEPS > 1
    fine = simulate(kick, robot).result
    coarse = simulate(kick, robot, SimOptions(impact_substeps=1)).result
    assert not fine.fell and not coarse.fell
    assert fine.start_time_s == pytest.approx(coarse.start_time_s, abs=0.011)
    assert fine.distance_m != coarse.distance_m


def test_cli_timestep(capsys) -> None:
    assert main(["simulate", str(FRONT), "--json", "--timestep", "0.002"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["distance_m"] > 1.0
    assert main(["simulate", str(FRONT), "--timestep", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "timestep 0.5 s" in err and "Traceback" not in err
    args = ["simulate", str(FRONT), "--timestep", "0.001", "--trials", "2", "--randomize"]
    assert main(args) == 2
    assert "single runs only" in capsys.readouterr().err


def test_a_joint_swing_side_kick_gets_its_ball_beside_the_foot() -> None:
    """Item 8: the strike axis counts every swing profile (the rule the tuner uses): the side
    kick swung in joint space strikes sideways and its ball is put beside the foot, where the
    Cartesian swing's is, not in front of the toe."""
    doc = json.loads(SIDE.read_text())
    cartesian = kick_from_dict(doc)
    strike = next(i for i, e in enumerate(doc["elements"]) if e["profile"] == "swing")
    doc["elements"][strike]["profile"] = "joint_swing"
    joint = kick_from_dict(doc)
    front = load_kick(FRONT)
    assert strike_axis(cartesian) == strike_axis(joint) == (0.0, -1.0)  # outward, to the right
    assert strike_axis(front) == (1.0, 0.0)
    robot = load_robot(joint.robot)
    short = SimOptions(time_limit_s=0.05)
    at_joint = np.asarray(simulate(joint, robot, short).result.ball_start_m)
    at_cartesian = np.asarray(simulate(cartesian, robot, short).result.ball_start_m)
    assert np.allclose(at_joint, at_cartesian, atol=1e-9)
    # beside the right foot: to its right, by more than half the foot's width, not ahead of it
    foot = robot.spec.foot.polygon
    half_width = max(abs(y) for _, y in foot)
    toe_x = max(x for x, _ in foot)
    sole = joint.elements[0].pose("right_foot")
    dx, dy = at_joint[0] - sole.x, at_joint[1] - sole.y
    assert -dy > half_width and dx < toe_x
