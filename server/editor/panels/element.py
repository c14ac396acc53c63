"""The selected element's fields: label, support, duration, profile, and the 6D target pose of
each body (left foot, torso, right foot; m and degrees, stance frame)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, get_args

import viser

from designer.kickfile import BODIES, POSE_FIELDS, Profile

from ...session import EditError

if TYPE_CHECKING:
    from ..tab import EditorTab

PROFILES: tuple[Profile, ...] = get_args(Profile)


@dataclass(frozen=True)
class ElementHandles:
    folder: viser.GuiFolderHandle
    """Holds them all (hidden for a kick without elements: a walk-kick's step sequence)."""
    fields: dict[str, Any]
    """By path: ``label``, ``support``, ``duration``, ``profile``, ``<body>.<x|y|z|roll|...>``."""


def _build(gui: viser.GuiApi) -> ElementHandles:
    with gui.add_folder("Selected element") as folder:
        return ElementHandles(folder=folder, fields=_build_fields(gui))


def _build_fields(gui: viser.GuiApi) -> dict[str, Any]:
    fields: dict[str, Any] = {
        "label": gui.add_text("Label", initial_value=""),
        "support": gui.add_dropdown("Support", ("double", "left", "right"), initial_value="double"),
        "duration": gui.add_number(
            "Duration (s)", initial_value=0.5, min=0.001, max=10.0, step=0.01
        ),
        "profile": gui.add_dropdown("Profile", PROFILES, initial_value="smooth"),
    }
    for body in BODIES:
        with gui.add_folder(body.replace("_", " ").title()):
            for f in POSE_FIELDS:
                unit = "m" if f in "xyz" else "°"
                step = 0.001 if f in "xyz" else 0.5
                fields[f"{body}.{f}"] = gui.add_number(
                    f"{f} ({unit})", initial_value=0.0, step=step
                )
    return fields


class ElementPanel:
    """The fields of the selected element; an edit regenerates and redraws, then validates."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        self.h = _build(tab.client.gui)
        for path, handle in self.h.fields.items():
            handle.on_update(self._field_cb(path))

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
            tab.refresh()  # put the field back to the kick's value
            raise
        tab.say("")
        tab.refresh(validate=False)
        elapsed = time.perf_counter() - t0
        tab.refresh_validation()
        return elapsed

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
