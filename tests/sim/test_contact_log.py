"""The strike is the contact that launches the ball: a kick that first presses the ball's top
with its sole (three touches that move it little) and then strikes reports the strike's time,
speed and foot speed, not the first touch's."""

from __future__ import annotations

import copy
import json
import math

import pytest

from designer.kick.io import Kick, dump_kick, parse_kick
from designer.robot.platform import Robot
from designer.sim.run import simulate


def _brushing(kick: Kick, sole_z: float) -> Kick:
    """``kick`` with the raised foot moved over the ball, lowered onto its top (the sole at
    ``sole_z``, below the ball's top), lifted off, before the wind-up: one second more."""
    doc = json.loads(dump_kick(kick))
    lift = doc["elements"][1]

    def over(label: str, duration: float, z: float) -> dict[str, object]:
        e = copy.deepcopy(lift)
        e["label"], e["duration"] = label, duration
        e["right_foot"].update({"x": 0.04, "y": -0.037, "z": z, "pitch": 0.0})
        return e

    brush = [over("over the ball", 0.4, 0.09), over("on its top", 0.3, sole_z)]
    doc["elements"][2:2] = [*brush, over("lift off", 0.3, 0.10)]
    doc["name"] = "brush_then_kick"
    return parse_kick(json.dumps(doc))


@pytest.mark.parametrize("sole_z", [0.06, 0.05])
def test_a_brush_before_the_strike_does_not_count(
    darwin: Robot, front_right: Kick, sole_z: float
) -> None:
    plain = simulate(front_right, darwin).result
    brushed = simulate(_brushing(front_right, sole_z), darwin).result
    assert brushed.touches > 1 and plain.touches == 1
    assert brushed.first_touch_s is not None and brushed.start_time_s is not None
    assert plain.start_time_s is not None
    assert brushed.first_touch_s < brushed.start_time_s - 0.5  # the brush came first
    assert brushed.start_time_s == pytest.approx(plain.start_time_s + 1.0, abs=0.02)
    # the strike's speed (the ball nudged by the brush is met a little differently), not the
    # brush's few cm/s
    assert brushed.ball_speed_mps == pytest.approx(plain.ball_speed_mps, rel=0.15)
    assert brushed.contact_body == "r_foot"


def test_the_strikes_figures_are_the_balls_just_after_it(darwin: Robot, front_right: Kick) -> None:
    r = simulate(front_right, darwin).result
    assert r.launch_speed_mps is not None and r.launch_angle_deg is not None
    ground = r.launch_speed_mps * math.cos(math.radians(r.launch_angle_deg))
    assert ground == pytest.approx(r.ball_speed_mps, rel=1e-6)
    assert r.foot_speed_mps is not None and r.foot_speed_mps > 0.5
    # a ball struck by a heavier foot leaves faster than the foot, at most (1 + e) times it
    e = darwin.ball.restitution.nominal
    assert r.foot_speed_mps < r.launch_speed_mps < (1 + e) * r.foot_speed_mps
    assert r.spin_rps is not None and r.spin_rps >= 0.0
    doc = r.to_json()
    for key in ("launch_speed_mps", "launch_angle_deg", "spin_rps", "foot_speed_mps"):
        assert key in doc
