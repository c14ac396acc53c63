"""Closed-loop kicks in MuJoCo: shipped kicks, distance, randomised trials, the stabiliser's
effect under a push, determinism, impossible kicks, and the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from designer.cli import main
from designer.controllers.stationary import prepare
from designer.kick.io import kick_from_dict, load_kick
from designer.kick.playable import check_playable, not_playable
from designer.motion.strike import strike_axis
from designer.motion.trajectory import generate
from designer.robot.platform import list_robots, load_robot
from designer.sim.perturb import lateral_push
from designer.sim.result import METRIC_KEYS
from designer.sim.run import SimOptions, forget_settled_stances, simulate
from designer.sim.trials import TrialOptions, run_trials, summarize
from designer.validate.report import validate_kick

from ..conftest import ROOT, spy_calls

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)

FRONT = ROOT / "kicks" / "darwin_op" / "front_right.json"


def _shipped() -> list[Path]:
    files = []
    for robot in list_robots():
        for path in sorted((ROOT / "kicks" / robot).glob("*.json")):
            if load_kick(path).type == "stationary":
                files.append(path)
    return files


@pytest.fixture(scope="module")
def front():
    kick = load_kick(FRONT)
    robot = load_robot(kick.robot)
    return kick, robot, prepare(robot, kick)


@pytest.mark.parametrize("path", _shipped(), ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_shipped_stationary_kick_stays_up_and_moves_the_ball(path: Path) -> None:
    """Front kicks move the ball forward; side kicks along their strike (sideways)."""
    kick = load_kick(path)
    robot = load_robot(kick.robot)
    assert validate_kick(kick, robot).ok
    result = simulate(kick, robot).result
    assert not result.fell, result.summary()
    assert result.start_time_s is not None
    travel = np.subtract(result.ball_end_m, result.ball_start_m)
    assert travel @ np.asarray(strike_axis(kick)) > 0.05, result.summary()
    if strike_axis(kick) == (1.0, 0.0):
        assert travel[0] > 0.05


def test_darwin_front_kick_goes_1_8_m_straight(front) -> None:
    """Issue 9's bar: at least 1.8 m nominal, within 15 degrees of straight. Met since the
    paper's ball (a tennis ball, restitution 0.745) rolls on its carpet (0.35 m/s², issue 21):
    on the old 0.29-restitution street-hockey ball and unsourced turf it rolled 1.65 m."""
    kick, robot, plan = front
    result = simulate(kick, robot, plan=plan).result
    assert not result.fell
    assert result.direction_deg is not None and abs(result.direction_deg) <= 15.0
    assert result.distance_m >= 1.8


def test_darwin_front_kick_goes_2_m_with_ideal_servos(front) -> None:
    """Issue 3's bar under the servo model it was set in: the kick re-tuned for the DC servos
    rolls 2.0 m at 15.3 deg with ideal servos and the stabiliser off (the kick tuned for the
    ideal servos went 2.17 m at -1.8 deg)."""
    kick, robot, plan = front
    result = simulate(kick, robot, SimOptions(servo_model="ideal", stabilize=False), plan=plan)
    assert result.result.servo_model == "ideal"
    assert not result.result.fell
    assert result.result.distance_m >= 2.0
    direction = result.result.direction_deg
    assert direction is not None and abs(direction) <= 20.0


def test_json_has_the_promised_keys_first(front) -> None:
    kick, robot, plan = front
    doc = simulate(kick, robot, plan=plan).result.to_json()
    assert tuple(doc)[: len(METRIC_KEYS)] == METRIC_KEYS
    assert doc["start_time_s"] < doc["total_time_s"]
    assert doc["total_time_s"] >= plan.trajectory.t[-1]
    assert doc["direction_deg"] is not None and abs(doc["direction_deg"]) < 15
    json.dumps(doc)


def test_twenty_randomised_trials_fall_at_most_once_and_average_1_5_m(front) -> None:
    """Issue 9 item 6's trial bar under the DC servos: at most 1 fall in 20 and a mean of at
    least 1.5 m (the re-tuned kick: 1.77 ± 0.25 m, no falls at seed 7; it was tuned on 6
    trials of seed 0, so seed 7 is unseen; the kick tuned for the ideal servos: 1.38 ± 0.16 m)."""
    kick, robot, _ = front
    doc = summarize(run_trials(kick, robot, 20, TrialOptions(seed=7), jobs=2))
    assert doc["falls"] <= 1
    assert doc["distance_m"]["mean"] >= 1.5


def test_twenty_randomised_unstabilised_trials_fall_at_most_once(front) -> None:
    kick, robot, _ = front
    results = run_trials(
        kick, robot, 20, TrialOptions(seed=7, sim=SimOptions(stabilize=False)), jobs=2
    )
    doc = summarize(results)
    assert doc["trials"] == 20 and len(doc["runs"]) == 20
    assert doc["falls"] <= 1
    pushes = {r.perturbation["push"]["force_n"][1] for r in results if r.perturbation}
    assert len(pushes) > 1  # every trial really was perturbed differently


def test_stabiliser_saves_the_kick_from_a_push(front) -> None:
    kick, robot, plan = front
    push = lateral_push(robot, float(plan.trajectory.com[0, 2]), 0.9, -1.0, scale=3.0)
    on = simulate(kick, robot, SimOptions(push=push), plan=plan).result
    off = simulate(kick, robot, SimOptions(push=push, stabilize=False), plan=plan).result
    assert not on.fell
    assert off.fell or off.distance_m < 0.8 * on.distance_m


def test_same_seed_same_numbers(front) -> None:
    kick, robot, _ = front
    a = summarize(run_trials(kick, robot, 2, TrialOptions(seed=3), jobs=1))
    b = summarize(run_trials(kick, robot, 2, TrialOptions(seed=3), jobs=2))
    c = summarize(run_trials(kick, robot, 2, TrialOptions(seed=4), jobs=1))
    assert a == b
    assert a["runs"] != c["runs"]


def test_a_kick_the_servos_cannot_follow_ends_in_a_clear_result(front) -> None:
    _, robot, _ = front
    doc = json.loads(FRONT.read_text())
    for e in doc["elements"]:
        e["duration"] = 0.04  # the whole kick in a quarter of a second
    doc["elements"][3]["right_foot"]["x"] = 0.1
    fast = kick_from_dict(doc)
    result = simulate(fast, robot, SimOptions(time_limit_s=3.0)).result
    assert result.fell or result.torque_warning
    assert result.max_torque_ratio > 1.0
    assert any("stall torque" in w for w in result.warnings)


def test_record_holds_the_time_series(front, tmp_path) -> None:
    kick, robot, plan = front
    run = simulate(kick, robot, SimOptions(record=True), plan=plan)
    out = tmp_path / "run.npz"
    assert run.recording is not None
    run.recording.save(out)
    with np.load(out) as z:
        n = len(z["t"])
        for key in ("qpos", "ctrl", "ball", "com", "zmp", "gyro", "accel", "imu_quat"):
            assert len(z[key]) == n, key
        assert z["ball"][-1, 0] > z["ball"][0, 0]
        assert json.loads(str(z["result"]))["distance_m"] == pytest.approx(
            run.result.distance_m, abs=1e-6
        )


def test_cli_simulate_json_and_errors(tmp_path, capsys) -> None:
    assert main(["simulate", str(FRONT), "--json", "--ball-offset", "0.01", "0"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(METRIC_KEYS) <= set(doc) and doc["fell"] is False
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "kick-designer.kick/1", "name": "x"}')
    assert main(["simulate", str(bad)]) == 1
    assert "missing required field" in capsys.readouterr().err
    other = json.loads(FRONT.read_text())
    other["robot"] = "no_such_robot"
    path = tmp_path / "other.json"
    path.write_text(json.dumps(other))
    assert main(["simulate", str(path)]) == 2
    assert "unknown robot" in capsys.readouterr().err


def test_cli_trials_json(capsys) -> None:
    assert (
        main(
            [
                "simulate",
                str(FRONT),
                "--trials",
                "2",
                "--randomize",
                "--seed",
                "1",
                "--jobs",
                "1",
                "--json",
            ]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["trials"] == 2 and {"mean", "std"} <= set(doc["distance_m"])
    assert len(doc["runs"]) == 2 and "falls" in doc


def test_settled_stance_is_reused_with_identical_numbers(front) -> None:
    from designer.sim import run as sim_run

    kick, robot, plan = front
    sim_run._SETTLED.clear()
    first = simulate(kick, robot, plan=plan).result
    assert len(sim_run._SETTLED) == 1  # the settled stance was kept
    again = simulate(kick, robot, plan=plan).result
    assert again.to_json() == first.to_json()


def test_ball_roll_finished_in_the_field_alone_matches_the_full_scene(front, monkeypatch) -> None:
    """Once the robot is at rest and the ball rolls away clear of it, the ball's roll continues
    in the field model; where it stops and when must not move."""
    from designer.sim import run as sim_run

    kick, robot, plan = front
    calls = []
    real = sim_run.roll_out

    def spy(*args, **kwargs):
        calls.append(args[3])  # first tick of the roll-out
        return real(*args, **kwargs)

    monkeypatch.setattr(sim_run, "roll_out", spy)
    fast = simulate(kick, robot, SimOptions(record=True), plan=plan)
    assert len(calls) == 1
    full = simulate(kick, robot, SimOptions(roll_out=False), plan=plan).result
    assert len(calls) == 1
    a, b = fast.result, full
    assert (a.start_time_s, a.total_time_s, a.fell) == (b.start_time_s, b.total_time_s, b.fell)
    assert np.allclose(a.ball_end_m, b.ball_end_m, atol=0.002)
    assert abs(a.sim_time_s - b.sim_time_s) <= 0.2
    assert fast.recording is not None
    rec = fast.recording.arrays
    assert len(rec["t"]) > calls[0]  # the roll-out's ticks are recorded too
    assert np.allclose(np.diff(rec["t"]), 1.0 / robot.control_rate)
    assert np.allclose(rec["ball"][-1, :2], a.ball_end_m, atol=0.01)
    assert rec["ball"][calls[0] + 5, 0] > rec["ball"][calls[0], 0]  # still rolling forward


def test_the_dc_servo_is_the_default_and_kicks_slower_than_the_ideal_one(front) -> None:
    """The default servo model is the DC motor's line (``servo_model`` "dc" in the JSON); the
    ideal servos (``--ideal-servo``) swing the leg faster: a faster, longer ball."""
    from designer.sim import run as sim_run

    kick, robot, plan = front
    sim_run.forget_settled_stances()
    default = simulate(kick, robot, plan=plan).result
    ideal = simulate(kick, robot, SimOptions(servo_model="ideal"), plan=plan).result
    assert len(sim_run._SETTLED) == 2  # each servo model settles its own stance
    assert default.to_json()["servo_model"] == "dc" and ideal.servo_model == "ideal"
    assert not default.fell and not ideal.fell
    # the kick re-tuned for the DC servos, on the paper's ball and carpet (issue 21): ball 2.38
    # against 2.68 m/s, 3.45 against 4.29 m (before: 1.72 against 1.95 m/s, 1.65 against 2.10 m)
    assert default.ball_speed_mps < 0.92 * ideal.ball_speed_mps
    assert default.distance_m < 0.85 * ideal.distance_m


def test_support_foot_figures_and_a_single_push(front, capsys) -> None:
    """``support_tilt_max_deg`` and ``cop_margin_min_m`` over single support; ``--push T FX FY``
    pushes once (world frame, N): 20 N to the left for 0.1 s in single support topples the
    unstabilised robot, whose support foot otherwise stays flat with its CoP inside."""
    kick, robot, plan = front
    calm = simulate(kick, robot, SimOptions(stabilize=False), plan=plan).result
    assert not calm.fell
    assert calm.support_tilt_max_deg is not None and calm.support_tilt_max_deg <= 2.0
    assert calm.cop_margin_min_m is not None and calm.cop_margin_min_m >= 0.005
    args = ["simulate", str(FRONT), "--json", "--no-stabilizer", "--push", "1.2", "0", "20"]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["fell"] is True
    assert doc["support_tilt_max_deg"] > 10.0
    assert doc["cop_margin_min_m"] < calm.cop_margin_min_m
    for bad, said in ((["-1", "0", "0"], "push time -1 s"), (["1", "inf", "0"], "push force FX")):
        assert main(["simulate", str(FRONT), "--push", *bad]) == 2
        err = capsys.readouterr().err
        assert said in err and "Traceback" not in err


def test_cli_names_the_servo_model_in_single_runs_and_trials(capsys) -> None:
    assert main(["simulate", str(FRONT), "--json", "--no-stabilizer", "--ideal-servo"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["servo_model"] == "ideal"
    assert doc["distance_m"] >= 2.0  # the kick as tuned before issue 9
    args = ["simulate", str(FRONT), "--json", "--ideal-servo", "--trials", "2", "--randomize"]
    assert main([*args, "--jobs", "1"]) == 0
    runs = json.loads(capsys.readouterr().out)["runs"]
    assert {r["servo_model"] for r in runs} == {"ideal"}  # trials take the servo model too


def test_settled_stances_are_kept_per_servo_model(front) -> None:
    """A run with ideal servos must not hand its settled stance to a DC-servo run."""
    kick, robot, plan = front
    forget_settled_stances()
    alone = simulate(kick, robot, plan=plan).result
    forget_settled_stances()
    simulate(kick, robot, SimOptions(servo_model="ideal"), plan=plan)
    after_ideal = simulate(kick, robot, plan=plan).result
    assert after_ideal.to_json() == alone.to_json()


def test_cli_simulate_generates_and_checks_the_kick_once(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """One load, one validation, one trajectory: the single run, and the trials with the
    recorded first trial, simulate the trajectory the validation generated; whether the kick
    plays is asked once by the load (and reported by the validation: 2 calls of
    ``not_playable``), never again by the simulation (no ``check_playable``)."""
    generated = spy_calls(monkeypatch, generate)
    asked = spy_calls(monkeypatch, not_playable)
    checked = spy_calls(monkeypatch, check_playable)
    assert main(["simulate", str(FRONT), "--json"]) == 0
    assert (len(generated), len(asked), len(checked)) == (1, 2, 0)
    capsys.readouterr()
    generated.clear()
    asked.clear()
    out = tmp_path / "first.npz"
    args = ["--trials", "2", "--randomize", "--jobs", "1", "--record", str(out)]
    assert main(["simulate", str(FRONT), "--json", *args]) == 0
    assert (len(generated), len(asked), len(checked)) == (1, 2, 0)
    assert json.loads(capsys.readouterr().out)["trials"] == 2 and out.stat().st_size > 0


def test_arm_targets_actuate_the_simulated_arms(front) -> None:
    """Format 4 joint targets reach MuJoCo: the controller sends them (ctrl) and the servoed arm
    follows (qpos) to within a few degrees at its element's end, as the stance without them."""
    kick, robot, _ = front
    elements = list(kick.elements)
    elements[1] = elements[1].model_copy(update={"joint_targets": {"l_sho_pitch": -45.0}})
    arms = kick.model_copy(update={"format": "kick-designer.kick/4", "elements": elements})
    run = simulate(arms, robot, SimOptions(record=True)).recording
    assert run is not None
    t_end = sum(e.duration for e in elements[:2])
    s = int(np.searchsorted(run.arrays["t"], t_end))
    ctrl = np.degrees(run.arrays["ctrl"][s, robot.joint_names.index("l_sho_pitch")])
    qpos = np.degrees(run.qpos[s, run.qpos_names.index("l_sho_pitch")])
    assert ctrl == pytest.approx(-45.0, abs=1.0)
    assert qpos == pytest.approx(-45.0, abs=5.0)
    assert np.degrees(run.qpos[0, run.qpos_names.index("l_sho_pitch")]) == pytest.approx(0, abs=2)
