"""designer.sim.loop: the servoed model, the settle, one control tick (sensors, controller,
servo ramp, pushes, physics, contact watch), the servo demand and the fall test, on darwin_op."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from designer import load_robot
from designer.errors import OptionError
from designer.feedback.protocol import SensorSample
from designer.frames import FloatArray
from designer.kick.io import load_kick
from designer.robot.platform import DEFAULT_ROBOTS_DIR, Robot
from designer.sim import loop
from designer.sim.loop import FALL_COS, Loop, ServoedModel, push_force, servoed_model, settle
from designer.sim.perturb import Push
from designer.sim.run import simulate
from designer.sim.world import place_ball, scene_for
from designer.walk import WalkController
from designer.walk.controller import joint_targets


class _Hold:
    """A controller that sends the same joint targets every tick and keeps what it was fed."""

    def __init__(self, q: FloatArray) -> None:
        self.q = q
        self.seen: list[SensorSample] = []

    def step(self, sensors: SensorSample) -> FloatArray:
        self.seen.append(sensors)
        return self.q


@pytest.fixture(scope="module")
def robot() -> Robot:
    return load_robot("darwin_op")


def _standing(robot: Robot, ball: tuple[float, float] | None = None) -> tuple[ServoedModel, _Hold]:
    """darwin_op settled at the walk's stance, and a controller holding it."""
    built = servoed_model(scene_for(robot), robot)
    walk = WalkController(robot)
    walk.reset()
    poses = walk.poses()
    q0 = joint_targets(robot, poses, compensate=False)[0][0]
    settle(built, poses.torso[0], q0, ball)
    return built, _Hold(q0)


def test_a_tick_is_one_control_period_of_physics(robot) -> None:
    built, hold = _standing(robot)
    loop = Loop(built)
    t0 = built.data.time
    period = loop.tick(hold, 0.0)
    assert built.data.time == pytest.approx(t0 + built.nsub * built.dt)
    assert np.array_equal(period.target, hold.q) and hold.seen == [period.sensors]
    assert period.sensors.t == 0.0 and not period.near and period.contact_t is None
    assert np.array_equal(built.servo.goal[built.scene.index.act_of_joint], hold.q)
    for k in range(1, 50):
        loop.tick(hold, k / robot.control_rate)
    assert not loop.fallen()  # a settled robot holding its stance stands


def test_one_bulk_call_steps_the_same_numbers_as_step_by_step(robot) -> None:
    """``bulk``: a period whose goals stay put is one MuJoCo call, with identical numbers."""
    runs = []
    for bulk in (False, True):
        built, hold = _standing(robot)
        loop = Loop(built, bulk=bulk, demand=True)
        for k in range(20):
            loop.tick(hold, k / robot.control_rate)
        assert loop.demand is not None
        runs.append((built.data.qpos.copy(), loop.demand.max_error.copy()))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.all(runs[1][1] <= runs[0][1] + 1e-12)  # judged at the period's end only


def test_the_servo_demand_sees_a_target_beyond_the_stall_torque(robot) -> None:
    built, hold = _standing(robot)
    loop = Loop(built, demand=True)
    loop.tick(hold, 0.0)
    assert loop.demand is not None and float(loop.demand.ratio.max()) < 1.0
    assert loop.demand.saturated_s == 0.0
    far = _Hold(hold.q + 0.5)  # every joint 0.5 rad off, past limit / kp (~0.19 rad)
    for k in range(1, 30):
        loop.tick(far, k / robot.control_rate)
    assert float(loop.demand.ratio.max()) > 1.0 and loop.demand.saturated_s > 0.0


def test_the_servo_demand_judged_in_batches_is_judged_as_each_period(
    robot, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The demand keeps periods and judges them in batches: with a batch smaller than a few
    periods (judged many times, across period boundaries) its figures are those of one batch
    for the whole run, to the last bit."""
    figures = []
    for rows in (loop.DEMAND_BUFFER_ROWS, 1):  # 1: a batch as long as the longest period
        monkeypatch.setattr(loop, "DEMAND_BUFFER_ROWS", rows)
        built, hold = _standing(robot)
        run = Loop(built, demand=True)
        far = _Hold(hold.q + 0.5)
        for k in range(30):
            run.tick(far if k % 7 < 4 else hold, k / robot.control_rate)
        assert run.demand is not None
        figures.append((run.demand.max_error.copy(), run.demand.saturated_s))
    assert np.array_equal(figures[0][0], figures[1][0]) and figures[0][1] == figures[1][1]
    assert figures[0][1] > 0.0


def test_a_push_moves_the_torso_and_only_while_it_lasts(robot) -> None:
    push = Push(0.0, (0.0, 30.0, 0.0), 0.05)
    assert np.array_equal(push_force([push, push], 0.01), [0.0, 60.0, 0.0])
    assert np.array_equal(push_force([push], 0.05), np.zeros(3))
    ys = []
    for pushes in ((), (push,)):
        built, hold = _standing(robot)
        loop = Loop(built, pushes=pushes)
        for k in range(10):
            loop.tick(hold, k / robot.control_rate)
        ys.append(float(built.data.qvel[1]))
    assert ys[1] > ys[0] + 0.05  # pushed to the left (+y)


def test_the_contact_watch_finds_the_foot_on_the_ball(robot) -> None:
    """A ball put into the right foot's toe: the first contact's
    time lies within the period, its geom is the robot's; unwatched, none is reported. 2 cm in:
    ROBOTIS' sole is 8 mm thick and at that height the 65 mm ball's surface lies 11 mm behind
    its equator, so 1 cm into the toe line misses the box by 1.4 mm."""
    built, hold = _standing(robot)
    ix = built.scene.index
    place_ball(built.scene, built.model, built.data, "right", (-0.02, 0.0))
    gaps = [
        mujoco.mj_geomDistance(built.model, built.data, ix.ball_geom, int(g), 0.1, None)
        for g in ix.robot_geoms
    ]
    assert min(gaps) < 0.0  # the ball overlaps the foot's geom
    loop = Loop(built)
    loop.watch_contact = True
    found = [loop.tick(hold, k / robot.control_rate) for k in range(3)]
    hits = [p for p in found if p.contact_t is not None]
    assert hits, "no contact"
    first = hits[0].contact_t
    assert first is not None and 0.0 < first <= 1.0 / robot.control_rate + 1e-12
    assert hits[0].contact_geom in set(np.asarray(ix.robot_geoms).tolist())
    loop.watch_contact = False
    assert loop.tick(hold, 0.03).contact_t is None


def test_the_fall_test_is_the_torso_tilt_or_height(robot) -> None:
    built, _ = _standing(robot)
    loop = Loop(built)
    assert not loop.fallen()
    ix = built.scene.index
    built.data.xmat[ix.torso_body][8] = FALL_COS - 1e-6  # tilted just past 45°
    assert loop.fallen()


def test_the_physics_step_is_checked_against_the_control_period(robot) -> None:
    with pytest.raises(OptionError, match=r"timestep 0\.5 s: must be between"):
        servoed_model(scene_for(robot), robot, timestep=0.5)


@pytest.mark.parametrize("robot_id", ["nao", "op3", "nimbro_op2x"])  # darwin_op's ball is
def test_periods_not_searched_for_a_contact_give_the_same_run(  # never clear before contact
    robot_id: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A simulate run steps a period clear of the ball without looking for a contact after
    every step; with every period searched (no geom ever counts as clear) each figure is the
    same: no contact starts in a period the loop does not search."""
    robot = load_robot(robot_id)
    kick = load_kick(DEFAULT_ROBOTS_DIR.parent / "kicks" / robot_id / "front_right.json")
    steps, unsearched = loop.Loop._steps, []

    def counted(self: loop.Loop, rows: FloatArray, lengths: FloatArray | None) -> None:
        unsearched.append(self.watch_contact)
        steps(self, rows, lengths)

    monkeypatch.setattr(loop.Loop, "_steps", counted)
    fast = simulate(kick, robot).result
    assert any(unsearched)  # some period watched for a contact was stepped unsearched
    near = loop.ImpactWindow.near

    def never_clear(self: loop.ImpactWindow, *args: Any, **kwargs: Any) -> bool:
        finer = near(self, *args, **kwargs)
        self.clear = False  # every period searched, as before issue 25
        return finer

    monkeypatch.setattr(loop.ImpactWindow, "near", never_clear)
    searched = simulate(kick, robot).result
    assert searched == fast
    assert fast.start_time_s is not None  # the kick met the ball


@pytest.mark.parametrize("robot_id", ["darwin_op", "op3"])
def test_the_ball_contact_sensor_counts_the_robot_ball_contacts_after_every_step(
    robot_id: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The loop reads the contact list only after a step whose contact sensor counts a
    robot–ball contact: over a whole kick, after every physics step of the scene, the sensor's
    count is the number of robot–ball pairs in MuJoCo's contact list (the list the loop read
    after every step before the sensor)."""
    robot = load_robot(robot_id)
    kick = load_kick(DEFAULT_ROBOTS_DIR.parent / "kicks" / robot_id / "front_right.json")
    ix = scene_for(robot).index
    robot_geoms = set(ix.robot_geoms.tolist())
    step = mujoco.mj_step
    counts: list[tuple[float, int]] = []

    def counted(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
        step(m, d, nstep=nstep)
        if m.nbody > 2:  # the scene (the field alone has no robot)
            pairs = d.contact.geom[: d.ncon].tolist()
            ball = [p for p in pairs if ix.ball_geom in p and set(p) & robot_geoms]
            counts.append((float(d.sensordata[ix.ball_contact_adr]), len(ball)))

    monkeypatch.setattr(mujoco, "mj_step", counted)
    result = simulate(kick, robot).result
    assert result.start_time_s is not None  # the kick met the ball
    assert any(n for _, n in counts)  # steps with the ball touching the robot were seen
    assert all(sensed == n for sensed, n in counts)
