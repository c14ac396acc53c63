"""In Chromium: a typed value the robot cannot reach is kept and shown as errors, the same
errors as the same kick uploaded (issue 12: typed and uploaded invalid values are consistent).

Values that break the file format's rules stay refused (tests/server/editor/test_session.py)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from designer.kick.io import dump_kick
from server.editor.markdown import text

from ...conftest import wait_for
from .test_browser import browser, designer, open_editor, page, set_number

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _searched(tab: Any) -> Any:
    """The editor's report when it is complete (no least duration left to search), else None."""
    report = tab.session.preview().report
    return report if report is not None and report.unsearched == 0 else None


def _errors(tab: Any) -> list[dict[str, Any]]:
    """The editor's errors once the background search of the joint-speed errors' least
    durations has completed the report (before it, their fixes read "lengthen the element")."""
    report = wait_for(lambda: _searched(tab), "the searched report")
    return [p.to_json() for p in report.errors]


def test_typed_unreachable_value_shows_the_errors_an_upload_shows(
    designer: Any, page: Any, tmp_path: Path
) -> None:
    tab = open_editor(designer, page)
    for _ in range(3):  # element 3: the strike
        page.get_by_role("button", name="▶", exact=True).click()
    wait_for(lambda: tab.session.selected == 3, "element 3 selected")
    valid = tab.session.kick
    set_number(page, "z (m)", 0.5, nth=2)  # the right foot: far beyond a 0.22 m leg
    wait_for(lambda: tab.session.kick.elements[3].right_foot.z == 0.5, "the value kept")
    # shown, not refused: the element's folder and fields are marked, the reason listed
    page.get_by_text("⚠ Right Foot").first.wait_for(timeout=30000)
    page.get_by_text("in this element").first.wait_for(timeout=30000)
    assert text("unreachable for darwin_op") in tab.element.h.problems.content  # escaped
    assert "unreachable for darwin_op" in (tab.element.h.fields["right_foot.z"].hint or "")
    assert "refused" not in tab.last_message
    typed = _errors(tab)
    assert any(
        e["path"] == "elements[3].right_foot" and "unreachable" in e["message"] for e in typed
    )
    page.get_by_role("tab", name="Check").click()
    page.get_by_text("INVALID", exact=True).first.wait_for(timeout=30000)
    check_typed = tab.check.h.report.content
    invalid = tab.session.kick

    # back to the valid kick, then upload the invalid one: the same errors, the same marks
    page.get_by_role("tab", name="Edit").click()
    page.evaluate("document.activeElement.blur()")
    page.keyboard.press("Control+z")
    wait_for(lambda: tab.session.kick == valid, "undone")
    wait_for(lambda: tab.element.h.problems.content == "", "the marks cleared")
    path = tmp_path / "front_right.json"
    path.write_text(dump_kick(invalid))
    page.get_by_role("tab", name="File").click()
    with page.expect_file_chooser() as chooser:
        page.get_by_role("button", name="Upload kick (JSON)").click()
    chooser.value.set_files(str(path))
    wait_for(lambda: tab.session.kick == invalid, "the upload opened")
    page.get_by_text("uploaded front_right.json").first.wait_for(timeout=30000)
    assert _errors(tab) == typed
    wait_for(lambda: tab.check.h.report.content == check_typed, "the same Check report")
    page.get_by_role("tab", name="Edit").click()
    if tab.session.selected != 3:
        tab.select(3)
    wait_for(lambda: "unreachable" in tab.element.h.problems.content, "the same marks")
    page.get_by_text("⚠ Right Foot").first.wait_for(timeout=30000)
    assert json.loads(path.read_text())["elements"][3]["right_foot"]["z"] == 0.5
