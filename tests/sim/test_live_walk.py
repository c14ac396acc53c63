"""designer.sim.live_walk: the walk stepped live (commands move the torso, every kick type of the
library moves the ball with play's controllers, bad commands are refused by name)."""

from __future__ import annotations

import math

import pytest

from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.live_walk import LiveKickError, LiveWalk, has_walk
from designer.walk.walk_errors import WalkCommandError

from ..conftest import KICKS

STOP_MEETS_THE_BALL = (
    "issue 22: approached slowly from 0.2 m (the walk at 0.05 m/s), darwin_op's walk stop, "
    "aimed 5 mm short of the ball (predicted 12 mm), meets it with the swinging kick foot and "
    "pushes it 0.25 m; the swing reaches 1-2 cm beyond its landing (the landing correction's "
    "offset, the knee's lag) and lands 2-3 cm short (designer/walk/README.md)"
)
PREVIEW_REDESIGN = (
    "issue 22: darwin_op's preview kicks do not play at the authors' walk yet (from 0.3 m ahead "
    "in the live walk preview_front_right rolls the ball 0.13 m, struck 0.39 s after the trigger; "
    "play from 0.5 m ahead 1.92 m; "
    "designer/walk/README.md)"
)


@pytest.fixture(scope="module")
def live() -> LiveWalk:
    return LiveWalk(load_robot("darwin_op"))


def test_forward_command_moves_the_torso_forward(live: LiveWalk) -> None:
    live.reset()
    x0, y0, _ = live.state().torso
    live.set_command(0.15, 0.0, 0.0)
    for _ in range(12):
        live.step(0.25)
    s = live.state()
    assert not s.fell
    assert s.t == pytest.approx(3.0, abs=0.02)
    assert s.torso[0] - x0 > 0.15  # walked forward
    assert abs(s.torso[1] - y0) < 0.05
    assert s.walking and s.support.shape[1] == 2
    assert s.qpos.flags.writeable is False


def test_turn_command_turns(live: LiveWalk) -> None:
    live.reset()
    hi = live.limits[1][2]
    live.set_command(0.0, 0.0, float(hi))
    for _ in range(12):
        live.step(0.25)
    assert math.degrees(live.state().torso[2]) > 10.0


def test_place_ball_puts_it_on_the_ground(live: LiveWalk) -> None:
    live.reset()
    ball = live.place_ball((1.0, -0.5))
    assert ball[0] == pytest.approx(1.0) and ball[1] == pytest.approx(-0.5)
    assert ball[2] == pytest.approx(live.scene.ball_radius)


def test_command_beyond_the_limits_is_refused_by_name(live: LiveWalk) -> None:
    with pytest.raises(WalkCommandError, match=r"vx 5 m/s: must lie within .*darwin_op"):
        live.set_command(5.0, 0.0, 0.0)
    with pytest.raises(WalkCommandError, match="vyaw nan"):
        live.set_command(0.0, 0.0, float("nan"))


def test_only_walking_platforms_go_live() -> None:
    assert has_walk(load_robot("op3"))
    assert not has_walk(load_robot("nao"))
    with pytest.raises(
        WalkCommandError, match=r"nao does not walk: its \[walk\] has no velocity limits"
    ):
        LiveWalk(load_robot("nao"))


def run_kick(live: LiveWalk, seconds: float = 40.0) -> None:
    for _ in range(round(seconds / 0.25)):
        live.step(0.25)
        if live.kick_outcome is not None and live.kick_outcome.done:
            return


@pytest.mark.parametrize(
    ("name", "ball"), [("walk_front_right", (0.5, 0.1)), ("walk_front_left", (0.0, 0.6))]
)
def test_a_library_walk_kick_walks_to_the_ball_aligns_and_kicks_it_on(
    live: LiveWalk, name: str, ball: tuple[float, float]
) -> None:
    live.reset()
    kick = load_kick(KICKS / "darwin_op" / f"{name}.json")
    live.place_ball(ball)
    live.kick(kick)
    live.step(0.25)
    s = live.state()
    assert s.aligning == name and s.kicking and s.align_error is not None
    run_kick(live)
    k = live.kick_outcome
    assert k is not None and k.done and not k.failed and not k.timed_out and not live.fell
    assert k.kick == name and k.foot == kick.kick_foot
    # kicked from where the user put it (not moved to the foot), on along the robot→ball line
    assert k.start[:2] == pytest.approx(ball, abs=0.005)
    assert k.distance_m > 0.2 and abs(k.direction_deg) < 15.0
    bearing = math.degrees(math.atan2(ball[1], ball[0]))
    travel = math.degrees(math.atan2(k.end[1] - k.start[1], k.end[0] - k.start[0]))
    assert abs(travel - bearing) < 20.0
    # the robot aligned first (it had to walk there) and met the ball within play's bar
    assert k.align_time_s is not None and k.align_time_s > 1.0
    assert k.start_time_s is not None and k.start_time_s < 1.0
    assert not live.state().kicking and live.state().aligning == ""


def test_a_library_side_walk_kick_kicks_across_the_line_to_the_ball(live: LiveWalk) -> None:
    """A side walk-kick file from the library: the ball leaves to the kick foot's side of the
    robot→ball line (the robot walks up facing the ball), not along it."""
    live.reset()
    kick = load_kick(KICKS / "darwin_op" / "walk_side_right.json")
    ball = (0.5, 0.0)
    live.place_ball(ball)
    live.kick(kick)
    run_kick(live)
    k = live.kick_outcome
    assert k is not None and k.done and not k.failed and not k.timed_out and not live.fell
    assert k.distance_m > 0.1 and abs(k.direction_deg) < 15.0
    travel = math.degrees(math.atan2(k.end[1] - k.start[1], k.end[0] - k.start[0]))
    assert abs(travel - (-90.0)) < 20.0  # to the right of the robot→ball line (0°)


def test_a_live_kick_refuses_what_it_cannot_play(live: LiveWalk) -> None:
    live.reset()
    bare = load_kick(KICKS / "darwin_op" / "walk_front_right.json").model_copy(
        update={"walk": None}
    )
    with pytest.raises(LiveKickError, match="without its step sequence"):
        live.kick(bare)
    with pytest.raises(LiveKickError, match="op3 kick"):
        live.kick(load_kick(KICKS / "op3" / "walk_front_right.json"))
    live.place_ball((5.0, 0.0))
    with pytest.raises(LiveKickError, match=r"the ball lies 5\.0 m .* within 3 m"):
        live.kick(load_kick(KICKS / "darwin_op" / "walk_front_right.json"))


@pytest.mark.xfail(strict=True, reason=STOP_MEETS_THE_BALL)
def test_a_stationary_kick_stops_the_walk_kicks_and_walks_on(live: LiveWalk) -> None:
    """A stationary file from the Live tab: play's StationaryApproach on the live walk (the walk
    stops, settles, the stationary kick, the walk starts again at the command)."""
    live.reset()
    live.set_command(0.05, 0.0, 0.0)
    kick = load_kick(KICKS / "darwin_op" / "front_right.json")
    live.place_ball((0.2, -0.03))
    live.kick(kick)
    live.step(0.25)
    assert live.state().aligning == "front_right" and live.state().phase == "aligning"
    with pytest.raises(LiveKickError, match="front_left refused: front_right is under way"):
        live.kick(load_kick(KICKS / "darwin_op" / "front_left.json"))
    stood = False
    for _ in range(160):
        live.step(0.25)
        r = live.request
        if r is not None and r.walking_t is None and r.aligned and not live.walk.active:
            stood = True  # the walk stopped for the kick
        if live.kick_outcome is not None and live.kick_outcome.done:
            break
    k = live.kick_outcome
    assert stood and k is not None and k.done and not k.failed and not live.fell
    assert k.kick == "front_right" and k.type == "stationary"
    assert k.distance_m > 1.0 and abs(k.direction_deg) < 15.0
    assert k.start[:2] == pytest.approx((0.2, -0.03), abs=0.005)
    # play's times: the stop, settle, the move to the kick's stance and the swing come first
    assert k.start_time_s is not None and k.start_time_s > 2.0
    assert k.total_time_s is not None and k.total_time_s > k.start_time_s
    # then the walk went on at the command
    assert live.walk.active and live.state().phase == ""
    x0 = live.state().torso[0]
    for _ in range(8):
        live.step(0.25)
    assert live.state().torso[0] - x0 > 0.02 and not live.fell


@pytest.mark.xfail(strict=True, reason=PREVIEW_REDESIGN)
def test_a_preview_kick_kicks_inside_the_walk(live: LiveWalk) -> None:
    """A preview file from the Live tab: play's PreviewApproach on the live walk's hybrid
    controller (walk, preview kick, walk, without stopping)."""
    live.reset()
    kick = load_kick(KICKS / "darwin_op" / "preview_front_right.json")
    live.place_ball((0.3, 0.0))
    live.kick(kick)
    walked = True
    for _ in range(120):
        live.step(0.25)
        r = live.request
        if r is not None and r.aligned and r.walking_t is None:
            walked = walked and live.hybrid.active
        if live.kick_outcome is not None and live.kick_outcome.done:
            break
    k = live.kick_outcome
    assert k is not None and k.done and not k.failed and not live.fell
    assert k.kick == "preview_front_right" and k.type == "preview"
    assert walked and len(live.hybrid.plans) == 1  # the hybrid controller's preview kick
    assert k.distance_m > 0.4 and abs(k.direction_deg) < 15.0
    assert k.start_time_s is not None and k.start_time_s <= 1.0
    assert k.total_time_s is not None and k.total_time_s <= 1.5


def test_a_new_command_cancels_an_alignment_and_it_is_reported(live: LiveWalk) -> None:
    live.reset()
    live.place_ball((0.8, -0.3))
    live.kick(load_kick(KICKS / "darwin_op" / "walk_front_right.json"))
    live.step(0.25)
    live.set_command(0.0, 0.0, 0.0)  # the command it had (Start, Pause, Start): the kick goes on
    assert live.state().aligning == "walk_front_right"
    live.set_command(0.0, 0.0, 0.5)
    k = live.kick_outcome
    assert k is not None and k.done and k.failed == "cancelled by a new command"
    assert k.distance_m == 0.0 and not live.state().aligning
