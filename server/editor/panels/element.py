"""The selected element's fields: label, support, duration, profile, the 6D target pose of
each body (left foot, torso, right foot; m and degrees, stance frame), and the angle (degrees)
of each joint the leg IK does not drive (arms, head: *Arms and head*, the element's
``joint_targets``, format 4; a joint it does not name shows its stance angle, and setting one
makes the kick format 4).

A value that breaks the file format's rules is refused (the field is put back, the message names
the field, the value and the rule); a well-formed value the robot cannot play is kept, and the
validation's errors on the selected element are shown here: the body's folder and the field are
marked ``⚠`` (the field's hint holds the message) and the list below the fields says why, as
they are for an uploaded file with the same problem (:mod:`server.editor.session`)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, get_args

import viser

from designer.errors import Problem
from designer.kick.io import BODIES, Profile
from designer.kick.model import POSE_FIELDS

from ..common import add_markdown, set_markdown
from ..contract import TabApi
from ..inputs import number_input
from ..markdown import EMPTY, code, join, md
from ..session import EditError

PROFILES: tuple[Profile, ...] = get_args(Profile)


JOINT_TARGETS = "joint_targets."
"""The path prefix of the *Arms and head* fields (``joint_targets.l_sho_pitch``)."""

MARK = "⚠"
"""Prefixed to the folder of a body, and to the hint of a field, that an error names."""


@dataclass(frozen=True)
class ElementHandles:
    folder: viser.GuiFolderHandle
    """Holds them all (hidden for a kick without elements: a walk-kick's step sequence)."""
    fields: dict[str, Any]
    """By path: ``label``, ``support``, ``duration``, ``profile``, ``<body>.<x|y|z|roll|...>``."""
    bodies: dict[str, viser.GuiFolderHandle]
    """Each body's pose folder."""
    problems: viser.GuiMarkdownHandle
    """The selected element's validation errors (empty when it has none)."""
    joints: viser.GuiFolderHandle
    """*Arms and head*: a field ``joint_targets.<joint>`` per joint of the robot the leg IK does
    not drive (rebuilt when the robot changes: :meth:`ElementPanel.robot_changed`)."""


def _title(body: str) -> str:
    return body.replace("_", " ").title()


def _build(gui: viser.GuiApi) -> ElementHandles:
    with gui.add_folder("Selected element") as folder:
        bodies: dict[str, viser.GuiFolderHandle] = {}
        fields = _build_fields(gui, bodies)
        joints = gui.add_folder("Arms and head", expand_by_default=False)
        problems = add_markdown(gui)
        return ElementHandles(
            folder=folder, fields=fields, bodies=bodies, problems=problems, joints=joints
        )


def _build_fields(gui: viser.GuiApi, bodies: dict[str, viser.GuiFolderHandle]) -> dict[str, Any]:
    fields: dict[str, Any] = {
        "label": gui.add_text("Label", initial_value=""),
        "support": gui.add_dropdown("Support", ("double", "left", "right"), initial_value="double"),
        "duration": number_input(
            gui, "Duration (s)", initial_value=0.5, min=0.001, max=10.0, step=0.01
        ),
        "profile": gui.add_dropdown("Profile", PROFILES, initial_value="smooth"),
    }
    for body in BODIES:
        with gui.add_folder(_title(body)) as bodies[body]:
            for f in POSE_FIELDS:
                unit = "m" if f in "xyz" else "°"
                step = 0.001 if f in "xyz" else 0.5
                fields[f"{body}.{f}"] = number_input(
                    gui, f"{f} ({unit})", initial_value=0.0, step=step
                )
    return fields


class ElementPanel:
    """The fields of the selected element; an edit regenerates and redraws, then validates."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.h = _build(tab.client.gui)
        for path, handle in self.h.fields.items():
            self._wire(path, handle)
        self.robot_changed()

    def _wire(self, path: str, handle: Any) -> None:
        handle.on_update(self._field_cb(path))
        self.tab.rules.name(handle, self._name(path))

    def robot_changed(self) -> None:
        """One field (degrees) per joint of the robot the leg IK does not drive, in
        *Arms and head* (the old robot's removed)."""
        for path in [p for p in self.h.fields if p.startswith(JOINT_TARGETS)]:
            handle = self.h.fields.pop(path)
            self.tab.rules.forget(handle)
            handle.remove()
        gui = self.tab.client.gui
        with self.h.joints:
            for name in self.tab.session.robot.free_joints:
                path = JOINT_TARGETS + name
                handle = number_input(
                    gui, f"{name} (°)", initial_value=0.0, min=-180.0, max=180.0, step=0.5
                )
                self.h.fields[path] = handle
                self._wire(path, handle)

    def _name(self, path: str) -> Callable[[], str]:
        """The field's name in a refusal: ``elements[<selected>].<path>``."""
        return lambda: f"elements[{self.tab.session.selected}].{path}"

    def _field_cb(self, path: str) -> Callable[[Any], None]:
        def cb(event: Any) -> None:
            if event.client is None:
                return
            self.edit(path, event.target.value)

        return self.tab.guard(cb)

    def edit(self, path: str, value: Any) -> float:
        """Set a field of the selected element and redraw; returns the edit-to-preview time, s
        (regenerated trajectory, plots, robot and markers sent), before validation runs."""
        tab = self.tab
        t0 = time.perf_counter()
        try:
            tab.session.set_field(tab.session.selected, path, value)
        except EditError:
            tab.rules.put_back(self.h.fields[path], self._value(path))  # the kick's value
            tab.refresh()
            raise
        tab.say("")
        tab.refresh(validate=False, validation_follows=True)
        elapsed = time.perf_counter() - t0
        tab.refresh_validation()
        return elapsed

    def _value(self, path: str) -> Any:
        """The selected element's value of field ``path``."""
        s = self.tab.session
        e = s.kick.elements[s.selected]
        body, _, name = path.partition(".")
        if body + "." == JOINT_TARGETS:
            return self._joint_value(e.joint_targets, name)
        return getattr(e.pose(body), name) if name else getattr(e, path)

    def _joint_value(self, targets: dict[str, float], name: str) -> float:
        """A joint's target in an element's ``targets``, else its stance angle, degrees."""
        return targets[name] if name in targets else self.tab.session.stance_degrees(name)

    def update(self) -> None:
        s = self.tab.session
        shown = bool(s.kick.elements)
        if self.h.folder.visible != shown:
            self.h.folder.visible = shown
        if not shown:
            return
        e = s.kick.elements[s.selected]
        f = self.h.fields
        f["label"].value = e.label
        f["support"].value = e.support
        f["duration"].value = e.duration
        f["profile"].value = e.profile
        for body in BODIES:
            pose = e.pose(body)
            for name in POSE_FIELDS:
                f[f"{body}.{name}"].value = getattr(pose, name)
        for name in s.robot.free_joints:
            f[JOINT_TARGETS + name].value = self._joint_value(e.joint_targets, name)
        report = s.preview(validate=False).report  # validated already: mark this element
        if report is not None:
            self.mark(report.errors)

    def mark(self, errors: list[Problem]) -> None:
        """Mark what the validation ``errors`` name in the selected element: the fields (their
        hint), the bodies' folders and the list under the fields."""
        s = self.tab.session
        if not s.kick.elements:
            return
        prefix = f"elements[{s.selected}]"
        mine = [p for p in errors if p.path == prefix or p.path.startswith(prefix + ".")]
        hints: dict[str, list[str]] = {}
        bodies: set[str] = set()
        for p in mine:
            rest = p.path[len(prefix) + 1 :]
            body, _, name = rest.partition(".")
            if body in BODIES:
                bodies.add(body)
                for f in (name,) if name in POSE_FIELDS else POSE_FIELDS:
                    hints.setdefault(f"{body}.{f}", []).append(p.message)
            elif rest in self.h.fields:
                hints.setdefault(rest, []).append(p.message)
        for path, handle in self.h.fields.items():
            hint = f"{MARK} " + " | ".join(hints[path]) if path in hints else None
            if handle.hint != hint:
                handle.hint = hint
        for body, folder in self.h.bodies.items():
            label = f"{MARK} {_title(body)}" if body in bodies else _title(body)
            if folder.label != label:
                folder.label = label
        lines = join("\n", (md("- {} {}: {}", MARK, code(p.path), p.message) for p in mine))
        content = (
            md(
                "**{} error{} in this element** (kept: the kick is invalid until they are "
                "fixed):\n{}",
                len(mine),
                "s" if len(mine) != 1 else "",
                lines,
            )
            if mine
            else EMPTY
        )
        set_markdown(self.h.problems, content)
