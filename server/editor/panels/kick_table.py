"""The Edit tab's top: the kick's own fields (type, kick foot), the element table, the element
picker and the element operations (previous, next, add, insert, duplicate, delete, move)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, assert_never, get_args

import numpy as np
import viser

from designer.errors import Problem

from ..common import pick, short

if TYPE_CHECKING:
    from ..tab import EditorTab

ElementOp = Literal["◀", "▶", "Add", "Insert", "Dup", "Del", "↑", "↓"]
ELEMENT_OPS: tuple[ElementOp, ...] = get_args(ElementOp)


@dataclass(frozen=True)
class KickTableHandles:
    kick_type: viser.GuiDropdownHandle[str]
    kick_foot: viser.GuiDropdownHandle[str]
    table: viser.GuiMarkdownHandle
    element_pick: viser.GuiDropdownHandle[str]
    ops: viser.GuiButtonGroupHandle


class KickTable:
    """The kick's fields and its element table; the table marks the selected element and the
    one playing at the timeline's time, and counts each element's problems."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        gui = tab.client.gui
        k = tab.session.kick
        self.h = KickTableHandles(
            kick_type=gui.add_dropdown(
                "Kick type", ("stationary", "walk_kick", "preview"), initial_value=k.type
            ),
            kick_foot=gui.add_dropdown("Kick foot", ("left", "right"), initial_value=k.kick_foot),
            table=gui.add_markdown(""),
            element_pick=gui.add_dropdown("Element", ("0",), initial_value="0"),
            ops=gui.add_button_group("", ELEMENT_OPS),
        )
        s = lambda: tab.session  # noqa: E731 - the session is replaced on Open / New
        self.h.kick_type.on_update(tab.on_input(lambda v: s().set_kick_field("type", v)))
        self.h.kick_foot.on_update(tab.on_input(lambda v: s().set_kick_field("kick_foot", v)))
        self.h.element_pick.on_update(tab.on_input(lambda v: s().select(int(v.split()[0]))))
        self.h.ops.on_click(tab.guard(self._on_op))
        self._problems: list[Problem] = []

    def _on_op(self, event: Any) -> None:
        self.apply(pick(event.target.value, ELEMENT_OPS))

    def apply(self, op: ElementOp) -> None:
        """Run one element operation on the selected element and redraw."""
        s = self.tab.session
        i = s.selected
        match op:
            case "◀":
                s.select(max(0, i - 1))
            case "▶":
                s.select(min(len(s.kick.elements) - 1, i + 1))
            case "Add":
                s.add_element()
            case "Insert":
                s.insert_element(i)
            case "Dup":
                s.duplicate_element(i)
            case "Del":
                s.delete_element(i)
            case "↑":
                s.move_element(i, -1)
            case "↓":
                s.move_element(i, +1)
            case _:
                assert_never(op)
        self.tab.say("")
        self.tab.refresh()

    def update_kick_fields(self) -> None:
        k = self.tab.session.kick
        self.h.kick_type.value = k.type
        self.h.kick_foot.value = k.kick_foot

    def update(self, problems: list[Problem] | None = None) -> None:
        """Redraw the table (``problems``: the latest validation's, for the ``!`` column)."""
        s = self.tab.session
        counts: dict[int, int] = {}
        for p in problems or []:
            if p.element is not None:
                counts[p.element] = counts.get(p.element, 0) + 1
        traj = s.preview(validate=False).traj
        k = int(np.clip(round(self.tab.player.t * traj.rate), 0, len(traj.t) - 1))
        playing = int(traj.element[k])
        rows = ["| | # | label | support | s | ! |", "|---|---|---|---|---|---|"]
        for i, e in enumerate(s.kick.elements):
            mark = ("▶" if i == s.selected else "") + ("•" if i == playing else "")
            label = short(e.label or "—", 28).replace("|", "/")
            flag = f"{counts[i]}" if i in counts else ""
            row = f"| {mark} | {i} | {label} | {e.support} | {e.duration:g} | {flag} |"
            rows.append(row.replace(f"| {i} |", f"| **{i}** |") if i == s.selected else row)
        self.h.table.content = "\n".join(rows)
        options = tuple(f"{i} {short(e.label, 24)}" for i, e in enumerate(s.kick.elements))
        if tuple(self.h.element_pick.options) != options:
            self.h.element_pick.options = options
        self.h.element_pick.value = options[s.selected]
