"""The File tab's History text (server/editor/history.py): what Restore would change."""

from __future__ import annotations

import re

from designer.kick.diff import kick_changes
from designer.kick.io import Kick, load_kick
from server.editor.history import changes_markdown, restore_preview
from server.editor.markdown import text

from ...conftest import KICKS


def kick() -> Kick:
    return load_kick(KICKS / "darwin_op" / "front_right.json")


def test_no_change_and_the_list_is_capped() -> None:
    assert "no change" in changes_markdown([])
    old = kick()
    changes = kick_changes(old, old.model_copy(update={"elements": old.elements[:-1]}))
    listed = changes_markdown(changes * 30, limit=20)
    assert listed.count("\n- ") == 20 and "… and 10 more" in listed


def test_the_values_and_the_label_are_shown_as_text() -> None:
    """A description or label holding markup is listed escaped (the history preview is
    markdown): it shows as the characters it is."""
    old = kick()
    payload = "<img src=http://127.0.0.1:9/b>"
    new = old.model_copy(update={"description": payload})
    shown = restore_preview(old, new, "2026-12-14 · <b>upload of x.json</b> · 7ebf12ab")
    assert re.search(r"(?<!\\)<", shown) is None  # every < escaped
    assert text(payload) in shown
    assert text("<b>upload of x.json</b>") in shown
