"""The header: the status line (robot / kick, revision, unsaved, validity), the message line
and the Undo / Redo / Save buttons."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, assert_never, get_args

import viser

from ..common import MAX_MESSAGE_CHARS, UNSAVED_TEXT, add_markdown, count, pick, set_markdown, short
from ..contract import TabApi
from ..markdown import EMPTY, code, md

TopButton = Literal["Undo", "Redo", "Save"]
TOP_BUTTONS: tuple[TopButton, ...] = get_args(TopButton)


@dataclass(frozen=True)
class HeaderHandles:
    status: viser.GuiMarkdownHandle
    message: viser.GuiMarkdownHandle
    buttons: viser.GuiButtonGroupHandle


class Header:
    """Status, message and the top buttons of one tab."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        self.last_message = ""
        self.h = HeaderHandles(
            status=add_markdown(gui),
            message=add_markdown(gui),
            buttons=gui.add_button_group("Edit", TOP_BUTTONS),
        )
        self.h.buttons.on_click(tab.guard(self._on_click))

    def _on_click(self, event: Any) -> None:
        tab = self.tab
        which = pick(event.target.value, TOP_BUTTONS)
        match which:
            case "Undo":
                self.undo()
            case "Redo":
                self.redo()
            case "Save":
                tab.save()
            case _:
                assert_never(which)

    def undo(self) -> None:
        """Undo one step; what was said of the step undone (a mirror's note) is cleared."""
        self.say("" if self.tab.session.undo() else "nothing to undo")
        self.tab.refresh()

    def redo(self) -> None:
        self.say("" if self.tab.session.redo() else "nothing to redo")
        self.tab.refresh()

    def say(self, text: str, error: bool = False) -> None:
        """Show a message (plain text, shown as it is) in the panel (and as a notification for
        errors)."""
        text = short(text, MAX_MESSAGE_CHARS)
        self.last_message = text
        shown = (md("**! {}**", text) if error else md("*{}*", text)) if text else EMPTY
        set_markdown(self.h.message, shown)
        if error:
            self.tab.client.add_notification(
                "Refused" if "refused" in text.lower() else "Problem",
                text,
                color="red",
                auto_close_seconds=8.0,
            )

    def update(self, report: Any = None) -> None:
        """The status line: robot / name, revision, unsaved changes, and the validation state
        (``report``, else the current kick's when it has been validated)."""
        s = self.tab.session
        report = report if report is not None else s.preview(validate=False).report
        rev = s.origin.revision if s.origin else "not saved"
        duration = s.kick.duration
        played = EMPTY
        if s.kick.walk is not None:  # its sequence, as the library page lists it
            duration = s.kick.walk.duration(s.robot.spec.walk.t_step_s)
            traj = s.preview(validate=False).traj
            played = md(" · {:.2f} s played from standing", float(traj.t[-1]))
        dirty = md(" · **{}**", UNSAVED_TEXT) if s.dirty else EMPTY
        state = EMPTY
        if report is not None:
            state = (
                md(" · valid") if report.ok else md(" · **{}**", count(len(report.errors), "error"))
            )
        set_markdown(
            self.h.status,
            md(
                "**{} / {}** ({}, {} foot, {:.2f} s{}) · revision {}{}{}",
                s.robot.id,
                s.kick.name,
                s.kick.type,
                s.kick.kick_foot,
                duration,
                played,
                code(rev),
                dirty,
                state,
            ),
        )
