"""What a randomised trial perturbs (designer.sim.perturb) and that each part reaches the run."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from designer.controllers.stationary import prepare
from designer.kick.io import Kick, load_kick
from designer.motion.strike import strike_axis
from designer.robot.platform import Robot
from designer.sim import perturb
from designer.sim.run import SimOptions, simulate
from designer.sim.trials import trial_perturbation
from tests.conftest import KICKS


@pytest.mark.parametrize("name", ["front_right", "side_right"])
def test_ball_depth_side_and_bearing_within_the_alignment_tolerance(
    darwin: Robot, name: str
) -> None:
    kick = load_kick(KICKS / "darwin_op" / f"{name}.json")
    plan = prepare(darwin, kick)
    u = np.asarray(strike_axis(kick))
    n = np.array([-u[1], u[0]])
    drawn = [trial_perturbation(darwin, plan, 3, i) for i in range(60)]
    offsets = np.array([p.ball_offset_m for p in drawn])
    depth, side = offsets @ u, offsets @ n
    bearing = np.array([p.ball_bearing_deg for p in drawn])
    for values, limit in ((depth, 0.02), (side, 0.02), (bearing, 10.0)):
        assert np.all(np.abs(values) <= limit)
        assert values.max() > 0.7 * limit and values.min() < -0.7 * limit  # the whole range
    bias = np.array([p.gyro_bias_rps for p in drawn])
    assert np.all(np.abs(bias) <= math.radians(1.0)) and bias.std() > 0
    assert {p.sensor_delay_ticks for p in drawn} == {1}
    assert {p.gyro_noise_rps for p in drawn} == {math.radians(0.05)}
    assert len({p.noise_seed for p in drawn}) == 60


def test_trial_push_is_a_quarter_of_the_capture_point_limit(darwin: Robot) -> None:
    h = 0.206
    limit = perturb.capture_limit_mps(darwin, h)
    assert limit == pytest.approx(0.033 * math.sqrt(9.81 / h))  # half the 66 mm sole width
    impulse = perturb.platform_push_impulse(darwin, h)
    assert impulse == pytest.approx(darwin.mass * 0.25 * limit)
    push = perturb.lateral_push(darwin, h, 1.0, -1.0, scale=4.0)
    assert push.force_n[1] == pytest.approx(-4.0 * impulse / perturb.PUSH_DURATION_S)


def _runs(kick: Kick, robot: Robot, **changes: object) -> tuple[dict, dict]:
    plan = prepare(robot, kick)
    quiet = dataclasses.replace(
        trial_perturbation(robot, plan, 2, 0),
        push=None,
        ball_offset_m=(0.0, 0.0),
        ball_bearing_deg=0.0,
        gyro_bias_rps=(0.0, 0.0, 0.0),
        gyro_noise_rps=0.0,
        sensor_delay_ticks=0,
    )
    a = simulate(kick, robot, SimOptions(perturbation=quiet), plan=plan).result.to_json()
    changed = dataclasses.replace(quiet, **changes)  # type: ignore[arg-type]
    b = simulate(kick, robot, SimOptions(perturbation=changed), plan=plan).result.to_json()
    return a, b


def test_one_period_of_sensor_latency_reaches_the_stabiliser(
    darwin: Robot, front_right: Kick
) -> None:
    a, b = _runs(front_right, darwin, sensor_delay_ticks=1)
    assert a["support_tilt_max_deg"] != b["support_tilt_max_deg"]


def test_gyro_bias_and_noise_reach_the_stabiliser(darwin: Robot, front_right: Kick) -> None:
    a, b = _runs(front_right, darwin, gyro_bias_rps=(0.0, math.radians(1.0), 0.0))
    assert a["support_tilt_max_deg"] != b["support_tilt_max_deg"]
    a, c = _runs(front_right, darwin, gyro_noise_rps=math.radians(0.05), noise_seed=4)
    assert c["support_tilt_max_deg"] != a["support_tilt_max_deg"]
    _, d = _runs(front_right, darwin, gyro_noise_rps=math.radians(0.05), noise_seed=4)
    assert d == c  # the noise is seeded: the same run twice


def test_bearing_turns_the_ball_about_the_torso(darwin: Robot, front_right: Kick) -> None:
    a, b = _runs(front_right, darwin, ball_bearing_deg=10.0)
    _, ay = a["ball_start_m"]
    bx, by = b["ball_start_m"]
    assert by > ay + 0.01  # counter-clockwise: a ball ahead of the robot moves to its left
    assert bx > 0.05  # and stays ahead of it
