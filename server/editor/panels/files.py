"""The File tab: robot and kick pickers, Open / New / Revert, Save / Save as (asking before
replacing), Download, Mirror, Upload, Retarget and History (restore an earlier version)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, assert_never, get_args

import viser

from designer.kickfile import dump_kick
from designer.platform import list_robots, load_robot

from ...session import EditorSession
from ...store import ConflictError, check_name
from ..common import count, pick

if TYPE_CHECKING:
    from ..tab import EditorTab

FileButton = Literal["Open", "New", "Revert", "Save", "Save as", "Download", "Mirror"]
FILE_BUTTONS: tuple[FileButton, ...] = get_args(FileButton)
MAX_UPLOAD_BYTES = 1024 * 1024


@dataclass(frozen=True)
class FileHandles:
    robot: viser.GuiDropdownHandle[str]
    kick: viser.GuiDropdownHandle[str]
    open_row: viser.GuiButtonGroupHandle
    new_name: viser.GuiTextHandle
    save_row: viser.GuiButtonGroupHandle
    io_row: viser.GuiButtonGroupHandle
    upload: viser.GuiUploadButtonHandle
    retarget_to: viser.GuiDropdownHandle[str]
    retarget_time: viser.GuiCheckboxHandle
    retarget: viser.GuiButtonHandle
    history: viser.GuiDropdownHandle[str]
    restore: viser.GuiButtonHandle


def _build(gui: viser.GuiApi, robots: tuple[str, ...], robot: str, name: str) -> FileHandles:
    robot_pick = gui.add_dropdown("Robot", robots, initial_value=robot)
    kick_pick = gui.add_dropdown("Kick", ("",), initial_value="")
    open_row = gui.add_button_group("", ("Open", "New", "Revert"))
    new_name = gui.add_text("Name", initial_value=name)
    save_row = gui.add_button_group("", ("Save", "Save as"))
    io_row = gui.add_button_group("", ("Download", "Mirror"))
    upload = gui.add_upload_button(
        "Upload kick (JSON)", icon=viser.Icon.UPLOAD, mime_type="application/json"
    )
    with gui.add_folder("Retarget"):
        retarget_to = gui.add_dropdown("To robot", robots, initial_value=robot)
        retarget_time = gui.add_checkbox("Scale durations (√ leg)", initial_value=False)
        retarget = gui.add_button("Retarget")
    with gui.add_folder("History", expand_by_default=False):
        history = gui.add_dropdown("Version", ("",), initial_value="")
        restore = gui.add_button("Restore into the editor")
    return FileHandles(
        robot_pick,
        kick_pick,
        open_row,
        new_name,
        save_row,
        io_row,
        upload,
        retarget_to,
        retarget_time,
        retarget,
        history,
        restore,
    )


class Files:
    """Opening, saving and transforming the tab's kick."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        self.modal: Any = None
        self._shown_name: tuple[str, str] | None = None
        s = tab.session
        robots = tuple(list_robots(tab.ctx.robots_dir))
        self.h = _build(tab.client.gui, robots, s.robot.id, s.kick.name)
        h = self.h
        h.robot.on_update(tab.guard(lambda _: self.refresh_kick_list()))
        for row in (h.open_row, h.save_row, h.io_row):
            row.on_click(tab.guard(self._on_button))
        h.upload.on_upload(tab.guard(self._on_upload))
        h.retarget.on_click(tab.guard(lambda _: self._retarget()))
        h.restore.on_click(tab.guard(lambda _: self._restore()))
        self.refresh_kick_list()

    # ------------------------------------------------------------------ lists

    def refresh_kick_list(self) -> None:
        tab = self.tab
        robot = self.h.robot.value
        names = tuple(tab.ctx.store.names(robot)) or ("",)
        self.h.kick.options = names
        current = tab.session.kick.name if tab.session.robot.id == robot else names[0]
        self.h.kick.value = current if current in names else names[0]
        self.refresh_history()

    def refresh_history(self) -> None:
        tab = self.tab
        o = tab.session.origin
        entries = tab.ctx.store.history(o.robot, o.name) if o else []
        ids = tuple(e.id for e in entries) or ("",)
        self.h.history.options = ids
        self.h.history.value = ids[0]

    def follow_name(self) -> None:
        """Every field showing the kick's name follows the kick (Mirror, Undo, Upload...)."""
        s = self.tab.session
        shown = (s.robot.id, s.kick.name)
        if shown != self._shown_name:
            self._shown_name = shown
            self.h.new_name.value = s.kick.name
            self.refresh_kick_list()

    def robot_changed(self) -> None:
        self.h.robot.value = self.tab.session.robot.id

    # ------------------------------------------------------------------ buttons

    def _on_button(self, event: Any) -> None:
        tab = self.tab
        which = pick(event.target.value, FILE_BUTTONS)
        s = tab.session
        match which:
            case "Open":
                robot, name = self.h.robot.value, self.h.kick.value
                self.unless_unsaved(f"Open {robot}/{name}", lambda: self.open_kick(robot, name))
            case "New":
                name = check_name(self.h.new_name.value, "name")
                robot_id = self.h.robot.value
                self.unless_unsaved(f"New {robot_id}/{name}", lambda: self.new_kick(robot_id, name))
            case "Revert":
                self.unless_unsaved("Revert to the stored version", self.revert)
            case "Save":
                self.save()
            case "Save as":
                self.save(name=self.h.new_name.value)
            case "Download":
                data = dump_kick(s.kick).encode()
                tab.client.send_file_download(f"{s.kick.name}.json", data)
                tab.say(f"downloaded {s.kick.name}.json")
            case "Mirror":
                s.mirror()
                tab.say(f"mirrored: now {s.kick.name} ({s.kick.kick_foot} foot)")
                tab.refresh()
            case _:
                assert_never(which)

    def confirm(self, title: str, text: str, action: str, then: Callable[[], None]) -> None:
        """Ask in a modal; ``then()`` runs (under the tab lock) only if ``action`` is clicked."""
        gui = self.tab.client.gui
        if self.modal is not None:
            self.modal.close()
        with gui.add_modal(title) as modal:
            gui.add_markdown(text)
            row = gui.add_button_group("", (action, "Cancel"))
        self.modal = modal

        def clicked(event: Any) -> None:
            modal.close()
            if self.modal is modal:
                self.modal = None
            if event.target.value == action:
                then()

        row.on_click(self.tab.guard(clicked))

    def unless_unsaved(self, what: str, then: Callable[[], None]) -> None:
        """Run ``then`` now, or after the user agrees to drop the tab's unsaved changes."""
        s = self.tab.session
        if not s.dirty:
            then()
            return
        self.confirm(
            "Unsaved changes",
            f"**{s.robot.id}/{s.kick.name}** has unsaved changes. {what} drops them "
            "(Save or Save as first to keep them).",
            "Drop the changes",
            then,
        )

    def open_kick(self, robot: str, name: str) -> None:
        tab = self.tab
        session = EditorSession.open(tab.ctx.store, robot, name, tab.ctx.robots_dir)
        tab.replace_session(session)
        tab.say(f"opened {robot}/{name}")

    def new_kick(self, robot_id: str, name: str) -> None:
        tab = self.tab
        robot = load_robot(robot_id, tab.ctx.robots_dir)
        tab.replace_session(EditorSession.blank(robot, name, tab.ctx.robots_dir))
        tab.say(f"new kick {robot.id}/{name}: edit it, then Save")

    def revert(self) -> None:
        tab = self.tab
        tab.session.revert(tab.ctx.store)
        tab.say("reverted to the stored version")
        tab.refresh()

    def save(self, name: str | None = None, replace: str | None = None) -> None:
        """Save (``name`` None) or Save as ``name``; Save as onto an existing kick asks first
        (and then replaces only the revision the user was asked about)."""
        tab = self.tab
        s = tab.session
        try:
            rev = s.save(tab.ctx.store, name=name, replace=replace)
        except ConflictError as exc:
            target = f"{s.robot.id}/{name or s.kick.name}"
            current = exc.current
            if name is not None and current is not None and replace is None:
                self.confirm(
                    f"Replace {target}?",
                    f"**{target}** already exists (revision `{current}`). Replace it with "
                    f"this kick ({s.kick.kick_foot} foot)? The replaced version stays in its "
                    "history.",
                    f"Replace {name}",
                    lambda: self.save(name=name, replace=current),
                )
                return
            tab.say(
                f"not saved: {exc.message}. Your edits are kept; Save as another name, or "
                f"Revert to load the stored version.",
                error=True,
            )
            return
        report = s.preview().report
        n = 0 if report is None else len(report.errors)
        extra = f" ({count(n, 'validation error')})" if n else ""
        tab.say(f"saved {s.robot.id}/{s.kick.name} as revision {rev}{extra}")
        self.refresh_kick_list()
        tab.refresh(validate=False)

    def _on_upload(self, event: Any) -> None:
        tab = self.tab
        f = event.target.value
        data = f.content
        if len(data) > MAX_UPLOAD_BYTES:
            tab.say(f"upload refused: {f.name} is {len(data)} bytes; the limit is 1 MiB", True)
            return
        old_robot = tab.session.robot
        report = tab.session.load_bytes(data)
        if tab.session.robot is not old_robot:
            tab.robot_changed()
        n = len(report.errors)
        tab.say(f"uploaded {f.name}" + (f": {count(n, 'validation error')}" if n else ": valid"))
        tab.refresh()

    def _retarget(self) -> None:
        tab = self.tab
        src = tab.session.robot.id
        result = tab.session.retarget(self.h.retarget_to.value, self.h.retarget_time.value)
        tab.robot_changed()
        n = len(result.report.errors)
        fitted = len(result.adjustments)
        tab.say(
            f"retargeted from {src} to {tab.session.robot.id}"
            + (f", {count(fitted, 'element')} fitted to its limits" if fitted else "")
            + ": "
            + (f"{count(n, 'validation error')} there" if n else "valid there")
            + ". Save as to keep it (the description lists what was fitted)."
        )
        self.refresh_kick_list()
        tab.refresh()

    def _restore(self) -> None:
        tab = self.tab
        entry = self.h.history.value
        if not entry:
            tab.say("no earlier versions stored")
            return
        tab.session.restore(tab.ctx.store, entry)
        tab.say(f"restored version {entry} into the editor: Save to keep it, Undo to go back")
        tab.refresh()
