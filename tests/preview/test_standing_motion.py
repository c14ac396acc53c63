"""A preview kick's motion from standing (the hybrid controller, no MuJoCo), its export and its
validation along that motion."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

from designer import load_kick, load_robot, validate_kick
from designer.cli import main
from designer.preview.hybrid import HybridController
from designer.preview.kick_plan import strike_in_support
from designer.preview.standing_motion import kick_part, preview_kick_motion
from designer.tools.export import export_bytes

from ..conftest import KICKS

KICK = KICKS / "darwin_op" / "preview_front_right.json"


@pytest.fixture(scope="module")
def motion():
    kick = load_kick(KICK)
    return kick, preview_kick_motion(kick, load_robot(kick.robot))


def test_the_motion_is_the_hybrid_controllers_targets(motion) -> None:
    """The exported samples are the joint targets the hybrid controller sends, open loop from
    standing: walk, the kick's elements in order, walk, standing at the end."""
    kick, traj = motion
    robot = load_robot(kick.robot)
    h = HybridController(robot, feedback=False)
    h.reset()
    h.preview_kick(kick)
    el = np.asarray(traj.element)
    end = int(np.flatnonzero(el >= 0)[-1]) + 1  # the export stops the walk after the kick
    q = np.array([h.step() for _ in range(end)])
    np.testing.assert_allclose(traj.q[:end], q, atol=1e-12)
    played = el[el >= 0]
    assert list(np.unique(played)) == list(range(len(kick.elements)))
    assert np.all(np.diff(played) >= 0)  # elements in order, each once
    assert el[0] == -1 and el[-1] == -1  # the walk before and after
    assert h.plan is not None
    assert round(len(played) * h.dt, 9) == pytest.approx(kick.duration)
    assert traj.rate == robot.control_rate and traj.reachable.all()
    # during the kick the kick foot moves, the support foot stands
    inside = el >= 0
    assert np.ptp(traj.left_foot[inside], axis=0).max() < 1e-12
    assert np.ptp(traj.right_foot[inside, 0]) > 0.1


def test_export_writes_the_preview_kick_in_every_format(motion, tmp_path: Path) -> None:
    kick, traj = motion
    text = export_bytes(kick, traj, "csv", played_by="preview").decode()
    data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 1:], traj.q, atol=1e-8)
    doc = json.loads(export_bytes(kick, traj, "json", played_by="preview"))
    assert doc["type"] == "preview" and doc["samples"] == len(traj.t)
    assert doc["element"][0] == -1 and max(doc["element"]) == len(kick.elements) - 1
    out = tmp_path / "p.csv"
    assert main(["export", str(KICK), "-o", str(out)]) == 0
    np.testing.assert_allclose(np.loadtxt(out, delimiter=",", skiprows=1)[:, 1:], traj.q, atol=1e-8)
    ticks = tmp_path / "p.json"
    args = ["export", str(KICK), "--units", "robot", "--format", "json", "-o", str(ticks)]
    assert main(args) == 0
    assert json.loads(ticks.read_text())["joint_units"] == "robot"


def test_export_refuses_another_rate_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["export", str(KICK), "--rate", "50", "-o", "-"]) == 2
    err = capsys.readouterr().err
    assert "--rate 50" in err and "100 Hz" in err and "Traceback" not in err


def test_op3_exports_despite_steps_between_its_ticks() -> None:
    """op3 walks 0.30 s steps at an 8 ms control period: the kick starts at the first tick
    after the walk hands over and is played whole."""
    kick = load_kick(KICKS / "op3" / "preview_front_right.json")
    traj = preview_kick_motion(kick, load_robot("op3"))
    el = np.asarray(traj.element)
    assert list(np.unique(el[el >= 0])) == list(range(len(kick.elements)))
    assert traj.reachable.all()


def test_validation_follows_the_played_motion(motion) -> None:
    """A preview kick is checked along what the hybrid controller plays (the walk's posture
    plus the file's change), not its element table: a torso raised beyond the platform stance's
    reach is fine if the walk's lower posture reaches it, and a wind-up beyond a joint limit in
    the played motion is refused."""
    kick, traj = motion
    robot = load_robot(kick.robot)
    assert validate_kick(kick, robot).ok
    part = kick_part(traj)
    assert np.all(np.asarray(part.element) >= 0) and len(part.t) == round(
        kick.duration * robot.control_rate
    )
    data = kick.model_dump()
    # the sole 89 deg toe-down in the wind-up: the ankle would reach -98.6 deg (limit 70; toe-up
    # 89 deg is within the limits at the walk's 0.295 m, the hip yaw taking the wind-up's twist)
    data["elements"][1]["right_foot"]["pitch"] = -89.0
    bad = kick.model_validate(data)
    report = validate_kick(bad, robot)
    assert any("limit" in p.message and p.path.startswith("elements[") for p in report.errors)


def test_the_strike_point_is_the_kick_foots_stance_toe() -> None:
    kick = load_kick(KICK)
    robot = load_robot(kick.robot)
    x, y, yaw = strike_in_support(kick, robot)
    # darwin_op's strike point is the kick foot's stance pose (BALL_AHEAD_BY_ROBOT: its ball 1 cm
    # inside the stance toe line, where its lagging foot peaks); op3's 1 cm ahead of it
    assert x == pytest.approx(0.0) and y == pytest.approx(-0.074) and yaw == 0.0
    left = load_kick(KICKS / "darwin_op" / "preview_front_left.json")
    assert strike_in_support(left, robot)[1] == pytest.approx(0.074)
    op3 = load_kick(KICKS / "op3" / "preview_front_right.json")
    assert strike_in_support(op3, load_robot("op3"))[0] == pytest.approx(0.01)


@pytest.mark.parametrize(
    "path", sorted(KICKS.glob("*/preview_*.json")), ids=lambda p: f"{p.parent.name}/{p.stem}"
)
def test_every_shipped_preview_kick_is_reachable_along_its_motion(path: Path) -> None:
    kick = load_kick(path)
    robot = load_robot(kick.robot)
    part = kick_part(preview_kick_motion(kick, robot))
    assert part.reachable.all()
    assert np.all(part.q >= robot.lower - 1e-9) and np.all(part.q <= robot.upper + 1e-9)


def test_the_played_elements_are_at_the_walks_height() -> None:
    """A darwin_op preview file's element table is solved at the platform's stance height
    (0.269 m); what the hybrid controller plays of it, on the table's clock, puts the torso at
    the walk's height (0.295 m) plus the file's change, reaches, and is what the editor draws
    (server.editor.tab.EditorTab.drawn)."""
    from typing import Any, cast

    from designer.motion.trajectory import generate
    from designer.preview.standing_motion import played_kick
    from server.editor.tab import EditorTab

    kick = load_kick(KICK)
    robot = load_robot(kick.robot)
    table = generate(kick, robot, robot.control_rate)
    assert table.torso[30, 2] == pytest.approx(kick.elements[1].torso.z, abs=1e-6)
    played = played_kick(kick, robot)
    assert all(sol.reachable.all() for sol in played.legs.values())
    assert played.t[0] == 0.0 and played.t[-1] == pytest.approx(kick.duration, abs=0.011)
    assert np.allclose(played.boundaries, table.boundaries, atol=1e-9)
    assert (played.element[0], played.element[-1]) == (0, len(kick.elements) - 1)
    # the torso where the controller puts it: the walk's height plus the file's change
    walk = robot.spec.walk
    rise = kick.elements[1].torso.z - robot.stance_pose("torso").z
    assert played.torso[30, 2] == pytest.approx(walk.body_height_m + rise, abs=1e-6)

    class Host:
        _played = None

        class session:  # noqa: N801
            pass

    host = Host()
    host.session.robot = robot  # type: ignore[attr-defined]
    drawn = EditorTab.drawn(cast(Any, host), kick, table)
    assert drawn is not table and np.array_equal(drawn.q, played.q)
    assert EditorTab.drawn(cast(Any, host), kick, table) is drawn  # once per kick
    stationary = load_kick(KICKS / "darwin_op" / "front_right.json")
    assert EditorTab.drawn(cast(Any, host), stationary, table) is table
