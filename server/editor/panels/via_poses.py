"""The Edit tab's via poses (format 4, :mod:`designer.kick.via`): the selected element's via
poses listed, one picked (*Via pose*, the first by default; a click on a handle's dot or a
drag picks it too), *Add
via at time* (a via pose of the body the gizmo choice names, the torso or the element's swing
foot, where the body is at the timeline's time: the path passes it already, so adding one does
not move it) and *Delete via*. Each via pose is a handle in the 3D view
(:mod:`server.editor.via_handles`); dragging it moves the pose, one undo step a drag."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, assert_never, get_args

import numpy as np
import viser

from designer.kick.via import MIN_VIA_GAP, swing_foot

from ..common import add_help, add_markdown, pick, pose_of, set_markdown
from ..contract import TabApi
from ..markdown import EMPTY, join, md
from ..session import EditError

ViaOp = Literal["Add via at time", "Delete via"]
VIA_OPS: tuple[ViaOp, ...] = get_args(ViaOp)
NONE = "none"
"""*Via pose*'s choice when the element has none."""
HELP = md(
    "A via pose is a pose the element's swing foot or torso passes through at a fraction t of "
    "the element (format 4: the kick is saved as `kick-designer.kick/4`). The body moves "
    "through its via poses on a quintic spline, velocity and acceleration continuous. *Add via "
    "at time* adds one where the body is at the timeline's time (move the timeline into the "
    "selected element first): the torso's when *Gizmo* is the torso (or in double support), "
    "else the swing foot's. Drag its handle in the 3D view to shape the path; *Delete via* "
    "removes the one picked."
)


@dataclass(frozen=True)
class ViaHandlesGui:
    folder: viser.GuiFolderHandle
    listing: viser.GuiMarkdownHandle
    choice: viser.GuiDropdownHandle[str]
    ops: viser.GuiButtonGroupHandle


def via_label(k: int, body: str, t: float) -> str:
    """*Via pose*'s label of via pose ``k``: ``0 · right foot · t=0.50``."""
    return f"{k} · {body.replace('_', ' ')} · t={t:.2f}"


class ViaPoses:
    """The via poses of the selected element (the pick is the scene's ``via_selected``)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        with gui.add_folder("Via poses") as folder:
            add_help(gui, HELP)
            self.h = ViaHandlesGui(
                folder=folder,
                listing=add_markdown(gui),
                choice=gui.add_dropdown("Via pose", (NONE,), initial_value=NONE),
                ops=gui.add_button_group("", VIA_OPS),
            )
        self.h.choice.on_update(tab.guard(self._on_choice))
        self.h.ops.on_click(tab.guard(self._on_op))
        self._element: int | None = None

    def _on_choice(self, event: Any) -> None:
        if event.client is None:
            return
        value = str(event.target.value)
        self.picked(None if value == NONE else int(value.split()[0]))

    def picked(self, k: int | None) -> None:
        """Pick via pose ``k`` of the selected element (None: none) and redraw its handle."""
        self.tab.view.via_selected = k
        self.update()
        e = self.tab.session.kick.elements[self.tab.session.selected]
        self.tab.view.place_vias(e)

    def _on_op(self, event: Any) -> None:
        self.apply(pick(event.target.value, VIA_OPS))

    def apply(self, op: ViaOp) -> None:
        """Add a via pose at the timeline's time, or delete the one picked; then redraw."""
        s = self.tab.session
        i = s.selected
        match op:
            case "Add via at time":
                body, t, pose = self._here()
                self.tab.view.via_selected = s.add_via(i, body, t, pose)
            case "Delete via":
                k = self.tab.view.via_selected
                if k is None:
                    raise EditError("Delete via: no via pose picked (pick one in Via pose)")
                s.delete_via(i, k)
                self.tab.view.via_selected = None
            case _:
                assert_never(op)
        self.tab.say("")
        self.tab.refresh()

    def _here(self) -> tuple[str, float, tuple[float, ...]]:
        """The body a new via pose is for, its time (a fraction of the selected element) and
        its pose (m, degrees) at the timeline's sample."""
        s = self.tab.session
        i = s.selected
        e = s.kick.elements[i]
        foot = swing_foot(e.support)
        body = "torso" if self.tab.view.gizmos_for == "torso" or foot is None else foot
        traj = s.preview(validate=False).traj
        k = int(np.clip(round(self.tab.time * traj.rate), 0, len(traj.t) - 1))
        t = (float(traj.t[k]) - float(traj.boundaries[i])) / e.duration
        if not MIN_VIA_GAP <= t <= 1.0 - MIN_VIA_GAP:
            raise EditError(
                f"Add via at time: t={self.tab.time:.2f} s is not inside element {i} "
                f"({float(traj.boundaries[i]):.2f} to {float(traj.boundaries[i + 1]):.2f} s): "
                "move the timeline into it"
            )
        return body, t, pose_of(traj.pose(body)[k]).as_tuple()

    def update(self) -> None:
        """Show the selected element's via poses (hidden for a kick without elements)."""
        s = self.tab.session
        shown = bool(s.kick.elements) and s.preview(validate=False).walk is None
        if self.h.folder.visible != shown:
            self.h.folder.visible = shown
        if not shown:
            return
        vias = s.kick.elements[s.selected].via
        view = self.tab.view
        if self._element != s.selected or (
            view.via_selected is not None and view.via_selected >= len(vias)
        ):
            view.via_selected = None
        if view.via_selected is None and vias:
            view.via_selected = 0  # the dropdown names the one picked
        self._element = s.selected
        labels = tuple(via_label(k, v.body, v.t) for k, v in enumerate(vias)) or (NONE,)
        if tuple(self.h.choice.options) != labels:
            self.h.choice.options = labels
        chosen = labels[view.via_selected] if view.via_selected is not None else NONE
        if self.h.choice.value != chosen:
            self.h.choice.value = chosen
        lines = join(
            "\n",
            (
                md(
                    "- {}{}: x {:.3f} y {:.3f} z {:.3f} m",
                    "▶ " if k == view.via_selected else "",
                    via_label(k, v.body, v.t),
                    v.pose.x,
                    v.pose.y,
                    v.pose.z,
                )
                for k, v in enumerate(vias)
            ),
        )
        set_markdown(self.h.listing, lines if vias else EMPTY)
