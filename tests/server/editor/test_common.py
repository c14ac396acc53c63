"""The editor panels' small helpers (server.editor.common)."""

from __future__ import annotations

from typing import Any

import pytest
import viser

from server.editor.common import assign


def test_assign_sets_on_a_viser_handle_only_what_changed(
    viser_server: viser.ViserServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    b = viser_server.gui.add_button("a", visible=False)
    sets: list[str] = []
    cls = type(b)
    original = cls.__setattr__

    def spy(self: Any, name: str, value: Any) -> None:
        sets.append(name)
        original(self, name, value)

    monkeypatch.setattr(cls, "__setattr__", spy)
    assign(b, label="a", visible=False)
    assert sets == []  # viser's cast and update skipped: nothing changed
    assign(b, label="b", visible=False, hint="why")
    assert sets == ["label", "hint"]
    assert (b.label, b.hint, b.visible) == ("b", "why", False)
