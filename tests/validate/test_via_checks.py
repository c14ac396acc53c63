"""Validation of via poses: an unreachable via pose is named by its path, beside its element."""

from __future__ import annotations

from designer.validate.report import validate_kick
from tests.kick.via_helpers import with_via


def test_an_unreachable_via_pose_is_named_by_its_path(darwin, front_right):
    far = with_via(front_right, 4, "right_foot", 0.5, x=0.2)
    report = validate_kick(far, darwin)
    found = {p.path: p for p in report.errors}
    via = found["elements[4].via[0]"]
    assert via.element == 4
    assert "right foot via pose at t=" in via.message and "unreachable for darwin_op" in via.message
    assert "the right leg would need 0.2" in via.message
    assert "elements[4].right_foot" in found  # the element's samples, as for every target
    near = with_via(front_right, 4, "right_foot", 0.5, z=0.01)
    assert not any(p.path.startswith("elements[4].via") for p in validate_kick(near, darwin).errors)
    straight = far.model_copy(update={"beyond_reach": "straighten"})
    warned = {p.path: p for p in validate_kick(straight, darwin).warnings}
    assert warned["elements[4].via[0]"].severity == "warning"
