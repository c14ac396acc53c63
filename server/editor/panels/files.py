"""The File tab: robot and kick pickers, Open / New / Revert, Save / Save as (asking before
replacing), Download, Mirror, Upload, Retarget, History (each earlier version by its time, the
author's action and revision, and what Restore would change) and the joint-trajectory export."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal, assert_never, get_args

import viser

from designer.errors import KickFileError
from designer.kick.io import Kick, dump_kick, parse_kick
from designer.robot.platform import list_robots, load_robot

from ...store import ConflictError, StoreError, check_name
from ..common import add_markdown, count, pick, set_markdown, short
from ..contract import TabApi
from ..history import history_labels, restore_preview
from ..markdown import EMPTY, Markdown, code, md
from ..session import EditorSession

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
    history_diff: viser.GuiMarkdownHandle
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
        history_diff = add_markdown(gui)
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
        history_diff,
        restore,
    )


class Files:
    """Opening, saving and transforming the tab's kick."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.modal: Any = None
        self._shown_name: tuple[str, str] | None = None
        self.actions: list[tuple[str, Kick | None]] = []
        """The author's actions on the kick since it was opened or saved (mirror, upload,
        retarget, restore, ...), each with the working copy it made (None: the session's
        start): recorded with the next save unless undone."""
        self._history: dict[str, str] = {}  # entry id by the label shown
        self._version: tuple[str, Kick] | None = None  # the entry id picked, its kick
        self._diffed: tuple[str, Kick] | None = None  # (entry id, editor kick) last diffed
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
        h.history.on_update(tab.guard(lambda _: self.update_history_diff()))
        self.refresh_kick_list()

    # ------------------------------------------------------------------ lists

    def refresh_kick_list(self) -> None:
        tab = self.tab
        robot = self.h.robot.value
        names = tuple(tab.ctx.store.names(robot)) or ("",)
        self.h.kick.options = names
        self.h.kick.value = picked_kick(tab.session, robot, names)
        self.refresh_history()

    def refresh_history(self) -> None:
        """List the stored kick's earlier versions (time, action, revision), newest first."""
        tab = self.tab
        o = tab.session.origin
        entries = tab.ctx.store.history.entries(o.robot, o.name) if o else []
        self._history = history_labels(entries)
        labels = tuple(self._history) or ("",)
        self.h.history.options = labels
        self.h.history.value = labels[0]
        self.update_history_diff()

    def history_entry(self) -> str | None:
        """The id of the version picked in History, None when there is none."""
        return self._history.get(self.h.history.value)

    def update_history_diff(self) -> None:
        """Show what Restore would change (the editor's kick → the picked version); read
        from the store once per entry, diffed again only when the kick changed."""
        tab = self.tab
        entry, o = self.history_entry(), tab.session.origin
        if entry is None or o is None:
            self._diffed = None
            set_markdown(
                self.h.history_diff, EMPTY if o is None else Markdown("no earlier versions stored")
            )
            return
        kick = tab.session.kick
        if self._diffed is not None and self._diffed[0] == entry and self._diffed[1] is kick:
            return
        if self._version is None or self._version[0] != entry:
            try:
                data = tab.ctx.store.history.read(o.robot, o.name, entry)
                version = parse_kick(data, entry)
            except (StoreError, KickFileError) as exc:
                self._diffed = None
                set_markdown(
                    self.h.history_diff, md("this version cannot be read: {}", short(str(exc)))
                )
                return
            self._version = (entry, version)
        version = self._version[1].model_copy(update={"name": kick.name})
        self._diffed = (entry, kick)
        set_markdown(self.h.history_diff, restore_preview(kick, version, self.h.history.value))

    def follow_name(self) -> None:
        """Every field showing the kick's name follows the kick (Mirror, Undo, Upload...)."""
        s = self.tab.session
        shown = (s.robot.id, s.kick.name)
        if shown != self._shown_name:
            self._shown_name = shown
            self.h.new_name.value = s.kick.name
            self.refresh_kick_list()
        else:
            self.update_history_diff()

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
                tab.client.send_file_download(f"{s.kick.name}.json", data, save_immediately=True)
                tab.say(f"downloaded {s.kick.name}.json")
            case "Mirror":
                s.mirror()
                self.actions.append(("mirror", s.kick))
                tab.say(f"mirrored: now {s.kick.name} ({s.kick.kick_foot} foot)")
                tab.refresh()
            case _:
                assert_never(which)

    def confirm(self, title: str, text: Markdown, action: str, then: Callable[[], None]) -> None:
        """Ask in a modal (``title`` and ``action`` plain text, ``text`` markdown); ``then()``
        runs (under the tab lock) only if ``action`` is clicked."""
        gui = self.tab.client.gui
        if self.modal is not None:
            self.modal.close()
        with gui.add_modal(title) as modal:
            add_markdown(gui, text)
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
            md(
                "**{}/{}** has unsaved changes. {} drops them (Save or Save as first to keep "
                "them).",
                s.robot.id,
                s.kick.name,
                what,
            ),
            "Drop the changes",
            then,
        )

    def open_kick(self, robot: str, name: str) -> None:
        tab = self.tab
        session = EditorSession.open(tab.ctx.store, robot, name, tab.ctx.robots_dir)
        self.actions = []
        tab.replace_session(session)
        tab.say(f"opened {robot}/{name}")

    def new_kick(self, robot_id: str, name: str) -> None:
        tab = self.tab
        robot = load_robot(robot_id, tab.ctx.robots_dir)
        self.actions = [("new kick", None)]
        tab.replace_session(EditorSession.blank(robot, name, tab.ctx.robots_dir))
        tab.say(f"new kick {robot.id}/{name}: edit it, then Save")

    def revert(self) -> None:
        tab = self.tab
        tab.session.revert(tab.ctx.store)
        self.actions = []
        tab.say("reverted to the stored version")
        tab.refresh()

    def save(self, name: str | None = None, replace: str | None = None) -> None:
        """Save (``name`` None) or Save as ``name``; Save as onto an existing kick asks first
        (and then replaces only the revision the user was asked about)."""
        tab = self.tab
        s = tab.session
        try:
            rev = s.save(tab.ctx.store, name=name, replace=replace, action=self.action(name))
        except ConflictError as exc:
            target = f"{s.robot.id}/{name or s.kick.name}"
            current = exc.current
            if name is not None and current is not None and replace is None:
                self.confirm(
                    f"Replace {target}?",
                    md(
                        "**{}** already exists (revision {}). Replace it with this kick ({} "
                        "foot)? The replaced version stays in its history.",
                        target,
                        code(current),
                        s.kick.kick_foot,
                    ),
                    f"Replace {name}",
                    lambda: self.save(name=name, replace=current),
                )
                return
            free = free_name(tab.ctx.store.names(s.robot.id), name or s.kick.name)
            self.h.new_name.value = free
            tab.say(
                f"not saved: {exc.message}. Your edits are kept; Save as {free} (free: in the "
                f"Name field now) or another name, or Revert to load the stored version.",
                error=True,
            )
            return
        self.actions = []
        report = s.preview().report
        n = 0 if report is None else len(report.errors)
        extra = f" ({count(n, 'validation error')})" if n else ""
        tab.say(f"saved {s.robot.id}/{s.kick.name} as revision {rev}{extra}")
        self.refresh_kick_list()
        tab.refresh(validate=False)

    def action(self, name: str | None) -> str:
        """The author's action a save records: see :func:`save_action`."""
        return save_action(name, self.actions, self.tab.session)

    def _on_upload(self, event: Any) -> None:
        tab = self.tab
        f = event.target.value
        data = f.content
        if len(data) > MAX_UPLOAD_BYTES:
            tab.say(f"upload refused: {f.name} is {len(data)} bytes; the limit is 1 MiB", True)
            return
        old_robot = tab.session.robot
        report = tab.session.load_bytes(data)
        self.actions.append((f"upload of {short(f.name, 40)}", tab.session.kick))
        if tab.session.robot is not old_robot:
            tab.robot_changed()
        n = len(report.errors)
        tab.say(f"uploaded {f.name}" + (f": {count(n, 'validation error')}" if n else ": valid"))
        tab.refresh()

    def _retarget(self) -> None:
        tab = self.tab
        src = tab.session.robot.id
        result = tab.session.retarget(self.h.retarget_to.value, self.h.retarget_time.value)
        self.actions.append((f"retarget from {src}", tab.session.kick))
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
        entry = self.history_entry()
        if entry is None:
            tab.say("no earlier versions stored")
            return
        label = self.h.history.value
        tab.session.restore(tab.ctx.store, entry)
        self.actions.append((f"restore of {label.split(' · ')[0]}", tab.session.kick))
        tab.say(
            f"restored the version of {label} into the editor: Save to keep it, Undo to go back"
        )
        tab.refresh()


def save_action(
    name: str | None, actions: list[tuple[str, Kick | None]], session: EditorSession
) -> str:
    """The author's action a save (``name`` None) or save as records: ``save`` or ``save as``,
    and what was done to the kick since it was opened or last saved and is still in it (an
    undone mirror is not): ``save as after retarget from nao``. ``actions``: each action with
    the working copy it made (None: the session's start, always in effect)."""
    what = "save" if name is None else "save as"
    kept = [a for a, made in actions if made is None or session.in_effect(made)]
    done = list(dict.fromkeys(kept))  # once each, in order
    return what + (" after " + ", ".join(done) if done else "")


def picked_kick(session: EditorSession, robot: str, names: tuple[str, ...]) -> str:
    """The kick the File tab's picker shows among ``robot``'s ``names``: the stored kick the
    session's came from (after a Mirror it is still the one being edited), else the session's
    kick's name where ``robot`` has one (another robot picked keeps the name), else the
    first."""
    o = session.origin
    if o is not None and o.robot == robot and o.name in names:
        return o.name
    return session.kick.name if session.kick.name in names else names[0]


def free_name(taken: list[str] | tuple[str, ...], name: str) -> str:
    """``name``, or ``name_2``, ``name_3``... the first not in ``taken``."""
    if name not in taken:
        return name
    n = 2
    while f"{name}_{n}" in taken:
        n += 1
    return f"{name}_{n}"
