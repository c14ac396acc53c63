"""``kick-designer play``: walk to the ball, align online and kick inside the walk (MuJoCo)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from designer.cli import main
from designer.controllers.approach import SETTLE_S as STAND_S
from designer.controllers.approach import TRANSITION_S
from designer.errors import OptionError
from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.placement import _clearance, _sole_outline
from designer.sim.play import PlayError, play, start_overlap
from designer.sim.world import scene_for
from designer.walk import WalkController
from designer.walk.align import (
    SIDE_CLEAR_M,
    SIDE_HOLD_Y_M,
    SIDE_STRIKE_DEPTH_M,
    Aligner,
    Tolerance,
    correcting_command,
    kick_point,
    route_command,
    standing_target,
)
from designer.walk.kick_spec import front_walk_kick
from designer.walk.kick_steps import FrontWalkKick, side_walk_kick
from designer.walk.planner import StepPlanner
from designer.walk.se2 import pose_global

from ..conftest import KICKS

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)

WALK_RIGHT = KICKS / "darwin_op" / "walk_front_right.json"
SIDE_RIGHT = KICKS / "darwin_op" / "walk_side_right.json"


def test_the_target_puts_the_strike_point_on_the_ball() -> None:
    k = FrontWalkKick()
    ball = (0.3, -0.05)
    target = standing_target(ball, 0.3, "right", k, 0.035, 0.06, 0.04)
    # the kick foot strikes strike_ahead ahead of the standing foot, 2·foot_y to its right
    via = pose_global((k.strike_ahead, -0.07, 0.0), target)
    toe = pose_global((0.06 + 0.04 - 0.05, 0.0, 0.0), via)
    assert toe[:2] == pytest.approx(ball)
    assert target[2] == pytest.approx(0.3)
    nominal = kick_point(pose_global((0.0, 0.0, 0.0), (0, 0, 0)), "right", k, 0.035, 0.06, 0.04)
    assert nominal[1] == pytest.approx(0.0) and nominal[0] > k.support_ahead


def test_tolerances_are_the_authors() -> None:
    tol = Tolerance()
    assert (tol.x_m, tol.y_m, tol.yaw_deg) == (0.02, 0.01, 10.0)
    assert tol.holds((0.019, -0.009, 0.17)) and not tol.holds((0.0, 0.011, 0.0))
    spec = load_kick(WALK_RIGHT).walk
    assert spec is not None and (spec.alignment.x, spec.alignment.y) == (0.02, 0.01)


# a handful of the ±5 cm, ±20° grid (the report has all 27 placements), on both walking
# platforms (op3 aligned at none of (-0.05, -0.05, 20), (-0.05, 0.05, ±20), (0, -0.05, 20)
# before the gait-cycle sighting: its torso's sway made the sighting alternate by 2.5 cm)
PLACEMENTS = [(0.0, 0.0, 0.0), (0.05, 0.05, -20.0), (-0.05, -0.05, 20.0), (0.05, -0.05, 20.0)]


@pytest.mark.parametrize("robot_id", ["darwin_op", "op3"])
@pytest.mark.parametrize(("dx", "dy", "dth"), PLACEMENTS)
def test_balls_around_the_kick_point_are_kicked_in_the_intended_direction(
    robot_id: str, dx: float, dy: float, dth: float
) -> None:
    robot = load_robot(robot_id)
    kick = load_kick(KICKS / robot_id / "walk_front_right.json")
    assert kick.walk is not None
    _, right = StepPlanner(robot.spec.walk).stance()
    toe = float(robot.foot_polygon("right")[:, 0].max())
    nominal = kick_point(
        right, "right", front_walk_kick(kick.walk), robot.spec.walk.foot_y_m, toe,
        scene_for(robot).ball_radius,
    )  # fmt: skip
    r = play(kick, robot, ball_xy=(nominal[0] + dx, nominal[1] + dy), direction_deg=dth)
    assert not r.fell and r.kicked
    assert r.distance_m is not None and r.distance_m > 0.2
    assert r.direction_deg is not None and abs(r.direction_deg) < 15.0


# darwin_op's left kick at (+5 cm, 0, 0°) and (+4 cm, 0, 0°) fell before the sighting gate (the
# one fall of the 27 placements; the mirrored right kick stood by the parity of the walk's start)
START_PLACEMENTS = [(0.05, 0.0), (0.04, 0.0)]


@pytest.mark.parametrize(("dx", "dy"), START_PLACEMENTS)
def test_a_left_kick_close_to_the_start_waits_out_the_walks_first_cycles(
    dx: float, dy: float
) -> None:
    """The walk starts standing on the left foot, so a left kick's support step could follow
    one step earlier than the right's: the third step after standing, the walk still at its
    start's 0.07-0.09 m/s; its swing foot landed 3.5 cm short, toe first, and the robot fell in
    the kick step. The kick now waits for two whole gait cycles of sighting (1.0 s)."""
    from designer.sim.align_grid import GridSpec, Placement, kicked, play_placement

    path = KICKS / "darwin_op" / "walk_front_left.json"
    r = play_placement(GridSpec(path.read_text(), "darwin_op", None, Placement(dx, dy, 0.0)))
    assert kicked(r) and not r.fell
    assert r.align_time_s is not None and r.align_time_s >= 1.0
    assert r.distance_m is not None and r.distance_m > 0.3
    assert r.start_time_s is not None and r.start_time_s <= 1.0
    assert r.total_time_s is not None and r.total_time_s <= 1.3


def test_the_sighting_is_complete_after_two_gait_cycles() -> None:
    from designer.controllers.approach import GaitAverage

    g = GaitAverage(0.25, 0.01)  # 50 ticks a cycle
    for k in range(99):
        g.add((0.2, 0.0), 0.0)
        assert not g.complete, k
    g.add((0.2, 0.0), 0.0)
    assert g.complete


@pytest.mark.parametrize("bearing", [20.0, -20.0])
def test_op3_front_walk_kick_aligns_from_half_a_metre_at_20_degrees(bearing: float) -> None:
    """The capped approach from 0.5 m at +20° never aligned op3 before (the sighting's sway,
    the approach closing x before y and walking level with the ball). How far the ball goes
    is not this test's: op3's front walk-kick rolls it 0.15-0.44 m within ±2° and ±1 cm of
    this placement, with the heading hold as before it (designer/walk/README.md)."""
    robot = load_robot("op3")
    r = play(load_kick(KICKS / "op3" / "walk_front_right.json"), robot, 0.5, bearing)
    assert not r.fell and r.kicked and r.align_time_s is not None
    assert r.distance_m is not None and r.distance_m > 0.15
    assert r.direction_deg is not None and abs(r.direction_deg) < 15.0


def _nominal_ball(robot_id: str, path: object, foot: str) -> tuple[float, float]:
    """Where the uncorrected kick of file ``path`` from the walk's stance meets the ball."""
    robot = load_robot(robot_id)
    kick = load_kick(path)  # type: ignore[arg-type]
    assert kick.walk is not None
    left, right = StepPlanner(robot.spec.walk).stance()
    poly = robot.foot_polygon(foot)
    nominal = kick_point(
        right if foot == "right" else left, foot, front_walk_kick(kick.walk),  # type: ignore[arg-type]
        robot.spec.walk.foot_y_m, float(poly[:, 0].max()), scene_for(robot).ball_radius,
        float(abs(poly[:, 1]).max()),
    )  # fmt: skip
    return float(nominal[0]), float(nominal[1])


def test_the_side_target_puts_the_outer_edge_on_the_ball() -> None:
    """A side kick's alignment: the standing foot faces 90° from the kick direction, the kick
    foot's outer edge at the strike lies SIDE_STRIKE_DEPTH_M inside the ball."""
    k = side_walk_kick()
    ball, direction = (0.3, -0.05), -math.pi / 2 + 0.2  # to the right, turned 0.2 rad left
    target = standing_target(ball, direction, "right", k, 0.035, 0.052, 0.0325, 0.033)
    assert target[2] == pytest.approx(0.2)  # the feet at 90° to the kick direction
    via = pose_global((k.strike_ahead, -(0.07 + k.strike_out), 0.0), target)
    edge = pose_global((0.0, -0.033, 0.0), via)
    centre = pose_global((0.0, -(0.0325 - SIDE_STRIKE_DEPTH_M), 0.0), edge)
    assert centre[:2] == pytest.approx(ball)


@pytest.mark.parametrize(
    ("robot_id", "foot"),
    [
        ("darwin_op", "right"),
        ("darwin_op", "left"),
        ("op3", "right"),
    ],
)
def test_the_side_walk_kick_kicks_the_ball_sideways(robot_id: str, foot: str) -> None:
    """From 0.5 m at 20°, walking up facing ahead, the ball leaves to the kick foot's side
    (90° from the starting heading, within 15°) and the robot walks on without falling."""
    robot = load_robot(robot_id)
    kick = load_kick(KICKS / robot_id / f"walk_side_{foot}.json")
    r = play(kick, robot, approach=0.5, bearing_deg=20.0)
    assert not r.fell and r.kicked
    assert r.distance_m is not None and r.distance_m > 0.1
    assert r.direction_deg is not None and abs(r.direction_deg) < 15.0  # from ∓90°
    assert r.start_time_s is not None and r.start_time_s <= 1.0
    # within the capped approach (0.12 m/s forward at most): 0.5 m takes darwin_op 6 s ahead
    assert r.align_time_s is not None and r.align_time_s <= 8.0
    # the paper's bar on darwin_op (0.25 s steps); op3 walks 0.30 s steps
    assert r.total_time_s is not None and r.total_time_s <= (
        1.3 if robot_id == "darwin_op" else 1.35
    )


def test_the_side_route_walks_straight_at_the_fastest_the_caps_allow() -> None:
    """Far off, the route keeps the aim's direction (clipping each axis would walk the
    diagonal, then sideways only: 5+ s from 0.5 m at 20°) and turns toward the aim so that it
    lies within the caps' diagonal; near, it turns to the target's heading."""
    cap, period = (0.12, 0.05, 0.6), 0.25
    far = route_command((0.45, 0.30, 0.0), period, cap)
    assert far[0] == pytest.approx(0.075) and far[1] == pytest.approx(0.05)  # 0.45 : 0.30
    # turning left until the aim lies on the diagonal (vx and vy both at their caps)
    turn = math.atan2(0.30, 0.45) - math.atan2(0.05, 0.12)
    assert far[2] == pytest.approx(turn * 0.8 / (2 * period))
    ahead = route_command((0.45, 0.0, 0.0), period, cap)
    assert ahead.tolist() == pytest.approx([0.12, 0.0, 0.0])
    near = route_command((0.03, 0.01, -0.1), period, cap)
    assert near == pytest.approx(correcting_command((0.03, 0.01, -0.1), period))
    assert near[2] < 0.0  # to the target's heading, not the aim's bearing


def test_the_side_aim_holds_back_only_on_the_balls_side() -> None:
    """A right side kick: the ball lies right of the kick foot; standing right of the target
    (the ball's side), the aim lies behind it, growing from SIDE_HOLD_Y_M to twice it."""
    robot = load_robot("darwin_op")
    toe = float(robot.foot_polygon("right")[:, 0].max())
    radius = scene_for(robot).ball_radius
    aligner = Aligner(WalkController(robot), "right", side_walk_kick(), toe, radius)
    hold = toe + radius + SIDE_CLEAR_M
    assert aligner.side_aim((0.3, 0.2, 0.0)) == pytest.approx([0.3 - hold, 0.2, 0.0])
    half = aligner.side_aim((0.3, 1.5 * SIDE_HOLD_Y_M, 0.0))
    assert half == pytest.approx([0.3 - 0.5 * hold, 1.5 * SIDE_HOLD_Y_M, 0.0])
    assert aligner.side_aim((0.3, SIDE_HOLD_Y_M, 0.0)) == pytest.approx([0.3, SIDE_HOLD_Y_M, 0.0])
    assert aligner.side_aim((0.3, -0.2, 0.0)) == pytest.approx([0.3, -0.2, 0.0])


def test_a_ball_inside_the_robot_at_the_start_is_refused_by_name() -> None:
    """A play whose ball would start inside the robot standing at the walk's stance is refused
    before any physics (MuJoCo would throw the ball out at the first step), naming the option,
    its value, the body and the depth."""
    robot = load_robot("darwin_op")
    kick = load_kick(SIDE_RIGHT)
    with pytest.raises(OptionError) as inside:
        play(kick, robot, ball_xy=(0.0, -0.091))
    assert inside.value.field == "ball_xy"
    text = str(inside.value)
    assert "ball_xy (0, -0.091) m" in text and "inside the robot's r_foot" in text
    assert "4.6 mm" in text
    with pytest.raises(OptionError) as between:
        play(kick, robot, approach=0.0)
    assert between.value.field == "approach" and "approach 0 m at bearing 0 deg" in str(
        between.value
    )
    assert start_overlap(robot, (0.0, -0.105)) is None  # a few mm beside the foot: played


def test_the_grid_reports_the_side_kicks_balls_inside_the_kick_foot() -> None:
    """darwin_op's side kick: its nominal ball lies 3 cm beside the kick foot's sole, so the
    grid's 9 placements 5 cm toward the foot would start inside the foot's collision box (4.6 mm,
    whatever dx); they are reported, not played. A front kick's grid has none."""
    from designer.sim.align_grid import placements, start_overlaps

    robot = load_robot("darwin_op")
    side = start_overlaps(load_kick(SIDE_RIGHT), robot)
    inside = [p for p, o in zip(placements(), side, strict=True) if o is not None]
    assert {(p.dy, o.body) for p, o in zip(placements(), side, strict=True) if o} == {
        (0.05, "r_foot")
    }
    assert len(inside) == 9
    assert all(o is None for o in start_overlaps(load_kick(WALK_RIGHT), robot))


# the side kick's share of the ±5 cm, ±20° grid (the report has all 27 placements); toward the
# kick foot only +2 cm: at +5 cm the ball starts 22 mm inside ROBOTIS' right sole (12 mm inside
# the old, narrower box) and MuJoCo throws it out 0.3-1 m before the first step
SIDE_PLACEMENTS = [(0.05, -0.05, 20.0), (-0.05, 0.02, -20.0), (0.0, 0.02, 20.0)]


@pytest.mark.parametrize(("dx", "dy", "dth"), SIDE_PLACEMENTS)
def test_balls_around_the_side_kick_point_are_kicked_sideways(
    dx: float, dy: float, dth: float
) -> None:
    robot = load_robot("darwin_op")
    kick = load_kick(SIDE_RIGHT)
    x, y = _nominal_ball("darwin_op", SIDE_RIGHT, "right")
    start = np.array([x + dx, y + dy])
    for side in ("left", "right"):  # the ball starts clear of both soles
        assert _clearance(start, _sole_outline(robot, side)) > robot.ball.diameter_m / 2
    r = play(kick, robot, ball_xy=(x + dx, y + dy), direction_deg=-90.0 + dth)
    assert not r.fell and r.kicked
    assert r.distance_m is not None and r.distance_m > 0.1
    assert r.direction_deg is not None and abs(r.direction_deg) < 15.0


def test_the_shipped_front_walk_kick_meets_the_papers_times() -> None:
    robot = load_robot("darwin_op")
    r = play(load_kick(WALK_RIGHT), robot, approach=0.5, bearing_deg=20.0)
    assert not r.fell and r.kicked
    assert r.start_time_s is not None and r.start_time_s <= 1.0
    assert r.total_time_s is not None and r.total_time_s <= 1.3
    assert r.distance_m is not None and r.distance_m > 0.2


# randomised plays that fell before the walk-kick's fixes (issue: 5 falls in 20 at seed 0):
# (seed, trial): 0/7 on the way (a diagonal approach at the forward and sideways limits at once),
# 11/3 after the kick (the kick step's ZMP 3 mm inside the sole's outer edge)
FELL_BEFORE = [(0, 7), (11, 3)]


@pytest.mark.parametrize(("seed", "index"), FELL_BEFORE)
def test_randomised_plays_that_fell_before_now_stand(seed: int, index: int) -> None:
    from designer.sim.play import trial_setup

    robot = load_robot("darwin_op")
    bearing, pert = trial_setup(robot, seed, index)
    r = play(load_kick(WALK_RIGHT), robot, 0.5, bearing, perturbation=pert)
    assert not r.fell and r.kicked
    assert r.direction_deg is not None and abs(r.direction_deg) < 15.0


def test_play_cli_json_and_refusals(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", str(WALK_RIGHT), "--approach", "0.2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("distance_m", "direction_deg", "start_time_s", "total_time_s", "fell"):
        assert key in doc
    assert main(["play", str(WALK_RIGHT), "--approach", "9"]) == 2
    assert "--approach 9" in capsys.readouterr().err
    assert main(["play", str(WALK_RIGHT), "--trials", "3"]) == 2
    assert "--randomize" in capsys.readouterr().err


def test_a_walk_kick_without_its_steps_is_refused_by_name() -> None:
    kick = load_kick(WALK_RIGHT).model_copy(update={"walk": None})
    with pytest.raises(PlayError, match="type 'walk_kick' without its step sequence"):
        play(kick, load_robot("darwin_op"))


STATIONARY_RIGHT = KICKS / "darwin_op" / "front_right.json"
PREVIEW_RIGHT = KICKS / "darwin_op" / "preview_front_right.json"


def test_a_stationary_file_stops_kicks_and_walks_on() -> None:
    robot = load_robot("darwin_op")
    walk_kick = play(load_kick(WALK_RIGHT), robot, approach=0.5)
    r = play(load_kick(STATIONARY_RIGHT), robot, approach=0.5)
    assert r.type == "stationary" and not r.fell and r.kicked
    # kicked forward, farther than the walk-kick
    assert r.distance_m is not None and r.distance_m > 1.0
    assert r.direction_deg is not None and abs(r.direction_deg) < 25.0
    assert walk_kick.distance_m is not None and r.distance_m > walk_kick.distance_m
    # the stop, the move to the kick's stance, the kick and the way back take their time
    assert r.start_time_s is not None and r.total_time_s is not None
    assert walk_kick.total_time_s is not None
    assert r.total_time_s > 3.0 * walk_kick.total_time_s
    assert r.start_time_s > 2.0 and r.total_time_s > r.start_time_s
    # the wait (the stop, the stand, the move to the kick's stance) ends where the file's first
    # element starts: after it, the file's elements and the move back to the walk's stance
    tick = 1.0 / robot.control_rate
    assert r.wait_time_s is not None and r.wait_time_s > STAND_S + TRANSITION_S
    kick = load_kick(STATIONARY_RIGHT)
    own = kick.duration + TRANSITION_S
    assert r.total_time_s - r.wait_time_s == pytest.approx(own, abs=2 * tick)
    # a walk-kick waits for the walk's step under way to end, then plays its own steps: the
    # support step, the kick step and the walk step that closes it
    assert walk_kick.wait_time_s is not None and 0.0 < walk_kick.wait_time_s <= 0.3
    spec = load_kick(WALK_RIGHT).walk
    assert spec is not None
    steps = spec.support_step.period + spec.kick_step.period + robot.spec.walk.t_step_s
    assert walk_kick.total_time_s - walk_kick.wait_time_s == pytest.approx(steps, abs=2 * tick)


def test_the_preview_target_is_where_walk_preview_kick_puts_the_ball() -> None:
    """play aligns the support foot to the ball's place ``walk --preview-kick`` uses (one
    function), aimed PREVIEW_AIM_M beyond it: 1 cm inside the toe line of the kick foot at its
    stance beside the support foot, kicked straight ahead, not the swing's end pose (aimed past
    the ball, turned)."""
    from designer.controllers.approach import PREVIEW_AIM_M, PreviewApproach
    from designer.preview.kick_plan import BALL_CONTACT_BEFORE_M, ball_ahead, ball_in_support

    robot = load_robot("darwin_op")
    kick = load_kick(PREVIEW_RIGHT)
    radius = scene_for(robot).ball_radius
    a = PreviewApproach(robot, kick, radius)
    meets = ball_in_support(kick, robot, radius)
    assert a.ball_from_support == pytest.approx((meets[0] + PREVIEW_AIM_M, *meets[1:]))
    left, right = robot.stance_pose("left_foot"), robot.stance_pose("right_foot")
    toe = float(robot.foot_polygon("right")[:, 0].max())
    x, y, yaw = a.ball_from_support
    assert x - PREVIEW_AIM_M == pytest.approx(
        right.x - left.x + ball_ahead(robot) + toe + radius - BALL_CONTACT_BEFORE_M
    )
    assert y == pytest.approx(right.y - left.y) and yaw == pytest.approx(0.0)
    assert a.default_direction == pytest.approx(0.0)
    support = a.support_target((0.5, 0.1), 0.0)
    assert support == pytest.approx((0.5 - x, 0.1 - y, 0.0))


STATIONARY_PLAY_M = 1.85  # front_right's mean over compare --trials 20 (README, Table I)


def test_a_preview_file_kicks_inside_the_walk() -> None:
    """From 0.5 m at -20°, at least 0.7 of the stationary kick's distance in ``compare`` (issue
    11's bar; measured 1.45 m, 0.78 of it; 0.81 m before the follow-through), within the
    paper's times. At the authors' walk (issue 22) 0.09 m, the kick's support foot landing
    short of the trigger's target; landed there (``LandingCorrection.land_at``) 1.44 m."""
    robot = load_robot("darwin_op")
    r = play(load_kick(PREVIEW_RIGHT), robot, approach=0.5, bearing_deg=-20.0)
    assert r.type == "preview" and not r.fell and r.kicked
    assert r.distance_m is not None and r.distance_m >= 0.7 * STATIONARY_PLAY_M, r.distance_m
    assert r.direction_deg is not None and abs(r.direction_deg) < 20.0
    assert r.start_time_s is not None and r.start_time_s <= 1.0
    assert r.total_time_s is not None and r.total_time_s <= 1.3
    # the walk's step under way ends before the preview controller takes over; then the kick
    # file's own length until the walk takes the COM back
    assert r.wait_time_s is not None and 0.0 < r.wait_time_s <= 0.3
    own = r.total_time_s - r.wait_time_s
    assert own == pytest.approx(load_kick(PREVIEW_RIGHT).duration, abs=2.0 / robot.control_rate)


PREVIEW_LEFT = KICKS / "darwin_op" / "preview_front_left.json"


@pytest.mark.parametrize("timestep", [None, 0.0005])
def test_the_left_preview_kick_walks_on_after_its_strong_strike(timestep: float | None) -> None:
    """Issue 22: from 0.5 m the left preview kick fell 0.8 s into the walk after the ball (the
    torso 10-15 deg behind the kick's plan after the strike, the kick foot landing toe up);
    with the posture feedback (designer/preview/posture.py) it walks on, at both steps."""
    r = play(load_kick(PREVIEW_LEFT), load_robot("darwin_op"), approach=0.5, timestep=timestep)
    assert r.kicked and not r.fell, r.fall_time_s
    assert r.distance_m is not None and r.distance_m > 1.0


def test_trials_are_shaped_like_simulate_trials() -> None:
    from designer.sim.play import play_trials, summarize

    kick = load_kick(WALK_RIGHT)
    runs = play_trials(kick, load_robot("darwin_op"), 2, approach=0.3, seed=1, jobs=1)
    doc = summarize(runs)
    assert doc["trials"] == 2 and isinstance(doc["falls"], int)
    for key in ("distance_m", "start_time_s", "total_time_s", "wait_time_s"):
        figure = doc[key]
        assert isinstance(figure, dict) and {"mean", "std"} <= set(figure)
    bearings = [r.bearing_deg for r in runs]
    assert all(abs(b) <= 30.0 for b in bearings) and bearings[0] != bearings[1]


def test_work_is_bounded() -> None:
    from designer.errors import WorkLimitError
    from designer.sim.play import play_trials

    with pytest.raises(WorkLimitError, match="limit is 400 s") as info:
        play_trials(load_kick(WALK_RIGHT), load_robot("darwin_op"), 500)
    assert info.value.field == "trials"


def test_play_timestep_is_checked(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", str(WALK_RIGHT), "--timestep", "0.5"]) == 1
    err = capsys.readouterr().err
    assert "timestep 0.5 s" in err and "control period" in err


def test_the_alignment_grid_is_the_issues_27_placements(capsys: pytest.CaptureFixture[str]) -> None:
    """``python -m designer.sim.align_grid``: ±5 cm in x and y, ±20° about the kick point; a
    file that is no walk-kick is refused by name."""
    from designer.sim.align_grid import main as grid_main
    from designer.sim.align_grid import nominal_ball, placements

    grid = placements()
    assert len(grid) == 27 and len(set(grid)) == 27
    assert {p.dx for p in grid} == {p.dy for p in grid} == {-0.05, 0.0, 0.05}
    assert {p.dth for p in grid} == {-20.0, 0.0, 20.0}
    robot = load_robot("darwin_op")
    assert nominal_ball(load_kick(WALK_RIGHT), robot) == pytest.approx(
        _nominal_ball("darwin_op", WALK_RIGHT, "right")
    )
    assert grid_main([str(STATIONARY_RIGHT)]) == 2
    assert "not a walk-kick file" in capsys.readouterr().err
