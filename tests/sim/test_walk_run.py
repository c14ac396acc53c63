"""The walk in MuJoCo (designer/sim/walk_run.py) and the ``walk`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from designer import load_robot
from designer.cli import main
from designer.errors import WorkLimitError
from designer.sim.walk_run import (
    WalkCommand,
    WalkOptions,
    check_commands,
    simulate_walk,
    walk_trials,
)
from designer.walk.walk_errors import WalkCommandError

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)


@pytest.fixture(scope="module")
def darwin():
    return load_robot("darwin_op")


def test_short_forward_walk_moves_the_torso_forward_without_falling(darwin):
    r = simulate_walk(darwin, [WalkCommand(0.2, 0.0, 0.0, 2.0)]).result
    assert not r.fell and r.stopped
    dx, dy = r.displacement_m
    assert dx > 0.2 and abs(dy) < 0.05  # forward, not sideways
    assert r.distance_m == pytest.approx(float(np.hypot(dx, dy)))
    assert abs(r.heading_change_deg) < 10.0
    assert r.mean_speed_mps == pytest.approx(r.distance_m / 2.0)
    assert r.zmp_margin_min_m is not None and r.zmp_margin_min_m > -0.005
    assert r.steps >= 8


# with the former guessed sole box it drifted 0.15 m in 2.5 s (the stance foot turned back on
# the ground each closing step); on ROBOTIS' wider sole 0.075 m, turning 153 deg / -146 deg
def test_turning_in_place_turns_the_torso(darwin):
    r = simulate_walk(darwin, [WalkCommand(0.0, 0.0, 1.0, 2.5)]).result
    assert not r.fell
    assert r.heading_change_deg > 60.0  # counter-clockwise, as commanded
    assert r.distance_m < 0.1  # in place
    right = simulate_walk(darwin, [WalkCommand(0.0, 0.0, -1.0, 2.5)]).result
    assert not right.fell and right.heading_change_deg < -60.0


def test_sidestep_moves_the_torso_sideways(darwin):
    r = simulate_walk(darwin, [WalkCommand(0.0, 0.1, 0.0, 2.5)]).result
    assert not r.fell
    dx, dy = r.displacement_m
    assert dy > 0.1 and abs(dx) < 0.06  # the authors' supportSideX leans it back: -0.055 m
    right = simulate_walk(darwin, [WalkCommand(0.0, -0.1, 0.0, 2.5)]).result
    assert not right.fell and right.displacement_m[1] < -0.1


# each leg of the course: forward at the top speed (m/s, s), in place at the top turning rate
# (darwin_op 1.05, op3 0.87 rad/s; s), 0.1 m/s sideways (s)
COURSE = {"darwin_op": (0.20, 14.0, 5.0, 8.0), "op3": (0.24, 8.0, 7.0, 6.0)}


@pytest.mark.parametrize("robot_id", sorted(COURSE))
def test_the_course_two_metres_half_turn_half_metre_sidestep_start_and_stop(robot_id):
    """The issue's course: 2 m forward, 180° in place, 0.5 m sideways, each from standing to
    standing, and a walk stopped and restarted on command, all without falling."""
    robot = load_robot(robot_id)
    top, fwd_s, turn_s, side_s = COURSE[robot_id]
    forward = simulate_walk(robot, [WalkCommand(top, 0.0, 0.0, fwd_s)]).result
    assert not forward.fell and forward.stopped and forward.displacement_m[0] >= 2.0
    top_turn = float(robot.spec.walk.velocity_limits[1][2])
    turn = simulate_walk(robot, [WalkCommand(0.0, 0.0, top_turn, turn_s)]).result
    assert not turn.fell and turn.stopped and turn.heading_change_deg >= 180.0
    side = simulate_walk(robot, [WalkCommand(0.0, 0.1, 0.0, side_s)]).result
    assert not side.fell and side.stopped and side.displacement_m[1] >= 0.5
    stand = WalkCommand(0.0, 0.0, 0.0, 2.0)
    go = WalkCommand(0.15, 0.0, 0.0, 1.5)
    run = simulate_walk(robot, [go, stand, go, stand], WalkOptions(record=True))
    assert not run.result.fell and run.result.stopped
    rec = run.recording
    assert rec is not None
    t, x = rec.arrays["t"], rec.arrays["qpos"][:, 0]
    speed = np.gradient(x, t)

    def mean_speed(a: float, b: float) -> float:
        rows = (t >= a) & (t < b)
        return float(np.mean(speed[rows]))

    assert mean_speed(0.5, 1.5) > 0.05  # walking
    assert abs(mean_speed(3.2, 3.5)) < 0.03  # stopped on the zero command (1.5 s to 3.5 s)
    assert mean_speed(4.0, 5.0) > 0.05  # started again
    assert abs(mean_speed(t[-1] - 0.3, t[-1])) < 0.03  # stopped at the end


def test_gyro_feedback_changes_the_joint_targets(darwin):
    on = simulate_walk(darwin, [WalkCommand(0.1, 0.0, 0.0, 1.0)], WalkOptions(record=True))
    off = simulate_walk(
        darwin, [WalkCommand(0.1, 0.0, 0.0, 1.0)], WalkOptions(feedback=False, record=True)
    )
    assert on.result.feedback and not off.result.feedback
    assert on.recording is not None and off.recording is not None
    n = 50
    diff = np.abs(on.recording.arrays["ctrl"][:n] - off.recording.arrays["ctrl"][:n]).max()
    assert diff > 1e-4


def test_commands_beyond_the_limits_are_refused_naming_field_value_and_limit(darwin):
    with pytest.raises(WalkCommandError, match=r"command 1 vx 0\.5 m/s: must lie within"):
        check_commands(darwin, [WalkCommand(0.5, 0.0, 0.0, 1.0)])
    with pytest.raises(WalkCommandError, match=r"command 2 vyaw nan"):
        check_commands(darwin, [WalkCommand(0, 0, 0, 1), WalkCommand(0, 0, float("nan"), 1)])
    with pytest.raises(WalkCommandError, match="seconds -1"):
        check_commands(darwin, [WalkCommand(0.1, 0.0, 0.0, -1.0)])
    with pytest.raises(WorkLimitError, match="the limit is"):
        walk_trials(darwin, [WalkCommand(0.1, 0.0, 0.0, 100.0)], 5)


def test_randomised_trials_are_seeded(darwin):
    cmds = [WalkCommand(0.1, 0.0, 0.0, 1.0)]
    a = walk_trials(darwin, cmds, 2, seed=3)
    b = walk_trials(darwin, cmds, 2, seed=3)
    assert [r.distance_m for r in a.runs] == [r.distance_m for r in b.runs]
    assert a.runs[0].distance_m != a.runs[1].distance_m
    assert a.runs[0].perturbation is not None


def test_a_few_randomised_trials_walk_without_falling(darwin):
    """The bench's 20 trials in small: perturbed masses, friction, gains, a side push, gyro
    error and latency; a short walk at 0.15 m/s stands them all."""
    trials = walk_trials(darwin, [WalkCommand(0.15, 0.0, 0.0, 2.0)], 3, seed=1)
    assert trials.falls == 0
    assert all(r.perturbation is not None and r.perturbation["push"] for r in trials.runs)
    assert all(r.displacement_m[0] > 0.1 for r in trials.runs)
    doc = trials.to_json()
    assert doc["trials"] == 3 and doc["falls"] == 0 and len(doc["runs"]) == 3  # type: ignore[arg-type]


def test_walk_command_json_and_errors(capsys, tmp_path):
    out = tmp_path / "walk.npz"
    args = ["walk", "--robot", "darwin_op", "--command", "0.1", "0", "0", "2", "--json"]
    code = main([*args, "--record", str(out)])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    keys = ("distance_m", "heading_change_deg", "mean_speed_mps", "mean_lateral_mps")
    for key in (*keys, "mean_yaw_rate_radps", "fell", "zmp_margin_min_m"):
        assert key in doc
    assert doc["mean_lateral_mps"] == pytest.approx(doc["displacement_m"][1] / 2.0, abs=1e-6)
    assert doc["fell"] is False and doc["distance_m"] > 0.02
    with np.load(out) as z:
        assert z["qpos"].shape[0] > 100 and z["commands"].shape == (1, 4)
    assert main(["walk", "--robot", "darwin_op", "--command", "0.9", "0", "0", "1"]) == 1
    err = capsys.readouterr().err
    assert "vx 0.9 m/s" in err and "0.24]" in err and "Traceback" not in err
    one = ["walk", "--robot", "darwin_op", "--command", "0.1", "0", "0", "1"]
    assert main([*one, "--trials", "3"]) == 2
    assert "--randomize" in capsys.readouterr().err
    assert main([*one, "--kick", "9", "right"]) == 2
    assert "--kick TIME 9" in capsys.readouterr().err
    assert main(["walk", "--robot", "nosuch", "--command", "0.1", "0", "0", "1"]) == 2
    assert "unknown robot" in capsys.readouterr().err
