"""designer.kick.diff: the fields that changed between two versions of a kick."""

from __future__ import annotations

from designer.kick.diff import MISSING, kick_changes
from designer.kick.io import Kick, load_kick

from ..conftest import KICKS
from .via_helpers import with_via


def kick() -> Kick:
    return load_kick(KICKS / "darwin_op" / "front_right.json")


def test_same_kick_has_no_change() -> None:
    assert kick_changes(kick(), kick()) == []


def test_changed_fields_are_named_old_to_new() -> None:
    old = kick()
    els = list(old.elements)
    right = els[3].right_foot.model_copy(update={"x": 0.123})
    els[3] = els[3].model_copy(update={"duration": 0.9, "right_foot": right})
    new = old.model_copy(update={"elements": els, "description": "tuned"})
    changes = kick_changes(old, new)
    where = [c.where for c in changes]
    label = old.elements[3].label
    assert where == [
        f"element 3 ({label}) · duration",
        f"element 3 ({label}) · right_foot.x",
        "description",
    ]
    assert changes[0].new == "0.9" and changes[0].old == f"{old.elements[3].duration:g}"
    assert changes[1].line().endswith("→ 0.123")
    assert changes[2].new == "tuned"


def test_added_and_removed_elements_are_one_change_each() -> None:
    old = kick()
    new = old.model_copy(update={"elements": old.elements[:-1]})
    changes = kick_changes(old, new)
    assert len(changes) == 1
    assert changes[0].where.startswith(f"element {len(old.elements) - 1}")
    assert changes[0].new == MISSING and changes[0].old.startswith("an element (")
    back = kick_changes(new, old)
    assert back[0].old == MISSING


def test_via_poses_added_and_moved_are_named() -> None:
    old = kick()
    added = with_via(old, 4, "right_foot", 0.5, z=0.02)
    label = old.elements[4].label
    assert [c.line() for c in kick_changes(old, added)] == [
        f"element 4 ({label}) · via[0]: (none) → a via pose (right_foot at t=0.5)",
        "format: kick-designer.kick/1 → kick-designer.kick/4",
    ]
    moved = with_via(old, 4, "right_foot", 0.5, z=0.05)
    z = old.elements[4].right_foot.z
    assert [c.line() for c in kick_changes(added, moved)] == [
        f"element 4 ({label}) · via[0].pose.z: {z + 0.02:g} → {z + 0.05:g}"
    ]


def test_an_arm_target_is_one_change_by_its_joint() -> None:
    old = kick()
    els = list(old.elements)
    els[1] = els[1].model_copy(update={"joint_targets": {"l_sho_pitch": -30.0}})
    new = old.model_copy(update={"format": "kick-designer.kick/4", "elements": els})
    lines = [c.line() for c in kick_changes(old, new)]
    label = old.elements[1].label
    assert lines == [
        f"element 1 ({label}) · joint_targets.l_sho_pitch: {MISSING} → -30",
        "format: kick-designer.kick/1 → kick-designer.kick/4",
    ]
