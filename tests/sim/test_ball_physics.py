"""The contact model meets each platform's ball and surface sources, at the loop's steps and
4x finer: restitution within 0.05 over 0.5-3 m/s, rolling deceleration within 10 % from 1.5
down to 0.05 m/s."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from designer.kick.io import Kick
from designer.robot.platform import Robot, list_robots, load_robot
from designer.robot.playing_field import rolling_torque_nm
from designer.sim import world
from designer.sim.ball_physics import (
    DECELERATION_TOLERANCE,
    RESTITUTION_TOLERANCE,
    ROLL_BANDS_MPS,
    ball_report,
    drop_test,
    roll_speeds,
    roll_test,
)
from designer.sim.loop import IMPACT_SUBSTEPS
from designer.sim.world import TIMESTEP_S


@pytest.mark.parametrize("robot_id", list_robots())
def test_each_platforms_ball_meets_its_sources_at_both_steps(robot_id: str) -> None:
    robot = load_robot(robot_id)
    report = ball_report(robot.ball, robot.surface)
    assert report["ok"]
    ground = (robot.surface.ball_restitution or robot.ball.restitution).nominal
    for key in ("drop", "drop_finer"):
        assert len(report[key]) == 10
        for d in report[key]:
            source = ground if d["target"] == "ground" else robot.ball.restitution.nominal
            assert abs(d["restitution"] - source) <= RESTITUTION_TOLERANCE
    decel = robot.surface.rolling_deceleration_mps2.nominal
    for key in ("roll", "roll_finer"):
        assert [r["band_mps"][1] for r in report[key]][-1] == 0.05
        for r in report[key]:
            assert r["deceleration_mps2"] == pytest.approx(decel, rel=DECELERATION_TOLERANCE)


@pytest.mark.parametrize("end", ["low", "high"])
def test_the_ends_of_the_ranges_hold_too(end: str) -> None:
    """``simulate --uncertainty`` runs at each end: the model meets them as well."""
    for robot_id in ("darwin_op", "nao"):
        robot = load_robot(robot_id)
        ball = robot.ball.model_copy(
            update={
                "restitution": robot.ball.restitution.at(end),  # type: ignore[arg-type]
                "contact_time_s": robot.ball.contact_time_s.at(end),  # type: ignore[arg-type]
            }
        )
        decel = robot.surface.rolling_deceleration_mps2.at(end)  # type: ignore[arg-type]
        surface = robot.surface.model_copy(update={"rolling_deceleration_mps2": decel})
        assert all(d.ok for d in drop_test(ball, surface, TIMESTEP_S / IMPACT_SUBSTEPS))
        assert all(r.ok for r in roll_test(ball, surface))


def test_a_rolled_ball_goes_v_squared_over_2a_and_a_sliding_one_less() -> None:
    robot = load_robot("darwin_op")
    a = robot.surface.rolling_deceleration_mps2.nominal
    _, _, x = roll_speeds(robot.ball, robot.surface, 1.0, TIMESTEP_S)
    assert x[-1] == pytest.approx(1.0 / (2 * a), rel=0.05)
    _, _, slid = roll_speeds(robot.ball, robot.surface, 1.0, TIMESTEP_S, rolling=False)
    assert slid[-1] < 0.8 * x[-1]  # a ball launched without spin loses energy before it rolls


def test_mujocos_own_rolling_friction_fades_which_is_why_the_loop_applies_a_torque() -> None:
    """The reason for :class:`designer.sim.loop.RollingResistance`: MuJoCo's rolling friction
    (condim 6, the same deceleration's lever arm) is a soft constraint that, in the default
    pyramidal cone, slows the ball less and less below ~0.3 m/s; the torque holds it to 0.05."""
    robot = load_robot("darwin_op")
    ball, surface = robot.ball, robot.surface
    lever = rolling_torque_nm(ball, surface) / (ball.mass_kg * 9.81)
    spec = world.field_spec(ball, surface)
    pair = spec.pairs[0]
    pair.condim = 6
    mu, tor = surface.sliding_friction.nominal, surface.torsional_friction_m
    pair.friction = [mu, mu, tor, lever, lever]
    model = spec.compile()
    data = mujoco.MjData(model)
    r = ball.radius_m
    data.qpos[:7] = (0.0, 0.0, r, 1.0, 0.0, 0.0, 0.0)
    mujoco.mj_step(model, data, nstep=100)
    data.qvel[:] = 0.0
    data.qvel[0], data.qvel[4] = 0.3, 0.3 / r
    speeds = []
    for _ in range(1000):  # 10 s, every 10 ms
        mujoco.mj_step(model, data, nstep=10)
        speeds.append(float(np.hypot(*data.qvel[:2])))
    # from 0.3 to 0.05 m/s at the carpet's constant 0.35 m/s² takes 0.71 s; it takes longer
    slow = np.asarray(speeds)
    took = (int(np.argmax(slow < 0.05)) - int(np.argmax(slow < 0.3))) * 0.01
    assert took > 1.3 * (0.25 / surface.rolling_deceleration_mps2.nominal), took
    torqued = roll_test(ball, surface)
    assert all(abs(band.deceleration_mps2 / band.expected - 1) < 0.02 for band in torqued)


def test_a_kicked_ball_decelerates_as_its_surface_says_once_it_rolls(
    darwin: Robot, front_right: Kick
) -> None:
    """The recorded front kick's ball (10 ms samples): once it has landed and rolls (below
    1 m/s; above, the struck tennis ball still bounces and slides, as a real one does until
    v = v0 / (1 + k)), each band's deceleration is within 10 % of the carpet's 0.35 m/s²."""
    import numpy as np

    from designer.sim.run import SimOptions, simulate

    rec = simulate(front_right, darwin, SimOptions(record=True)).recording
    assert rec is not None
    t, ball = rec.arrays["t"], rec.arrays["ball"]
    v = np.hypot(*np.gradient(ball[:, :2], t, axis=0).T)
    after = np.arange(len(v)) > int(np.argmax(v > 0.5))  # after the strike
    expected = darwin.surface.rolling_deceleration_mps2.nominal
    for hi, lo in ROLL_BANDS_MPS[1:]:
        i, j = int(np.argmax(after & (v <= hi))), int(np.argmax(after & (v <= lo)))
        assert (v[i] - v[j]) / (t[j] - t[i]) == pytest.approx(expected, rel=DECELERATION_TOLERANCE)
