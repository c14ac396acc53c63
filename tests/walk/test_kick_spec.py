"""Walk-kick files (format kick-designer.kick/2): the step sequence, its validation, and the
controller playing the file's numbers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from designer.errors import KickFileError
from designer.kick.io import (
    FORMAT,
    FORMAT_V2,
    FORMAT_V3,
    FORMAT_V4,
    dump_kick,
    kick_schema,
    load_kick,
    parse_kick,
)
from designer.kick.mirror import mirror_kick
from designer.robot.platform import load_robot
from designer.robot.servo_line import joint_speed_limits
from designer.validate.report import validate_kick
from designer.walk.kick_motion import walk_kick_motion
from designer.walk.kick_spec import front_walk_kick, spec_of
from designer.walk.kick_steps import FrontWalkKick, front_kick_steps
from designer.walk.planner import StepPlanner
from designer.walk.se2 import pose_relative

from ..conftest import KICKS

WALK_KICKS = sorted(KICKS.glob("*/walk_*.json"))
SIDE_KICKS = sorted(KICKS.glob("*/walk_side_*.json"))


def _doc(name: str = "darwin_op/walk_front_right.json") -> dict[str, Any]:
    doc: dict[str, Any] = json.loads((KICKS / name).read_text())
    return doc


def _problems(doc: dict[str, Any]) -> list[tuple[str, str]]:
    with pytest.raises(KickFileError) as info:
        parse_kick(json.dumps(doc))
    return [(p.path, p.message) for p in info.value.problems]


def test_shipped_walk_kicks_load_and_round_trip() -> None:
    names = {f"{p.parent.name}/{p.name}" for p in WALK_KICKS}
    assert {"darwin_op/walk_front_right.json", "darwin_op/walk_front_left.json"} <= names
    assert {"op3/walk_front_right.json", "op3/walk_front_left.json"} <= names
    for robot in ("darwin_op", "op3"):
        assert {f"{robot}/walk_side_right.json", f"{robot}/walk_side_left.json"} <= names
    for path in WALK_KICKS:
        kick = load_kick(path)
        assert kick.format == FORMAT_V2 and kick.type == "walk_kick" and kick.is_walk_kick
        assert kick.elements == []
        assert dump_kick(kick) == path.read_text()


def test_version_1_files_load_unchanged() -> None:
    for path in sorted(KICKS.glob("*/*.json")):
        if path.name.startswith("walk_"):
            continue
        kick = load_kick(path)
        assert kick.format == FORMAT and kick.walk is None
        assert dump_kick(kick) == path.read_text()


def test_the_file_numbers_are_the_controllers() -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    assert kick.walk is not None
    spec = front_walk_kick(kick.walk)
    assert spec.support_period == kick.walk.support_step.period
    assert spec.kick_height == kick.walk.kick_step.swing.height
    assert spec.strike_ahead == kick.walk.kick_step.swing.strike_ahead
    assert spec_of(spec) == kick.walk
    assert spec_of(FrontWalkKick()).kick_step.period == FrontWalkKick().kick_period
    # the steps the controller plays carry the file's periods and strike point
    robot = load_robot("darwin_op")
    planner = StepPlanner(robot.spec.walk)
    left, right = planner.stance()
    torso = planner.torso_point(left, right)
    s1, s2, _ = front_kick_steps(planner, "right", left, right, torso, spec)
    assert (s1.period, s2.period) == (0.30, 0.40)
    assert s2.via is not None
    ahead = pose_relative(s2.via, s2.foot_end("left"))[0]
    assert ahead == pytest.approx(kick.walk.kick_step.swing.strike_ahead)


def test_walk_needs_format_2_and_type_walk_kick() -> None:
    doc = _doc()
    doc["format"] = FORMAT
    assert any(p == "walk" and "kick-designer.kick/2" in m for p, m in _problems(doc))
    doc = _doc()
    doc["type"] = "stationary"
    assert any(p == "walk" and "walk_kick" in m for p, m in _problems(doc))


@pytest.mark.parametrize(
    ("where", "value", "path", "fragment"),
    [
        (("kick_step", "period"), -0.4, "walk.kick_step.period", "-0.4 s breaks the rule"),
        (("kick_step", "swing", "height"), 0.5, "walk.kick_step.swing.height", "0.5 m"),
        (("support_step", "ahead"), "far", "walk.support_step.ahead", "valid number"),
        (("kick_step", "swing", "strike_phase"), 1.5, "walk.kick_step.swing.strike_phase", "< 1"),
    ],
)
def test_bad_walk_values_are_named(
    where: tuple[str, ...], value: object, path: str, fragment: str
) -> None:
    doc = _doc()
    node = doc["walk"]
    for key in where[:-1]:
        node = node[key]
    node[where[-1]] = value
    problems = _problems(doc)
    assert any(p == path and fragment in m for p, m in problems), problems


def test_schema_describes_the_walk_kick_with_units() -> None:
    schema = kick_schema()
    assert schema["properties"]["format"]["enum"] == [FORMAT, FORMAT_V2, FORMAT_V3, FORMAT_V4]
    defs = schema["$defs"]
    assert "seconds" in defs["KickStep"]["properties"]["period"]["description"]
    assert "metres" in defs["Swing"]["properties"]["height"]["description"]
    assert "degrees" in defs["Alignment"]["properties"]["yaw"]["description"]


@pytest.mark.parametrize("path", WALK_KICKS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_shipped_walk_kicks_validate(path: Any) -> None:
    kick = load_kick(path)
    report = validate_kick(kick, load_robot(kick.robot))
    assert report.ok, report.errors


def test_walk_kick_speed_warnings_judge_the_dc_servo_as_element_tables_are() -> None:
    """A walk-kick's speed warnings name the same no-load speed as an element table's
    (:func:`designer.robot.servo_line.joint_speed_limits`, the DC motor at the supply voltage: 5.24
    rad/s for darwin_op's MX-28), not the datasheet's 5.76 rad/s."""
    robot = load_robot("darwin_op")
    limit = float(joint_speed_limits(robot)[robot.joint_names.index("r_knee")])
    assert limit == pytest.approx(5.24, abs=0.01)
    report = validate_kick(load_kick(KICKS / "darwin_op" / "walk_front_right.json"), robot)
    speed = [w for w in report.warnings if "no-load speed" in w.message]
    assert speed and all(f"no-load speed of {limit:.2f} rad/s" in w.message for w in speed)
    # each names the step it happens in, and that step's field: the kick leg's in the kick
    # step, the standing leg's as it closes up (they all named walk.kick_step.period)
    by_path = {w.path for w in speed}
    assert by_path == {"walk.kick_step.period", "walk.close_step.ahead"}, speed
    for w in speed:
        step = "(the kick step)" if w.path == "walk.kick_step.period" else "(the close-up step)"
        assert step in w.message, w.message


def test_validate_checks_reach_and_stance_limits_along_the_sequence() -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    robot = load_robot("darwin_op")
    assert kick.walk is not None
    far = kick.walk.model_copy(
        update={
            "kick_step": kick.walk.kick_step.model_copy(
                update={
                    "swing": kick.walk.kick_step.swing.model_copy(update={"strike_ahead": 0.14})
                }
            )
        }
    )
    report = validate_kick(kick.model_copy(update={"walk": far}), robot)
    paths = {p.path for p in report.errors}
    assert "walk.kick_step.swing.strike_ahead" in paths, report.errors
    high = kick.walk.model_copy(
        update={
            "kick_step": kick.walk.kick_step.model_copy(
                update={"swing": kick.walk.kick_step.swing.model_copy(update={"height": 0.10})}
            )
        }
    )
    report = validate_kick(kick.model_copy(update={"walk": high}), robot)
    assert any("hip_pitch" in p.message and "limit" in p.message for p in report.errors)


def test_the_motion_from_standing_plays_the_whole_sequence() -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    robot = load_robot("darwin_op")
    motion = walk_kick_motion(kick, robot)
    kinds = [s.kind for s in motion.steps]
    i = kinds.index("kick_support")
    assert kinds[i : i + 3] == ["kick_support", "kick", "kick_after"]
    assert motion.q.shape == (len(motion.t), len(robot.joint_names))
    assert motion.reachable.all()


@pytest.mark.parametrize("path", SIDE_KICKS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_side_walk_kick_files_are_the_controllers_side_kick(path: Any) -> None:
    """A side walk-kick file (kind 'side'): its numbers become the controller's side kick,
    and back; left and right files are mirror images."""
    kick = load_kick(path)
    assert kick.walk is not None and kick.walk.kind == "side"
    spec = front_walk_kick(kick.walk)
    assert spec.kind == "side"
    assert spec.strike_out == kick.walk.kick_step.swing.strike_out > 0.0
    assert spec.land_out == kick.walk.kick_step.swing.land_out
    assert spec.support_out == kick.walk.support_step.out
    assert spec_of(spec) == kick.walk
    assert kick.kick_foot in path.stem
    other = path.with_name(path.name.replace(kick.kick_foot, "@")).name.replace(
        "@", "left" if kick.kick_foot == "right" else "right"
    )
    assert mirror_kick(kick).walk == load_kick(path.with_name(other)).walk


def test_a_front_file_without_the_side_fields_still_loads() -> None:
    """Format 2 files written before the side kick (no 'out' offsets) load as front kicks."""
    doc = _doc()
    del doc["walk"]["support_step"]["out"]
    del doc["walk"]["kick_step"]["swing"]["strike_out"]
    del doc["walk"]["kick_step"]["swing"]["land_out"]
    del doc["walk"]["kind"]
    kick = parse_kick(json.dumps(doc))
    assert kick.walk is not None and kick.walk.kind == "front"
    assert kick.walk.kick_step.swing.strike_out == 0.0


@pytest.mark.parametrize(
    ("where", "value", "path", "fragment"),
    [
        (("kind",), "back", "walk.kind", "'front' or 'side'"),
        (("kick_step", "swing", "strike_out"), 0.5, "walk.kick_step.swing.strike_out", "0.5"),
        (("support_step", "out"), "wide", "walk.support_step.out", "valid number"),
    ],
)
def test_bad_side_values_are_named(
    where: tuple[str, ...], value: object, path: str, fragment: str
) -> None:
    doc = _doc("darwin_op/walk_side_right.json")
    node = doc["walk"]
    for key in where[:-1]:
        node = node[key]
    node[where[-1]] = value
    problems = _problems(doc)
    assert any(p == path and fragment in m for p, m in problems), problems


def test_validate_checks_the_feet_separation_along_a_side_kick() -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_side_right.json")
    robot = load_robot("darwin_op")
    assert kick.walk is not None
    swing = kick.walk.kick_step.swing.model_copy(update={"strike_out": 0.14, "land_out": 0.14})
    wide = kick.walk.model_copy(
        update={"kick_step": kick.walk.kick_step.model_copy(update={"swing": swing})}
    )
    report = validate_kick(kick.model_copy(update={"walk": wide}), robot)
    by_path = {p.path: p.message for p in report.errors}
    assert "walk.kick_step.swing.strike_out" in by_path, report.errors
    assert "stance_limit_y_m" in by_path["walk.kick_step.swing.strike_out"]
    assert "walk.kick_step.swing.land_out" in by_path


def test_schema_describes_the_side_kick() -> None:
    defs = kick_schema()["$defs"]
    kind = defs["WalkKickSpec"]["properties"]["kind"]
    assert set(kind["enum"]) == {"front", "side"} and "outer edge" in kind["description"]
    assert "metres" in defs["Swing"]["properties"]["strike_out"]["description"]


def test_export_refuses_a_side_walk_kick_naming_play(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from designer.cli import main

    path = KICKS / "darwin_op" / "walk_side_right.json"
    out = tmp_path / "side.csv"
    assert main(["export", str(path), "--format", "csv", "-o", str(out)]) == 1
    assert "kick-designer play" in capsys.readouterr().err and not out.exists()
