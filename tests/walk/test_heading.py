"""``designer/walk/heading.py``: the heading held against the walk's drift."""

from __future__ import annotations

import math

import numpy as np
import pytest

from designer.frames import rpy_to_wxyz
from designer.robot.platform import load_robot
from designer.sim.walk_run import WalkCommand, simulate_walk
from designer.walk.heading import LIMIT_RAD_S, HeadingHold, vertical_rate

PERIOD = 0.25


def test_the_vertical_rate_is_the_gyro_seen_from_the_world():
    """A torso pitched 20° turning about the world's vertical at 0.3 rad/s reads the turn
    split between its own z and x axes; the vertical rate is the 0.3 rad/s again."""
    quat = rpy_to_wxyz((0.0, math.radians(20.0), 0.5))
    tilt = math.radians(20.0)
    gyro = 0.3 * np.array([-math.sin(tilt), 0.0, math.cos(tilt)])  # R^T (0, 0, 0.3)
    assert vertical_rate(gyro, quat) == pytest.approx(0.3)


def _walk(hold: HeadingHold, steps: int, drift: float, made: float, command: float) -> list[float]:
    """A robot whose steps make ``made`` of their planned turn and turn ``drift`` rad/s on
    their own, commanded ``command`` rad/s: the heading's error (rad) after each step, from
    the first boundary's (where the hold's measurement starts)."""
    plan = yaw = intended = 0.0
    level = rpy_to_wxyz((0.0, 0.0, 0.0))
    errors = []
    for _ in range(steps):
        held = hold.rate * PERIOD
        planned = (command + hold.rate) * PERIOD
        turn = made * planned + drift * PERIOD
        for _ in range(25):  # the IMU integrated over the step's ticks
            hold.integrate((0.0, 0.0, turn / PERIOD), level, PERIOD / 25)
        yaw += turn
        plan += planned
        intended += command * PERIOD
        hold.observe(PERIOD, plan, held, True)
        errors.append(yaw - intended)
    return [e - errors[0] for e in errors]


def test_a_steady_drift_is_held_to_the_intended_heading():
    """0.07 rad/s of drift (darwin_op's sidesteps at 0.12 m/s) on a robot making 0.86 of its
    planned turns: the heading comes back within 0.1° of the intended one in 30 s, the held
    rate cancels the drift (the PI law's integral)."""
    hold = HeadingHold()
    errors = _walk(hold, 120, drift=0.07, made=0.86, command=0.0)
    assert abs(errors[-1]) < math.radians(0.1)
    assert hold.rate * 0.86 == pytest.approx(-0.07, abs=0.005)
    assert max(abs(e) for e in errors) < 0.2


def test_a_commanded_turn_made_short_does_not_run_the_hold_away():
    """A robot that makes 0.86 of its planned turns, commanded to turn: the hold makes up
    the shortfall (the intended heading is the command's) and stays within its limit; held
    against the plan with its own corrections, the error grew without bound."""
    hold = HeadingHold()
    errors = _walk(hold, 120, drift=0.0, made=0.86, command=0.2)
    assert abs(errors[-1]) < math.radians(0.1)
    assert abs(hold.rate) < LIMIT_RAD_S
    assert hold.rate == pytest.approx(0.2 / 0.86 - 0.2, abs=0.005)


def test_only_two_walking_steps_in_a_row_move_the_rate():
    hold = HeadingHold()
    level = rpy_to_wxyz((0.0, 0.0, 0.0))
    hold.observe(PERIOD, 0.0, 0.0, True)  # the first boundary: the baseline
    hold.integrate((0.0, 0.0, 0.4), level, PERIOD)
    hold.observe(PERIOD, 0.0, 0.0, False)  # a kick step ended: its turn counts in the error
    hold.observe(PERIOD, 0.0, 0.0, True)  # one walking step after it
    assert hold.rate == 0.0 and hold.error == pytest.approx(0.1)
    hold.observe(PERIOD, 0.0, 0.0, True)
    assert hold.rate < 0.0
    hold.forget()  # another controller turns the robot unseen: no jump in the error
    hold.integrate((0.0, 0.0, 4.0), level, PERIOD)
    rate = hold.rate
    hold.observe(PERIOD, 1.0, 0.0, True)
    assert hold.rate == rate and hold.error == pytest.approx(0.1)


@pytest.mark.slow
@pytest.mark.parametrize(("robot_id", "vy"), [("darwin_op", 0.12), ("op3", -0.10)])
def test_sidestepping_at_the_limit_keeps_the_heading(robot_id: str, vy: float):
    """Issue 22 item 3: sideways at the platform's limit for 10 s in MuJoCo, the turn within
    0.01 rad/s and the sideways speed within 15 % of the command (without the hold darwin_op
    turned 0.075 rad/s and made 0.93x, op3 −0.142 rad/s and 0.73x)."""
    r = simulate_walk(load_robot(robot_id), [WalkCommand(0.0, vy, 0.0, 10.0)]).result
    assert not r.fell
    assert abs(r.mean_yaw_rate_radps) < 0.01, r.mean_yaw_rate_radps
    assert abs(r.mean_lateral_mps - vy) < 0.15 * abs(vy), r.mean_lateral_mps
