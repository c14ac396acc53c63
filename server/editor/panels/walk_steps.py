"""The Edit tab of a walk-kick file (format ``kick-designer.kick/2``): its step sequence.

A walk-kick is not an element table but a step sequence played inside the walk (paper section
IV; :mod:`designer.walk.kick_spec`). The panel shows the steps the walk plays from a standing start
(:mod:`server.walk_preview`) as a table, one row per step: its kind, the foot standing,
its period and its start time; clicking a row moves the timeline to that step's start. Below,
the file's numbers, each an input named after its field with the format's description as its
hint: the support step's period and offset, the kick step's period, ZMP shift and swing (lift,
strike and landing points, strike phase: the swing's key poses and speed), the close-up step and
the alignment tolerances (m, s, deg). An edit is checked by the format's rules (refused naming
the field, the value and the rule) and then validated as ``kick-designer validate`` validates the
file (reach, joint limits, servo speeds and step limits along the whole sequence; Check).

The inputs are made from the file's own ``walk`` (every number in it, by path), so a sequence of
another shape (a side walk-kick) gets its own inputs; they are rebuilt only when the shape
changes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import viser
from pydantic import BaseModel

from ..common import add_help, fit_rows
from ..contract import TabApi
from ..inputs import number_input
from ..markdown import Markdown
from ..session import EditError

LEGEND = Markdown(
    "A **walk-kick**: a step sequence played inside the walk (paper IV), here from a standing "
    "start by the walk controller. Each row: **#** · the step · the foot standing (its support "
    "foot; each step begins and ends in double support, as the timeline's readout says) · its "
    "period in **s** · **@** its start time (s). Click a row to move the timeline there. "
    "The numbers below are the file's (m, s, deg; in the standing foot's frame, x forward); "
    "Check validates them along the whole sequence, as `kick-designer validate` does. "
    "The walk plays it: Simulate runs `play` (walk to the ball, align, kick) in MuJoCo."
)
"""What the step table shows (above its rows)."""

SECTION_TITLES = {
    "": "Sequence",
    "support_step": "Support step",
    "kick_step": "Kick step",
    "kick_step.zmp_shift": "Kick step · ZMP shift",
    "kick_step.swing": "Kick step · swing",
    "close_step": "Close-up step",
    "alignment": "Alignment tolerances",
}


def _unit(path: str) -> tuple[str, float]:
    """(unit, input step) of a number of the sequence, from its field name."""
    leaf = path.rsplit(".", 1)[-1]
    if leaf == "period":
        return "s", 0.01
    if leaf == "yaw":
        return "°", 0.5
    if leaf.endswith("phase"):
        return "0..1", 0.01
    return "m", 0.001


def walk_fields(spec: BaseModel, prefix: str = "") -> list[tuple[str, Any, str]]:
    """(path, value, description) of every number and text of a step sequence, in file order
    (paths relative to ``walk``, dotted)."""
    out: list[tuple[str, Any, str]] = []
    for name, info in type(spec).model_fields.items():
        value = getattr(spec, name)
        path = f"{prefix}{name}"
        if isinstance(value, BaseModel):
            out += walk_fields(value, path + ".")
        elif isinstance(value, float | int | str) and not isinstance(value, bool):
            out.append((path, value, info.description or ""))
    return out


@dataclass(frozen=True)
class WalkStepsHandles:
    folder: viser.GuiFolderHandle
    legend: viser.GuiMarkdownHandle
    rows_folder: viser.GuiFolderHandle
    fields_folder: viser.GuiFolderHandle


class WalkSteps:
    """The step table and the step sequence's inputs (shown for walk-kick files only)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        with gui.add_folder("Walk-kick steps", visible=False) as folder:
            legend = add_help(gui, LEGEND)
            rows_folder = gui.add_folder("Steps played")
            fields_folder = gui.add_folder("Step sequence")
        self.h = WalkStepsHandles(folder, legend, rows_folder, fields_folder)
        self.rows: list[viser.GuiButtonHandle] = []
        self.fields: dict[str, Any] = {}
        """Inputs by path (relative to ``walk``)."""
        self._sections: list[viser.GuiFolderHandle] = []
        self._shape: tuple[str, ...] = ()

    # ------------------------------------------------------------------ building

    def _build_fields(self, fields: list[tuple[str, Any, str]]) -> None:
        """Inputs for ``fields`` (path, value, description), grouped by section."""
        for old in self.fields.values():
            self.tab.rules.forget(old)
            old.remove()
        for folder in self._sections:
            folder.remove()
        self.fields.clear()
        self._sections.clear()
        gui = self.tab.client.gui
        folders: dict[str, viser.GuiFolderHandle] = {}
        for path, value, description in fields:
            section = path.rpartition(".")[0]
            with self.h.fields_folder:
                if section not in folders:
                    folders[section] = gui.add_folder(
                        SECTION_TITLES.get(section, section.replace("_", " ").replace(".", " · "))
                    )
                    self._sections.append(folders[section])
            leaf = path.rsplit(".", 1)[-1].replace("_", " ")
            with folders[section]:
                handle: Any
                if isinstance(value, str):
                    handle = gui.add_text(leaf, initial_value=value, hint=description or None)
                else:
                    unit, step = _unit(path)
                    handle = number_input(
                        gui,
                        f"{leaf} ({unit})",
                        initial_value=float(value),
                        step=step,
                        hint=description or None,
                    )
            handle.on_update(self._field_cb(path))
            self.tab.rules.name(handle, lambda path=path: f"walk.{path}")
            self.fields[path] = handle

    def _field_cb(self, path: str) -> Callable[[Any], None]:
        def cb(event: Any) -> None:
            if event.client is None:
                return
            self.edit(path, event.target.value)

        return self.tab.guard(cb)

    def _row_click(self, i: int) -> Callable[[Any], None]:
        def cb(_: Any) -> None:
            walk = self.tab.session.preview(validate=False).walk
            if walk is not None and i < len(walk.steps):
                self.tab.time = float(walk.traj.boundaries[i])
                self.tab.refresh(validate=False)

        return self.tab.guard(cb)

    def _fit_rows(self, n: int) -> None:
        """Exactly ``n`` row buttons."""
        fit_rows(self.tab.client.gui, self.h.rows_folder, self.rows, n, "step", self._row_click)

    # ------------------------------------------------------------------ editing

    def edit(self, path: str, value: Any) -> None:
        """Set ``walk.<path>`` and redraw, then validate (refused: the inputs are put back)."""
        tab = self.tab
        try:
            tab.session.set_walk_field(path, value)
        except EditError:
            spec = tab.session.kick.walk
            handle = self.fields.get(path)
            if spec is not None and handle is not None:  # the sequence's value, put back
                tab.rules.put_back(handle, {p: v for p, v, _ in walk_fields(spec)}[path])
            tab.refresh()
            raise
        tab.say("")
        tab.refresh(validate=False, validation_follows=True)
        tab.refresh_validation()

    # ------------------------------------------------------------------ drawing

    def update(self) -> None:
        """Shown for a walk-kick file (its rows and inputs redrawn), hidden otherwise."""
        s = self.tab.session
        spec = s.kick.walk
        self.h.folder.visible = spec is not None
        if spec is None:
            return
        fields = walk_fields(spec)
        shape = tuple(p for p, _, _ in fields)
        if shape != self._shape:
            self._build_fields(fields)
            self._shape = shape
        for path, value, _ in fields:
            handle = self.fields[path]
            if handle.value != value:
                handle.value = value
        walk = s.preview(validate=False).walk
        if walk is None:
            return
        traj = walk.traj
        k = min(max(round(self.tab.time * traj.rate), 0), len(traj.t) - 1)
        playing = int(traj.element[k])
        self._fit_rows(len(walk.steps))
        for i, (step, b) in enumerate(zip(walk.steps, self.rows, strict=True)):
            start = float(traj.boundaries[i])
            mark = "•" if i == playing else ""
            label = (
                f"{mark} {i} · {step.name} · {step.support} · {step.period:.2f} s @ {start:.2f}"
            ).strip()
            color: Literal["cyan", "gray"] = "cyan" if i == playing else "gray"
            if b.label != label:
                b.label = label
            if b.color != color:
                b.color = color
