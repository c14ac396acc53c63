"""The Edit tab's gizmo options: which body's gizmo is shown (*Gizmo*), the frame its axes are
drawn in (*Gizmo frame*: the world's or the body's) and *Snap* (moves in whole millimetres,
turns in whole degrees, in the frame shown: :mod:`server.editor.gizmo_drag`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import viser

from designer.kick.io import BODIES

from ..common import pick
from ..contract import TabApi
from ..gizmo_drag import GIZMO_FRAMES, SNAP_DEG, SNAP_M

GIZMO_CHOICES = ("moving foot", *BODIES, "all")
"""*Gizmo*'s choices: the selected element's moving foot (its swing foot; the kick foot in
double support), one body, or all three."""
SNAP_LABEL = f"Snap ({1000 * SNAP_M:g} mm, {SNAP_DEG:g}°)"


@dataclass(frozen=True)
class GizmoHandles:
    body: viser.GuiDropdownHandle[str]
    frame: viser.GuiDropdownHandle[str]
    snap: viser.GuiCheckboxHandle


class GizmoOptions:
    """The gizmo options of one tab (kept across kicks and robots)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        view = tab.view
        with gui.add_folder("Gizmos"):
            self.h = GizmoHandles(
                body=gui.add_dropdown(
                    "Gizmo",
                    GIZMO_CHOICES,
                    initial_value=view.gizmos_for,
                    hint="Which body's gizmo the 3D view shows at the selected element's pose.",
                ),
                frame=gui.add_dropdown(
                    "Gizmo frame",
                    GIZMO_FRAMES,
                    initial_value=view.gizmo_frame,
                    hint="world: the arrows along x forward, y left, z up; local: along the "
                    "body's own axes. A drag along one arrow changes that coordinate only.",
                ),
                snap=gui.add_checkbox(SNAP_LABEL, initial_value=view.snap),
            )
        for handle in (self.h.body, self.h.frame, self.h.snap):
            handle.on_update(tab.guard(self._on_change))

    def _on_change(self, event: Any) -> None:
        if event.client is None:
            return
        view = self.tab.view
        view.gizmos_for = pick(self.h.body.value, GIZMO_CHOICES)
        view.gizmo_frame = pick(self.h.frame.value, GIZMO_FRAMES)
        view.snap = bool(self.h.snap.value)
        self.tab.refresh(validate=False)
