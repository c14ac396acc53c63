"""The editor's session logic without a browser: edits, refusals, undo/redo, save conflicts."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from designer.kick.io import BODIES, dump_kick, parse_kick
from designer.kick.model import POSE_FIELDS, Pose
from designer.motion.trajectory import generate
from designer.validate.report import validate_kick
from server.editor.session import UNDO_LIMIT, EditError, EditorSession, blank_kick
from server.store import ConflictError, KickStore

from ...conftest import KICKS


@pytest.fixture
def store(tmp_path: Path) -> KickStore:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return KickStore(tmp_path / "kicks")


@pytest.fixture
def session(store: KickStore) -> EditorSession:
    return EditorSession.open(store, "darwin_op", "front_right")


def test_field_edit_regenerates_the_same_as_the_core(session: EditorSession) -> None:
    before = session.preview().traj
    session.set_field(0, "duration", 0.9)
    assert session.kick.elements[0].duration == 0.9
    assert session.dirty
    p = session.preview()
    assert p.traj.t[-1] == pytest.approx(before.t[-1] + 0.3, abs=0.011)
    core = generate(session.kick, session.robot)
    assert (p.traj.q == core.q).all()
    assert p.report is not None
    assert p.report.to_json() == validate_kick(session.kick, session.robot, core).to_json()


def test_a_format_3_profile_makes_the_kick_format_3(session: EditorSession) -> None:
    assert session.kick.format == "kick-designer.kick/1"
    session.set_field(3, "profile", "step")
    assert session.kick.format == "kick-designer.kick/3"
    assert session.kick.elements[3].profile == "step"


def test_bad_value_is_refused_with_the_core_message(session: EditorSession) -> None:
    kick = session.kick
    with pytest.raises(EditError) as err:
        session.set_field(2, "duration", -0.1)
    assert "elements[2].duration" in err.value.message
    assert "-0.1" in err.value.message
    with pytest.raises(EditError) as err:
        session.set_field(0, "torso.pitch", 400.0)
    assert "elements[0].torso.pitch" in err.value.message
    assert session.kick is kick  # unchanged
    assert not session.can_undo


def test_unreachable_value_is_kept_with_the_errors_an_upload_gets(
    session: EditorSession,
) -> None:
    """A well-formed value the robot cannot play is accepted (an undoable edit) and shown as
    validation errors, exactly as the same kick uploaded is; values breaking the format's rules
    are refused (test_bad_value_is_refused_with_the_core_message)."""
    kick = session.kick
    session.set_field(3, "right_foot.z", 0.5)  # far beyond a 0.22 m leg
    assert session.kick.elements[3].right_foot.z == 0.5
    typed = session.preview().report
    assert typed is not None and not typed.ok
    reach = [p for p in typed.errors if "unreachable" in p.message]
    assert reach and reach[0].path == "elements[3].right_foot" and reach[0].element == 3
    edited = session.kick
    uploaded = EditorSession.blank(session.robot)
    up = uploaded.load_bytes(json.dumps(edited.model_dump(mode="json")).encode())
    assert up.to_json() == typed.to_json()  # the same errors, the same paths
    assert session.undo() and session.kick == kick
    session.set_pose(3, "right_foot", (0.4, -0.04, 0.1, 0, 0, 0))  # a gizmo: the same rule
    report = session.preview().report
    assert report is not None and any(p.path == "elements[3].right_foot" for p in report.errors)
    with pytest.raises(EditError) as err:
        session.set_field(3, "right_foot.z", "high")
    assert err.value.message == "elements[3].right_foot.z: 'high' is not a number"


def test_save_writes_an_invalid_kick_as_the_api_does(
    session: EditorSession, store: KickStore
) -> None:
    session.set_field(3, "right_foot.z", 0.5)
    session.save(store, name="too_high")
    stored = store.read("darwin_op", "too_high")
    assert stored is not None and parse_kick(stored[0]).elements[3].right_foot.z == 0.5


def test_validation_names_the_element(session: EditorSession) -> None:
    session.set_field(1, "left_foot.x", 0.02)  # the support foot moves: an error
    report = session.preview().report
    assert report is not None and not report.ok
    assert any(p.element == 1 and p.path.startswith("elements[1].left_foot") for p in report.errors)


def test_element_operations(session: EditorSession) -> None:
    n = len(session.kick.elements)
    labels = [e.label for e in session.kick.elements]
    session.add_element()
    assert len(session.kick.elements) == n + 1
    assert session.selected == n
    session.insert_element(1)
    assert session.kick.elements[1].label == "new"
    assert session.kick.elements[1].left_foot == session.kick.elements[0].left_foot
    session.delete_element(1)
    session.duplicate_element(2)
    assert session.kick.elements[2] == session.kick.elements[3]
    session.delete_element(3)
    session.move_element(2, -1)
    assert [e.label for e in session.kick.elements[:3]] == [labels[0], labels[2], labels[1]]
    assert session.selected == 1
    with pytest.raises(EditError):
        session.move_element(0, -1)
    with pytest.raises(EditError):
        session.select(99)


def test_undo_redo_every_edit_at_least_50_steps(session: EditorSession) -> None:
    original = session.kick
    kicks = [original]
    for i in range(60):
        session.set_field(0, "duration", round(0.5 + 0.001 * (i + 1), 3))
        kicks.append(session.kick)
    for i in range(60):
        assert session.undo()
        assert session.kick == kicks[-2 - i]
    assert session.kick == original
    assert not session.undo()
    for _ in range(60):
        assert session.redo()
    assert session.kick == kicks[-1]
    assert UNDO_LIMIT >= 50
    # a new edit clears the redo stack
    session.undo()
    session.set_field(0, "label", "changed")
    assert not session.can_redo


def test_a_drag_is_one_undo_step(session: EditorSession) -> None:
    start = session.kick
    for dz in (0.01, 0.02, 0.03):
        pose = list(start.elements[3].right_foot.as_tuple())
        pose[2] += dz
        session.set_pose(3, "right_foot", tuple(pose), coalesce=("drag", 3, "right_foot"))
    session.end_gesture()
    assert session.kick.elements[3].right_foot.z == pytest.approx(
        start.elements[3].right_foot.z + 0.03
    )
    session.undo()
    assert session.kick == start


def test_two_sessions_do_not_share_edits(store: KickStore) -> None:
    a = EditorSession.open(store, "darwin_op", "front_right")
    b = EditorSession.open(store, "darwin_op", "front_right")
    a.set_field(0, "duration", 0.8)
    assert b.kick.elements[0].duration == 0.6
    assert not b.dirty


def test_save_and_conflict_keep_the_edits(store: KickStore) -> None:
    a = EditorSession.open(store, "darwin_op", "front_right")
    b = EditorSession.open(store, "darwin_op", "front_right")
    a.set_field(0, "duration", 0.8)
    rev = a.save(store)
    assert not a.dirty
    assert store.get("darwin_op", "front_right").revision == rev
    path = store.path("darwin_op", "front_right")
    assert parse_kick(path.read_bytes()).elements[0].duration == 0.8
    b.set_field(0, "duration", 0.7)
    with pytest.raises(ConflictError):
        b.save(store)
    assert b.kick.elements[0].duration == 0.7  # the user's edit survives
    assert b.dirty
    assert parse_kick(path.read_bytes()).elements[0].duration == 0.8  # nothing overwritten
    b.save(store, name="front_right_b")  # Save as
    assert parse_kick(store.path("darwin_op", "front_right_b").read_bytes()).name == "front_right_b"
    assert b.origin is not None and b.origin.name == "front_right_b"


def test_save_as_refuses_an_existing_name(session: EditorSession, store: KickStore) -> None:
    with pytest.raises(ConflictError):
        session.save(store, name="front_left")


def test_revert_and_restore_history(session: EditorSession, store: KickStore) -> None:
    original = session.kick
    session.set_field(0, "duration", 0.8)
    session.save(store)
    session.set_field(0, "duration", 0.9)
    session.revert(store)
    assert session.kick.elements[0].duration == 0.8
    (entry,) = store.history.entries("darwin_op", "front_right")
    session.restore(store, entry.id)
    assert session.kick == original
    assert session.dirty
    session.undo()
    assert session.kick.elements[0].duration == 0.8


def test_upload_is_validated_before_it_replaces(session: EditorSession) -> None:
    kick = session.kick
    doc = json.loads(dump_kick(kick))
    doc["elements"][0]["duration"] = "long"
    with pytest.raises(EditError) as err:
        session.load_bytes(json.dumps(doc).encode())
    assert "elements[0].duration" in err.value.message
    assert session.kick is kick
    with pytest.raises(EditError):
        session.load_bytes(b"\xff\xfe not json")
    doc["elements"][0]["duration"] = 0.7
    doc["name"] = "uploaded"
    report = session.load_bytes(json.dumps(doc).encode())
    assert report.ok
    assert session.kick.name == "uploaded"
    assert session.origin is None


def test_mirror_and_retarget(session: EditorSession) -> None:
    session.mirror()
    assert session.kick.kick_foot == "left"
    assert session.kick.name == "front_left"
    session.undo()
    assert session.kick.kick_foot == "right"
    result = session.retarget("op3")
    assert session.robot.id == "op3"
    assert session.kick.robot == "op3"
    assert result.kick == session.kick
    assert result.report.to_json() == validate_kick(session.kick, session.robot).to_json()
    assert result.report.ok and result.adjustments  # fitted to op3's reach and knee speed
    session.undo()
    assert session.robot.id == "darwin_op"


def test_blank_kick_is_valid(session: EditorSession) -> None:
    kick = blank_kick(session.robot, "fresh")
    assert validate_kick(kick, session.robot).ok


def test_mirror_then_save_as_the_old_name_is_refused(
    session: EditorSession, store: KickStore
) -> None:
    right = store.path("darwin_op", "front_right")
    before = right.read_bytes()
    session.mirror()
    assert session.kick.name == "front_left"
    with pytest.raises(ConflictError) as err:  # the name it was opened under: asks, not writes
        session.save(store, name="front_right")
    assert err.value.current == store.get("darwin_op", "front_right").revision
    assert right.read_bytes() == before
    with pytest.raises(ConflictError):  # Save under the mirrored name: front_left exists
        session.save(store)
    # confirmed (the revision the user was shown): replaced, the old version kept in history
    session.save(store, name="front_right", replace=err.value.current)
    assert parse_kick(right.read_bytes()).kick_foot == "left"
    assert store.history.entries("darwin_op", "front_right")
    # a revision that is no longer current is refused
    with pytest.raises(ConflictError):
        session.save(store, name="front_left", replace="0" * 16)


def test_element_list_edits_validate_as_a_kick(session: EditorSession) -> None:
    doc = json.loads(dump_kick(session.kick))
    doc["elements"] = [doc["elements"][0]] * 200
    full = EditorSession(robot=session.robot, kick=parse_kick(json.dumps(doc)))
    with pytest.raises(EditError) as err:
        full.duplicate_element(0)
    assert err.value.problems[0].path == "elements"
    assert "200" in err.value.message and len(full.kick.elements) == 200


def test_work_beyond_the_limits_is_refused_not_raised(session: EditorSession) -> None:
    session.set_field(0, "duration", 10.0)
    kick = session.kick
    with pytest.raises(EditError) as err:
        for _ in range(25):  # each adds 10 s: beyond MAX_SAMPLES at 100 Hz within 19
            kick = session.kick
            session.duplicate_element(0)
    assert "samples" in err.value.message and "limit" in err.value.message
    assert session.kick is kick  # unchanged, and still drawable
    assert session.preview(validate=False).kick is kick


def test_a_new_kick_has_no_unsaved_changes_until_edited(session: EditorSession) -> None:
    fresh = EditorSession.blank(session.robot, "fresh")
    assert not fresh.dirty
    fresh.set_field(0, "duration", 0.6)
    assert fresh.dirty


def test_editor_errors_share_the_project_base() -> None:
    from designer.errors import KickDesignerError

    assert issubclass(EditError, KickDesignerError)


def _sim_result(**figures: Any) -> Any:
    """A SimResult of a made-up run: ``figures`` over a calm 2 m kick's."""
    from designer.sim.result import SimResult

    calm: dict[str, Any] = {
        "distance_m": 2.0,
        "direction_deg": 0.0,
        "ball_speed_mps": 2.5,
        "start_time_s": 0.8,
        "total_time_s": 3.0,
        "fell": False,
        "max_torque_ratio": 0.8,
        "zmp_margin_min_m": 0.01,
    }
    return SimResult(**(calm | figures))


def test_trial_summary_is_its_own_paragraph_with_plurals() -> None:
    from server.editor.sim_markdown import markdown
    from server.simulation import SimOutcome

    result = _sim_result(warnings=("ZMP left the polygon",))
    text = markdown(SimOutcome(result, stats={"trials": 20, "falls": 1}))
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if "randomised trials" in line)
    assert lines[i - 1] == "" and lines[i - 2].startswith("- warning")
    assert lines[i].endswith(": 1 fall")
    assert markdown(SimOutcome(result, stats={"trials": 20, "falls": 0})).count("0 falls")


def test_simulation_result_reads_as_a_designer_reads_it() -> None:
    from server.editor.sim_markdown import FAIL, PASS, WARN, markdown
    from server.simulation import SimOutcome

    figures: dict[str, Any] = {
        "distance_m": 2.384,
        "direction_deg": -3.04,
        "ball_speed_mps": 3.1,
        "launch_speed_mps": 3.2,
        "launch_angle_deg": 14.5,
        "foot_speed_mps": 2.25,
        "start_time_s": 0.85,
        "total_time_s": None,
        "fell": True,
        "fall_time_s": 2.1,
        "max_torque_ratio": 1.12,
        "max_torque_joint": "r_knee",
        "zmp_margin_min_m": -0.0,
        "cop_margin_min_m": 0.0108,
        "support_tilt_max_deg": 5.5,
        "servo_model": "dc",
        "stabilized": True,
    }
    text = markdown(SimOutcome(_sim_result(**figures)))
    for raw in ("distance_m", "zmp_margin_min_m", "ball_speed_mps", "-0.000"):
        assert raw not in text, raw
    rows = {line.split("|")[2].strip(): line for line in text.splitlines() if line.count("|") >= 4}
    assert "2.38 m" in rows["Distance"]
    assert "3.0° right of forward" in rows["Direction"]
    assert "3.10 m/s" in rows["Ball speed"]
    assert "3.20 m/s at 14.5° up" in rows["Launch"] and "2.25 m/s" in rows["Launch"]
    assert FAIL in rows["Fall"] and "2.10 s" in rows["Fall"]
    assert (
        WARN in rows["Peak servo torque"]
        and "112 % of stall, r\\_knee" in rows["Peak servo torque"]  # the name escaped
    )
    assert PASS in rows["Balance margin"] and "10.8 mm" in rows["Balance margin"]
    assert FAIL in rows["Support foot tilt"] and "5.5°" in rows["Support foot tilt"]
    assert "0.0 mm" in rows["ZMP margin"]
    assert "the robot fell" in text.splitlines()[0]
    stood = markdown(SimOutcome(_sim_result(**(figures | {"fell": False, "total_time_s": 3.2}))))
    fall_row = next(line for line in stood.splitlines() if "| Fall |" in line)
    assert "the robot stood" in stood and PASS in fall_row and "none" in fall_row
    stats = {"trials": 5, "falls": 0, "distance_m": {"mean": 2.1, "std": 0.15, "n": 5}}
    fell = _sim_result(**figures)
    assert "- distance: 2.10 ± 0.15 m (5 runs)" in markdown(SimOutcome(fell, stats=stats))


# ---------------------------------------------------------------------- walk-kick files


@pytest.fixture
def walk_session(store: KickStore) -> EditorSession:
    return EditorSession.open(store, "darwin_op", "walk_front_right")


def test_a_walk_kick_file_opens_with_its_play_from_standing(walk_session: EditorSession) -> None:
    from designer.walk.kick_motion import walk_kick_motion

    s = walk_session
    p = s.preview()
    assert s.kick.is_walk_kick and not s.kick.elements and p.walk is not None
    motion = walk_kick_motion(s.kick, s.robot)
    # the timeline's joint targets are the walk-kick's motion from standing, sample by sample
    assert (p.traj.t == motion.t).all() and (p.traj.q == motion.q).all()
    kinds = [step.kind for step in p.walk.steps]
    assert kinds[-3:] == ["kick_support", "kick", "kick_after"]
    assert len(p.traj.boundaries) == len(p.walk.steps) + 1
    assert set(p.traj.element.tolist()) == set(range(len(p.walk.steps)))
    # the kick foot swings in the kick step, standing on the other foot
    kick_step = kinds.index("kick")
    swing = p.traj.right_foot[p.traj.element == kick_step]
    assert swing[:, 2].max() > 0.01
    assert p.walk.support_at(int(np.flatnonzero(p.traj.element == kick_step)[10])) == "left"
    # the ball lies ahead of the kick foot, where the kick step strikes
    assert p.walk.ball[0] > p.traj.right_foot[0, 0] + 0.05
    assert p.report is not None and p.report.ok
    assert p.report.to_json() == validate_kick(s.kick, s.robot).to_json()  # the CLI's checks


def test_a_walk_kick_edit_is_checked_by_the_formats_rules(walk_session: EditorSession) -> None:
    s = walk_session
    kick = s.kick
    with pytest.raises(EditError) as err:
        s.set_walk_field("kick_step.period", 5.0)
    assert "walk.kick_step.period" in err.value.message and "5.0" in err.value.message
    with pytest.raises(EditError) as err:
        s.set_walk_field("kick_step.swing.wobble", 0.1)
    assert "not an editable field" in err.value.message
    with pytest.raises(EditError):
        s.set_walk_field("support_step.period", "fast")
    assert s.kick is kick and not s.can_undo
    before = s.preview().traj.t[-1]
    s.set_walk_field("kick_step.period", 0.5)  # a longer kick step: the play lasts longer
    assert s.kick.walk is not None and s.kick.walk.kick_step.period == 0.5
    assert s.dirty and s.preview().traj.t[-1] == pytest.approx(before + 0.1, abs=0.011)
    # a lift the hip cannot reach: accepted, and the validation says why, as the CLI does
    s.set_walk_field("kick_step.swing.height", 0.10)  # at the authors' body height 0.295 m
    report = s.preview().report
    assert report is not None and not report.ok
    # naming the field that shapes the step and the time (issue 23, item 9)
    hip = [p for p in report.errors if "hip_pitch" in p.message]
    assert hip and all(p.path == "walk.kick_step.swing" for p in hip), hip
    assert all(re.search(r"at t=\d+\.\d\d s from standing \(the kick", p.message) for p in hip), hip
    assert s.undo() and s.undo()
    assert s.kick == kick and not s.dirty


def test_a_walk_kick_saves_through_the_store(walk_session: EditorSession, store: KickStore) -> None:
    other = EditorSession.open(store, "darwin_op", "walk_front_right")
    s = walk_session
    s.set_walk_field("support_step.ahead", 0.05)
    rev = s.save(store)
    assert not s.dirty
    path = store.path("darwin_op", "walk_front_right")
    saved = parse_kick(path.read_bytes())
    assert saved.format == "kick-designer.kick/2" and saved.walk is not None
    assert saved.walk.support_step.ahead == 0.05 and saved.walk == s.kick.walk
    assert dump_kick(saved) == path.read_text()  # stable bytes: load → save is the identity
    other.set_walk_field("close_step.ahead", 0.02)
    with pytest.raises(ConflictError):
        other.save(store)  # the other tab read an older revision: refused, nothing written
    assert store.get("darwin_op", "walk_front_right").revision == rev
    assert other.dirty and other.kick.walk is not None and other.kick.walk.close_step.ahead == 0.02


def test_a_preview_kick_opens_as_its_element_table(store: KickStore) -> None:
    from server.editor.panels.kick_table import type_note
    from server.editor.panels.plots import planned

    s = EditorSession.open(store, "darwin_op", "preview_front_right")
    p = s.preview()
    assert s.kick.type == "preview" and p.walk is None and len(s.kick.elements) > 1
    assert p.report is not None and p.report.ok
    assert "hybrid walk" in type_note(s.kick)
    plan = planned(p, s.robot)  # the plots' preview COM and reference ZMP
    assert plan is not None and plan[0] == "preview"
    assert plan[1].shape == (len(p.traj.t), 2) and plan[2].shape == (len(p.traj.t), 2)
    assert np.isfinite(plan[1]).all()


def test_an_undone_mirror_is_not_recorded_with_the_save(session: EditorSession) -> None:
    """The action a save records names what is still in the kick: a mirror undone is not,
    redone it is again, and an edit after it keeps it."""
    from designer.kick.io import Kick
    from server.editor.panels.files import save_action

    session.mirror()
    actions: list[tuple[str, Kick | None]] = [("mirror", session.kick)]
    assert session.in_effect(session.kick)
    assert save_action(None, actions, session) == "save after mirror"
    session.undo()
    assert save_action(None, actions, session) == "save"
    session.redo()
    session.set_field(0, "duration", 0.7)
    assert save_action("x", actions, session) == "save as after mirror"
    assert save_action(None, [("new kick", None)], session) == "save after new kick"


def test_the_element_at_its_end_is_the_one_playing(session: EditorSession) -> None:
    """Selecting an element moves the timeline to its end: the table's • and the time readout
    name that element there (its target poses), not the next one."""
    from server.editor.common import element_at

    b = session.preview(validate=False).traj.boundaries
    assert element_at(b, 0.0) == 0
    for i in range(len(b) - 1):
        assert element_at(b, float(b[i + 1])) == i
        assert element_at(b, float(b[i + 1]) + 0.005) == min(i + 1, len(b) - 2)
    assert element_at(b, float(b[-1]) + 3.0) == len(b) - 2  # the simulated ball rolls on


def test_a_plays_readout_is_on_its_own_clock_and_steps() -> None:
    import numpy as np

    from designer.sim.play import PlayResult
    from designer.sim.record import RecordedSteps
    from server.editor.sim_markdown import play_readout
    from server.simulation import SimOutcome

    played = PlayResult(
        robot="darwin_op",
        kick="walk_front_right",
        type="walk_kick",
        approach_m=0.5,
        bearing_deg=0.0,
        distance_m=1.0,
        direction_deg=0.0,
        align_time_s=4.5,
        start_time_s=0.3,
        total_time_s=1.2,
        wait_time_s=0.26,
        fell=False,
        fall_time_s=None,
        kicked=True,
        sim_time_s=6.7,
    )
    steps = RecordedSteps(
        np.array([0.0, 0.24, 4.74, 5.04, 5.44, 5.69]),
        (
            "start (weight shift)",
            "walk step",
            "support step",
            "kick step",
            "close-up step",
            "walk step",
        ),
        ("left", "right", "right", "left", "right", "left"),
    )
    o = SimOutcome(played, steps=steps)

    def readout(t: float) -> str | None:  # as the page shows it (markdown's escapes dropped)
        r = play_readout(o, t)
        return None if r is None else r.replace("\\", "")

    assert readout(0.1) == "walking to the ball · step **0** start (weight shift) (left support)"
    assert readout(4.0) == "walking to the ball · step **1** walk step (right support)"
    assert readout(5.0) == "kicking · step **2** support step (right support)"
    assert readout(5.3) == "kicking · step **3** kick step (left support)"
    assert readout(6.0) == "walking on · step **5** walk step (left support)"
    assert readout(7.0) == (
        "after the play: the ball rolls on (last: step **5** walk step (left support))"
    )
    assert play_readout(SimOutcome(_sim_result()), 1.0) is None  # a kick simulated alone


def test_via_poses_add_move_delete_as_undo_steps(session: EditorSession, store: KickStore) -> None:
    foot = session.kick.elements[4].right_foot.as_tuple()
    lifted = (foot[0], foot[1], foot[2] + 0.02, *foot[3:])
    before = session.preview().traj
    assert session.add_via(4, "right_foot", 0.5, lifted) == 0
    assert session.kick.format == "kick-designer.kick/4"
    assert session.add_via(4, "torso", 0.25, session.kick.elements[4].torso.as_tuple()) == 0
    assert [(v.body, v.t) for v in session.kick.elements[4].via] == [
        ("torso", 0.25),
        ("right_foot", 0.5),
    ]
    moved = session.preview().traj
    assert np.abs(moved.right_foot[:, 2] - before.right_foot[:, 2]).max() > 0.01
    higher = (lifted[0], lifted[1], lifted[2] + 0.01, *lifted[3:])
    for z in (0.002, 0.006, 0.01):  # one drag: one undo step
        session.set_via(4, 1, (*higher[:2], lifted[2] + z, *higher[3:]), coalesce=("via", 4, 1))
    session.end_gesture()
    assert session.kick.elements[4].via[1].pose.z == pytest.approx(lifted[2] + 0.01)
    session.undo()
    assert session.kick.elements[4].via[1].pose.z == pytest.approx(lifted[2])
    session.delete_via(4, 0)
    assert [v.body for v in session.kick.elements[4].via] == ["right_foot"]
    with pytest.raises(EditError, match=r"elements\[4\]\.via\[3\] does not exist"):
        session.delete_via(4, 3)
    with pytest.raises(EditError, match="'left_foot' stands on the ground"):
        session.add_via(4, "left_foot", 0.3, lifted)
    session.set_field(5, "profile", "linear")  # a format 3 profile keeps format 4
    assert session.kick.format == "kick-designer.kick/4"
    session.save(store)
    assert store.get("darwin_op", "front_right").kick.elements[4].via[0].pose.z == pytest.approx(
        lifted[2]
    )


def test_split_keeps_each_part_its_via_poses(session: EditorSession) -> None:
    foot = session.kick.elements[4].right_foot.as_tuple()
    session.add_via(4, "right_foot", 0.25, foot)
    session.add_via(4, "right_foot", 0.75, foot)
    d = session.kick.elements[4].duration
    traj = session.preview().traj
    s = int(np.argmin(np.abs(traj.t - (traj.boundaries[4] + d / 2))))
    poses = {b: _pose(traj.pose(b)[s]) for b in BODIES}
    session.split_element(4, d / 2, poses)
    first, second = session.kick.elements[4], session.kick.elements[5]
    assert [v.t for v in first.via] == [0.5] and [v.t for v in second.via] == [0.5]
    session.add_element()  # the hold copies the last element's poses, not its via poses
    assert session.kick.elements[-1].via == []


def _pose(p: np.ndarray) -> Pose:
    """A kick-file pose (m, degrees) from a trajectory's (m, rad)."""
    values = [*p[:3], *np.degrees(p[3:])]
    return Pose(**{k: float(v) for k, v in zip(POSE_FIELDS, values, strict=True)})


def test_an_arm_target_makes_the_kick_format_4_and_an_unknown_joint_is_refused(
    kick_store: KickStore,
) -> None:
    session = EditorSession.open(kick_store, "darwin_op", "front_right")
    shipped = session.kick
    session.set_field(2, "joint_targets.l_sho_roll", 15.0)  # its stance angle, retyped
    assert session.kick == shipped and session.stance_degrees("l_sho_roll") == 15.0
    session.set_field(2, "joint_targets.l_sho_pitch", -30.0)
    assert session.kick.format == "kick-designer.kick/4"
    assert session.kick.elements[2].joint_targets == {"l_sho_pitch": -30.0}
    session.set_field(2, "profile", "step")  # a format 3 profile keeps format 4
    assert session.kick.format == "kick-designer.kick/4"
    j = session.robot.joint_names.index("l_sho_pitch")
    traj = session.preview(validate=False).traj
    assert traj.q[traj.element == 2][-1, j] == pytest.approx(np.radians(-30.0))
    for bad in ("joint_targets.l_knee", "joint_targets.nose"):
        with pytest.raises(EditError, match="not an editable field"):
            session.set_field(2, bad, 5.0)
    with pytest.raises(EditError, match=r"joint_targets\.l_sho_pitch: -200\.0° breaks the rule"):
        session.set_field(2, "joint_targets.l_sho_pitch", -200.0)
