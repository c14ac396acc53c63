"""The authors' kick tables imported (designer.tools.upenn_import): the fixtures' kick.def and
walk.walkKickDef entries become kick files whose numbers are the authors' figures of
../shared/upenn/authors_2012.toml, element type by element type; the real files when
KICK_DESIGNER_UPENN names the authors' folder."""

from __future__ import annotations

import math
import os
import shutil
import tomllib
from pathlib import Path
from typing import Any

import mujoco
import pytest

pytest.importorskip("lupa")

from designer.kick.io import Kick, dump_kick, parse_kick
from designer.robot.platform import Robot, load_robot
from designer.tools.upenn_import import UpennImportError, import_tables, kick_name
from designer.tools.upenn_lua import evaluate_lua, read_lua
from designer.validate.report import validate_kick

from ..conftest import ROOT

FIXTURES = Path(__file__).parent / "upenn"
AUTHORS = ROOT.parent / "shared" / "upenn" / "authors_2012.toml"
STATIONARY = ("kickForwardLeft", "kickForwardRight", "kickSideLeft", "kickSideRight")
WALK_KICKS = ("FrontLeft", "FrontRight", "SideLeft", "SideRight")


@pytest.fixture(scope="module")
def authors() -> dict[str, Any]:
    if not AUTHORS.is_file():
        pytest.skip(f"{AUTHORS}: the authors' figures are not on this machine")
    return tomllib.loads(AUTHORS.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def darwin() -> Robot:
    return load_robot("darwin_op")


def _imported(kick_file: Path, walk_file: Path, robot: Robot) -> dict[str, Kick]:
    walk = read_lua(walk_file)
    stationary, _ = import_tables(read_lua(kick_file), walk, robot, STATIONARY)
    walking, _ = import_tables(walk, None, robot, WALK_KICKS)
    return {k.name: k for k in stationary + walking}


@pytest.fixture(scope="module")
def imported(darwin: Robot) -> dict[str, Kick]:
    return _imported(FIXTURES / "Config_Test_Kick.lua", FIXTURES / "Config_Test_Walk.lua", darwin)


def _model_hip_x(robot: Robot) -> float:
    """The left hip's x in the torso frame of ``robot``'s model.xml, m (darwin_op: −0.008)."""
    model = robot.mj_model
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "l_hip_yaw_link")
    assert model.body_parentid[body] == mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    return float(model.body_pos[body][0])


def _check_stationary(
    kick: Kick, table: dict[str, Any], authors: dict[str, Any], robot: Robot
) -> None:
    """Element by element, the kick file's numbers against the authors' row (toml: degrees)."""
    walk = authors["walk"]
    assert kick.kick_foot == ("right" if table["support_leg"] == 0 else "left")
    assert kick.format == "kick-designer.kick/3" and kick.beyond_reach == "straighten"
    previous = {s: robot.stance_pose(f"{s}_foot") for s in ("left", "right")}
    hip_roll = {"left": robot.spec.legs.left[1], "right": robot.spec.legs.right[1]}
    rows = table["elements"]
    for i, (row, e) in enumerate(zip(rows, kick.elements, strict=True)):
        kind, duration, torso = row[0], row[1], row[2]
        assert e.duration == duration
        # the torso: uBody moved -footX along its heading, height, bodyTilt; then moved along
        # its own x axis by the model's hip x (the authors' IK puts the hips at x = 0)
        tilt = math.radians(walk["body_tilt_deg"])
        ahead = -_model_hip_x(robot)
        assert e.torso.x == pytest.approx(torso[0] - walk["foot_x"] + ahead * math.cos(tilt))
        assert e.torso.y == pytest.approx(torso[1], abs=1e-12)
        assert e.torso.pitch == pytest.approx(walk["body_tilt_deg"])
        if kind == 1 and len(row) > 3:
            assert e.torso.z == pytest.approx(row[3] - ahead * math.sin(tilt))
        if kind == 6:
            assert e.torso.z == pytest.approx(walk["body_height"] - ahead * math.sin(tilt))
        assert e.profile == ("step" if kind in (4, 5) else "linear")
        if kind in (2, 3, 4, 5):
            side = "left" if kind in (2, 4) else "right"
            still = "right" if side == "left" else "left"
            before, after = previous[side], e.pose(f"{side}_foot")
            dx, dy, da = row[3]
            yaw = math.radians(before.yaw)  # the offset is taken in the foot's own frame
            assert after.x - before.x == pytest.approx(dx * math.cos(yaw) - dy * math.sin(yaw))
            assert after.y - before.y == pytest.approx(dx * math.sin(yaw) + dy * math.cos(yaw))
            # the toml gives the side kicks' bare radians as degrees to 4 decimals
            assert math.remainder(after.yaw - before.yaw - da, 360.0) == pytest.approx(0, abs=1e-4)
            assert (after.z, after.pitch) == pytest.approx((row[4], row[5]))
            assert e.pose(f"{still}_foot") == previous[still]
            assert e.support == ("left" if table["support_leg"] == 0 else "right")
        previous = {s: e.pose(f"{s}_foot") for s in ("left", "right")}
        # BasicKick's hip-roll compensation: in over the third element, out over the last
        comp = authors["kick"]["hip_roll_compensation_deg"]
        third = rows[2][0]
        on = 2 <= i < len(rows) - 1 and third in (2, 3)
        want = {}
        if on and third == 2:
            want = {hip_roll["right"]: -comp}
        elif on and third == 3:
            want = {hip_roll["left"]: comp}
        assert e.joint_offsets == pytest.approx(want)


def test_the_stationary_kicks_are_the_authors_figures(
    imported: dict[str, Kick], authors: dict[str, Any], darwin: Robot
) -> None:
    for key in STATIONARY:
        kick = imported[kick_name(key, "upenn_")]
        _check_stationary(kick, authors["kick_def"][key], authors, darwin)
        assert dump_kick(parse_kick(dump_kick(kick))) == dump_kick(kick)


def test_the_walk_kicks_are_the_authors_figures(
    imported: dict[str, Kick], authors: dict[str, Any]
) -> None:
    for key in WALK_KICKS:
        kick = imported[kick_name(key, "upenn_walk_")]
        support, kicking, close = authors["walk_kick"][key]["steps"]
        standing = "left" if kicking[2] == 0 else "right"
        out = 1.0 if standing == "left" else -1.0  # +y is outward from the left foot
        spec = kick.walk
        assert spec is not None and kick.format == "kick-designer.kick/3"
        assert kick.beyond_reach == "straighten" and kick.stance_limits == "warning"
        assert kick.kick_foot == ("right" if standing == "left" else "left")
        assert spec.kind == ("front" if kicking[1] == 2 else "side")
        assert spec.support_step.period == support[0]
        assert spec.support_step.ahead == support[6][0]
        assert spec.support_step.out == pytest.approx(out * support[6][1])
        assert spec.kick_step.period == kicking[0]
        assert spec.kick_step.zmp_shift.x == kicking[4][0]
        assert spec.kick_step.zmp_shift.y == pytest.approx(out * kicking[4][1])
        swing = spec.kick_step.swing
        assert swing.height == kicking[3]
        assert (swing.strike_ahead, swing.land_ahead) == (kicking[6][0], kicking[7][0])
        assert swing.strike_out == pytest.approx(-out * kicking[6][1])
        assert swing.land_out == pytest.approx(-out * kicking[7][1])
        assert swing.strike_phase == authors["walk"]["walk_kick_ph"]
        assert spec.close_step.ahead == close[6][0]
        yaws = [s[6][2] for s in (support, kicking)] + [kicking[7][2]]
        if any(yaws):  # what the format cannot hold is said
            assert "foot yaw" in kick.description


def test_a_walk_kick_of_another_structure_is_left_out_or_refused(darwin: Robot) -> None:
    walk = read_lua(FIXTURES / "Config_Test_Walk.lua")
    kicks, skipped = import_tables(walk, None, darwin)
    assert sorted(k.name for k in kicks) == sorted(kick_name(k, "upenn_walk_") for k in WALK_KICKS)
    assert len(skipped) == 1 and "FrontLeft2" in skipped[0] and "4 steps" in skipped[0]
    with pytest.raises(UpennImportError, match=r"walkKickDef\['FrontLeft2'\]: 4 steps"):
        import_tables(walk, None, darwin, ["FrontLeft2"])


def test_bad_tables_are_refused_by_entry_and_rule(darwin: Robot) -> None:
    walk = read_lua(FIXTURES / "Config_Test_Walk.lua")
    cases = {
        "kick = {def = {k = {supportLeg = 2, def = {{1, 0.6, {0, 0, 0}}}}}}": "supportLeg: 2",
        "kick = {def = {k = {supportLeg = 0, def = {{7, 0.6, {0, 0, 0}}}}}}": "element type 7",
        "kick = {def = {k = {supportLeg = 0, def = {{3, 0.6, {0, 0, 0}}}}}}": "type 3 needs 6",
        "kick = {def = {k = {supportLeg = 0, def = {{1, 'x', {0, 0, 0}}}}}}": "'x' is not a finite",
        "kick = {def = {k = {supportLeg = 0, def = {{1, 0.6, {0, 0}}}}}}": "not a table of 3",
        "x = 1": "nothing to import",
        "kick = {def = {k = {supportLeg = 0, def = {{1, 0.5, {0, 0, 0}}, {1, 20, {0, 0, 0}}}}}}": (
            r"kick.def\['k'\].def\[2\]: in a kick file, duration: 20.0 s breaks the rule: must be"
        ),
        "kick = {def = {k = {supportLeg = 0, def = {{3, 0.5, {0, 0, 0}, {0, 0, 0}, 0, 4}}}}}": (
            r"def\[1\]: in a kick file, pitch: 229.18\d+° breaks the rule"
        ),
    }
    for source, rule in cases.items():
        with pytest.raises(UpennImportError, match=rule):
            import_tables(evaluate_lua(source, "t.lua"), walk, darwin)
    with pytest.raises(UpennImportError, match="pass --walk"):
        import_tables(read_lua(FIXTURES / "Config_Test_Kick.lua"), None, darwin)
    with pytest.raises(UpennImportError, match="--kick 'kickBack': not in the file"):
        import_tables(read_lua(FIXTURES / "Config_Test_Kick.lua"), walk, darwin, ["kickBack"])


@pytest.mark.slow
def test_the_stationary_kicks_validate_on_robotis_feet(imported: dict[str, Kick]) -> None:
    """With ROBOTIS' soles (robot.urdf's MP_ANKLE2 boxes, 9.5 mm outboard of the ankles;
    tests/robot/test_darwin_op_urdf.py) the authors' stationary kicks validate, the shortfall of
    the straightened legs a warning (centred on the ankles the soles stood 4 mm apart at the
    stance, and the authors land the kick foot 1 cm inward: the legs collided)."""
    robot = load_robot("darwin_op")
    for key in STATIONARY:
        report = validate_kick(imported[kick_name(key, "upenn_")], robot)
        assert report.ok, [p.message for p in report.errors]
        assert any("straightens toward the target" in p.message for p in report.warnings)


def test_the_authors_real_files(darwin: Robot, authors: dict[str, Any]) -> None:
    """KICK_DESIGNER_UPENN: the authors' checkout (Player/Config/...) or a folder holding
    Config_OP_Kick.lua and Config_OP_Walk.lua."""
    folder = os.environ.get("KICK_DESIGNER_UPENN")
    if not folder:
        pytest.skip("KICK_DESIGNER_UPENN does not name the authors' folder")
    base = Path(folder)
    kick_file, walk_file = base / "Config_OP_Kick.lua", base / "Config_OP_Walk.lua"
    if not kick_file.is_file():
        kick_file = base / "Player/Config/Kick/Config_OP_Kick.lua"
        walk_file = base / "Player/Config/Walk/Config_OP_Walk.lua"
    kicks = _imported(kick_file, walk_file, darwin)
    for key in STATIONARY:
        _check_stationary(
            kicks[kick_name(key, "upenn_")], authors["kick_def"][key], authors, darwin
        )
    test_the_walk_kicks_are_the_authors_figures(kicks, authors)


def _authors_walk(tmp_path: Path, walk: dict[str, Any]) -> Path:
    """A copy of the shipped platforms with darwin_op's [walk] at the authors' body height,
    tZmp, footX and step height (toml ``walk``), as issue 22 item 2 sets them."""
    robots = tmp_path / "robots_walk"
    shutil.copytree(ROOT / "robots", robots)
    platform = robots / "darwin_op" / "platform.toml"
    lines = []
    figures = {
        "t_zmp_s": walk["t_zmp"],
        "body_height_m": walk["body_height"],
        "foot_x_m": walk["foot_x"],
        "step_height_m": walk["step_height"],
    }
    for line in platform.read_text().splitlines():
        key = line.split("=", 1)[0].strip()
        lines.append(f"{key} = {figures.pop(key)}" if key in figures else line)
    assert not figures, figures
    platform.write_text("\n".join(lines) + "\n")
    return robots


def test_the_walk_kicks_validate_at_the_authors_walk(
    imported: dict[str, Kick], authors: dict[str, Any], tmp_path: Path
) -> None:
    """At the authors' walk the imported walk-kicks validate: their legs straighten toward the
    strike (a warning) and their steps lie beyond the stance limits the authors' walk does not
    hold them to (warnings; as errors the 0.12 m strike breaks stance_limit_x_m)."""
    robot = load_robot("darwin_op", _authors_walk(tmp_path, authors["walk"]))
    for key in WALK_KICKS:
        kick = imported[kick_name(key, "upenn_walk_")]
        report = validate_kick(kick, robot)
        assert report.ok, [p.format() for p in report.errors]
        assert any("(stance_limits 'warning')" in p.message for p in report.warnings)
        assert any("the leg straightens toward the target" in p.message for p in report.warnings)
    front = imported[kick_name("FrontRight", "upenn_walk_")]
    strict = validate_kick(front.model_copy(update={"stance_limits": "error"}), robot)
    assert [p.path for p in strict.errors] == ["walk.kick_step.swing.strike_ahead"]


def test_arms_as_basickick_moves_them(darwin: Robot, authors: dict[str, Any]) -> None:
    """``arms``: every element holds the authors' kick arm pose (qLArm, qRArm on darwin_op's
    model: shoulder pitch less 90°), the shoulder pitches swung by footRel / armGain · 50° (at
    most 50°) against the feet: at the forward-right kick's strike the right foot is ahead, the
    left arm forward and the right one back by the full 50°."""
    walk = read_lua(FIXTURES / "Config_Test_Walk.lua")
    config = read_lua(FIXTURES / "Config_Test_Kick.lua")
    (kick,), _ = import_tables(config, walk, darwin, ["kickForwardRight"], arms=True)
    assert kick.format == "kick-designer.kick/4" and "as joint_targets" in kick.description
    left, right = authors["kick"]["q_larm_deg"], authors["kick"]["q_rarm_deg"]
    first = kick.elements[0].joint_targets  # feet side by side: no swing
    assert first["l_sho_pitch"] == pytest.approx(left[0] - 90.0)
    for side, figures in (("l", left), ("r", right)):
        assert first[f"{side}_sho_roll"] == pytest.approx(figures[1])
        assert first[f"{side}_el"] == pytest.approx(figures[2])
    strike = next(e for e in kick.elements if e.profile == "step").joint_targets
    assert strike["l_sho_pitch"] == pytest.approx(left[0] - 90.0 - 50.0)
    assert strike["r_sho_pitch"] == pytest.approx(right[0] - 90.0 + 50.0)
    saved = dump_kick(kick)
    assert dump_kick(parse_kick(saved)) == saved
    plain, _ = import_tables(config, walk, darwin, ["kickForwardRight"])
    assert plain[0].format == "kick-designer.kick/3" and not plain[0].elements[0].joint_targets
    with pytest.raises(UpennImportError, match="darwin_op's model only"):
        import_tables(config, walk, load_robot("op3"), ["kickForwardRight"], arms=True)
