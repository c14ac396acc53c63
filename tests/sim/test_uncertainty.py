"""``simulate --uncertainty`` and ``play --uncertainty``: the kick at both ends of every ranged
figure, one at a time."""

from __future__ import annotations

import json
import threading

import pytest

from designer.cli import main
from designer.errors import CancelledError
from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.run import simulate
from designer.sim.uncertainty import ranged_figures, uncertainty, uncertainty_runs

from ..conftest import KICKS


def test_the_side_kick_with_its_uncertainty() -> None:
    robot = load_robot("darwin_op")
    kick = load_kick(KICKS / "darwin_op" / "side_right.json")
    u = uncertainty(kick, robot)
    assert u.nominal_m == simulate(kick, robot).result.distance_m
    assert u.low_m <= u.nominal_m <= u.high_m
    spreads = {s.name: s for s in u.spreads}
    assert set(spreads) == {
        "ball restitution",
        "ball contact time",
        "rolling deceleration",
        "friction",
        "armature",
        "servo friction",
        "gain",
    }
    roll = spreads["rolling deceleration"]
    decel = robot.surface.rolling_deceleration_mps2
    assert (roll.low_value, roll.high_value) == (decel.low, decel.high)
    assert roll.low_m > u.nominal_m > roll.high_m  # a slower-stopping surface rolls farther
    # the ball rolls out at v²/2a: the distance scales about as 1/a once it rolls
    assert roll.low_m / roll.high_m > 1.5
    assert u.most == max(u.spreads, key=lambda s: s.spread_m).name
    assert u.line().startswith(f"{u.nominal_m:.2f} m ({u.low_m:.2f}–{u.high_m:.2f} m; most from")


def test_platforms_without_published_servo_figures_say_so() -> None:
    figures, fixed = ranged_figures(load_robot("nao"))
    assert "armature" not in figures and fixed == ("armature", "servo friction")
    figures, fixed = ranged_figures(load_robot("darwin_op"))
    assert "armature" in figures and fixed == ()


def test_simulate_uncertainty_json_and_its_refusal(capsys: pytest.CaptureFixture[str]) -> None:
    kick = str(KICKS / "darwin_op" / "side_right.json")
    assert main(["simulate", kick, "--uncertainty", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    u = doc["uncertainty"]
    assert u["nominal_m"] == pytest.approx(doc["distance_m"], abs=1e-4)
    assert u["low_m"] <= u["nominal_m"] <= u["high_m"] and len(u["parameters"]) == 7
    assert main(["simulate", kick, "--uncertainty", "--trials", "2", "--randomize"]) == 2
    assert "--uncertainty applies to single runs only" in capsys.readouterr().err


def test_a_cancelled_uncertainty_starts_no_further_run() -> None:
    """Once ``cancel`` is set no further run starts: the runs done are reported, then
    :class:`CancelledError` (the editor's *Cancel uncertainty*)."""
    robot = load_robot("darwin_op")
    kick = load_kick(KICKS / "darwin_op" / "side_right.json")
    cancel = threading.Event()
    done: list[int] = []

    def progress(k: int) -> None:
        done.append(k)
        cancel.set()  # after the nominal run

    with pytest.raises(CancelledError, match="stopped early"):
        uncertainty(kick, robot, progress=progress, cancel=cancel)
    assert done == [1] and uncertainty_runs(robot) == 15


@pytest.mark.slow
def test_play_uncertainty_of_a_walk_kick(capsys: pytest.CaptureFixture[str]) -> None:
    """``play --uncertainty``: a walk-kick (which ``simulate`` does not run) played nominal and
    at both ends of every ranged figure; the nominal is the plain play's distance."""
    kick = str(KICKS / "darwin_op" / "walk_front_right.json")
    assert main(["play", kick, "--uncertainty", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    u = doc["uncertainty"]
    assert u["nominal_m"] == pytest.approx(doc["distance_m"], abs=1e-4)
    assert u["low_m"] < u["nominal_m"] < u["high_m"] and len(u["parameters"]) == 7
    roll = next(p for p in u["parameters"] if p["name"] == "rolling deceleration")
    assert roll["low"]["distance_m"] > u["nominal_m"] > roll["high"]["distance_m"]
    assert main(["play", kick, "--uncertainty", "--trials", "2", "--randomize"]) == 2
    assert "--uncertainty applies to single plays only" in capsys.readouterr().err
