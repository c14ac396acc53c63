"""The Edit tab's top: the kick's own fields (type, kick foot), the element table, the element
picker and the element operations (previous, next, add, insert, duplicate, delete, move)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal, TypeVar, assert_never, get_args

import numpy as np
import viser

from designer.errors import Problem
from designer.kick.io import BODIES, Kick
from designer.kick.model import Pose
from designer.kick.playable import not_playable

from ..common import (
    add_help,
    add_markdown,
    element_at,
    fit_rows,
    pick,
    pose_of,
    set_markdown,
    short,
)
from ..contract import TabApi
from ..markdown import EMPTY, Markdown, md
from ..session import EditError

LEGEND = Markdown(
    "Click a row to select its element (or use ← / → on the page). Each row: **#** the "
    "element's number · its label · **support**, the foot on the ground (*left*, *right*, or "
    "*double*: both) · its duration in **s** · **!** the number of validation problems in it "
    "(see Check). **▶** marks the selected element (its fields below, its target poses as the "
    "gizmos in the 3D view, the timeline at its end), **•** the element playing at the "
    "timeline's time."
)
"""What the element table's columns and markers mean (shown above the rows)."""

_H = TypeVar("_H")

ElementOp = Literal["◀", "▶", "Add", "Insert", "Dup", "Del", "↑", "↓"]
ELEMENT_OPS: tuple[ElementOp, ...] = get_args(ElementOp)
KeyframeOp = Literal["Copy pose", "Paste pose", "Mirror element", "Split at time"]
KEYFRAME_OPS: tuple[KeyframeOp, ...] = get_args(KeyframeOp)
"""The keyframe operations on the selected element: copy its three target poses, paste the
copied ones into it, mirror it alone, split it in two at the timeline's time."""


@dataclass(frozen=True)
class KickTableHandles:
    kick_type: viser.GuiDropdownHandle[str]
    kick_foot: viser.GuiDropdownHandle[str]
    note: viser.GuiMarkdownHandle
    rows_folder: viser.GuiFolderHandle
    legend: viser.GuiMarkdownHandle
    element_pick: viser.GuiDropdownHandle[str]
    ops: viser.GuiButtonGroupHandle
    keyframe: viser.GuiButtonGroupHandle


class KickTable:
    """The kick's fields and its element table; the table marks the selected element and the
    one playing at the timeline's time, and counts each element's problems."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        k = tab.session.kick
        self.h = KickTableHandles(
            kick_type=gui.add_dropdown(
                "Kick type", ("stationary", "walk_kick", "preview"), initial_value=k.type
            ),
            kick_foot=gui.add_dropdown("Kick foot", ("left", "right"), initial_value=k.kick_foot),
            note=add_markdown(gui),
            rows_folder=(folder := gui.add_folder("Elements")),
            legend=_in(folder, lambda: add_help(gui, LEGEND)),
            element_pick=gui.add_dropdown("Element", ("0",), initial_value="0"),
            ops=gui.add_button_group("", ELEMENT_OPS),
            keyframe=gui.add_button_group("Keyframe", KEYFRAME_OPS),
        )
        s = lambda: tab.session  # noqa: E731 - the session is replaced on Open / New
        self.h.kick_type.on_update(tab.on_input(lambda v: s().set_kick_field("type", v)))
        self.h.kick_foot.on_update(tab.on_input(lambda v: s().set_kick_field("kick_foot", v)))
        self.h.element_pick.on_update(tab.guard(self._on_pick))
        self.h.ops.on_click(tab.guard(self._on_op))
        self.h.keyframe.on_click(tab.guard(self._on_keyframe))
        self.clipboard: dict[str, Pose] | None = None
        """The poses Copy pose took (body → pose), None before one."""
        self.rows: list[viser.GuiButtonHandle] = []
        """One button per element, in order (made and removed as the kick grows or shrinks)."""
        self._problems: tuple[Any, list[Problem]] = (None, [])

    def _on_pick(self, event: Any) -> None:
        if event.client is None:
            return
        self.tab.select(int(str(event.target.value).split()[0]))

    def _row_click(self, i: int) -> Callable[[Any], None]:
        def cb(_: Any) -> None:
            if i < len(self.tab.session.kick.elements):
                self.tab.select(i)

        return self.tab.guard(cb)

    def _fit_rows(self, n: int) -> None:
        """Exactly ``n`` row buttons."""
        fit_rows(self.tab.client.gui, self.h.rows_folder, self.rows, n, "row", self._row_click)

    def _on_keyframe(self, event: Any) -> None:
        self.keyframe(pick(event.target.value, KEYFRAME_OPS))

    def keyframe(self, op: KeyframeOp) -> None:
        """Run one keyframe operation on the selected element; the timeline goes to its end."""
        s = self.tab.session
        i = s.selected
        e = s.kick.elements[i]
        match op:
            case "Copy pose":
                self.clipboard = {b: e.pose(b) for b in BODIES}
                self.tab.say(f"copied the poses of element {i} ({e.label})")
                return
            case "Paste pose":
                if self.clipboard is None:
                    raise EditError("Paste pose: nothing copied yet (Copy pose first)")
                s.paste_poses(i, self.clipboard)
            case "Mirror element":
                s.mirror_element(i)
            case "Split at time":
                traj = s.preview(validate=False).traj
                start = float(traj.boundaries[i])
                k = int(np.clip(round(self.tab.time * traj.rate), 0, len(traj.t) - 1))
                poses = {b: pose_of(traj.pose(b)[k]) for b in BODIES}
                s.split_element(i, self.tab.time - start, poses)
            case _:
                assert_never(op)
        self.tab.say("")
        self.tab.select(s.selected)

    def _on_op(self, event: Any) -> None:
        self.apply(pick(event.target.value, ELEMENT_OPS))

    def apply(self, op: ElementOp) -> None:
        """Run one element operation on the selected element and redraw."""
        s = self.tab.session
        i = s.selected
        match op:
            case "◀":
                self.tab.select(max(0, i - 1))
                return
            case "▶":
                self.tab.select(min(len(s.kick.elements) - 1, i + 1))
                return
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
        self.tab.select(s.selected)  # the timeline to the element now selected's end

    def update_kick_fields(self) -> None:
        k = self.tab.session.kick
        self.h.kick_type.value = k.type
        self.h.kick_foot.value = k.kick_foot
        set_markdown(self.h.note, type_note(k))

    def update(self, problems: list[Problem] | None = None) -> None:
        """Redraw the rows (``problems``: the latest validation's, for the ``!`` column; kept
        while the kick is unchanged)."""
        s = self.tab.session
        if problems is not None:
            self._problems = (s.kick, problems)
        table = bool(s.kick.elements)  # a walk-kick file has its steps instead (WalkSteps)
        for handle in (self.h.rows_folder, self.h.element_pick, self.h.ops):
            if handle.visible != table:
                handle.visible = table
        if not table:
            return
        known = self._problems[1] if self._problems[0] == s.kick else []
        counts: dict[int, int] = {}
        for p in known:
            if p.element is not None:
                counts[p.element] = counts.get(p.element, 0) + 1
        traj = s.preview(validate=False).traj
        playing = element_at(traj.boundaries, self.tab.time)
        self._fit_rows(len(s.kick.elements))
        for i, (e, b) in enumerate(zip(s.kick.elements, self.rows, strict=True)):
            mark = ("▶" if i == s.selected else "") + ("•" if i == playing else "")
            flag = f" · ! {counts[i]}" if i in counts else ""
            label = f"{mark} {i} · {short(e.label or '—', 28)} · {e.support} · {e.duration:g} s"
            label = (label + flag).strip()
            color: Literal["blue", "cyan", "gray"] = "gray"
            if i == s.selected or i == playing:
                color = "blue" if i == s.selected else "cyan"
            if b.label != label:
                b.label = label
            if b.color != color:
                b.color = color
        options = tuple(f"{i} {short(e.label, 24)}" for i, e in enumerate(s.kick.elements))
        if tuple(self.h.element_pick.options) != options:
            self.h.element_pick.options = options
        self.h.element_pick.value = options[s.selected]


def type_note(kick: Kick) -> Markdown:
    """What the editor does with ``kick``'s type, and where it is played."""
    if kick.is_walk_kick:
        return Markdown(
            "*A walk-kick (format 2): its step sequence is played inside the walk. The timeline "
            "plays the walk controller's joint targets from a standing start; Simulate runs "
            "`play` in MuJoCo.*"
        )
    problem = not_playable(kick)
    if problem is not None:
        return md("*{}*", problem.message)
    if kick.type == "preview":
        return Markdown(
            "*A preview kick: its elements are played by the hybrid walk controller from the "
            "walk (walk → ZMP preview → walk, paper V.D: `kick-designer walk --preview-kick TIME "
            "FILE`); the timeline plays them standing from the stance, and Check applies the "
            "preview COM rule. Simulate plays them as `play` does: walking to the ball, the "
            "hybrid controller kicking.*"
        )
    return EMPTY


def _in(folder: viser.GuiFolderHandle, make: Callable[[], _H]) -> _H:
    """``make()`` inside ``folder``."""
    with folder:
        return make()
