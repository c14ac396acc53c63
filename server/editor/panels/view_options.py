"""The *View* folder: the camera (*Camera* presets, *Reset view*), the *Onion skin* and the
kick or simulation compared (*Compare with*, its figures beside the edited kick's).

*Onion skin* draws ghost robots (their links as lines) at the end poses of the elements before
and after the selected one, and the saved version of the kick at the timeline's time. *Compare
with* picks another kick of the robot in the store, or an earlier version of this kick, and
draws it at the timeline's time (ghost robot, COM and ZMP markers in its colour; the plots add
its COM, ZMP and kick-leg joints), with a table of both kicks' figures
(:func:`server.editor.compared.side_by_side`). It also offers the tab's earlier simulations
(:data:`RUN_PREFIX`, the newest :data:`RUNS_KEPT`, of this robot): their results beside the
latest simulation's (:func:`server.editor.sim_markdown.runs_side_by_side`), and the kick each
simulated drawn as a kick compared (a walk-kick's run: its results alone).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import viser

from designer.errors import KickDesignerError
from designer.kick.io import Kick, parse_kick
from designer.motion.trajectory import Trajectory
from designer.validate.report import validate_kick

from ...simulation import SimOutcome
from .. import sim_markdown
from ..camera import PRESETS, Preset
from ..common import add_markdown, pick, set_markdown
from ..compared import HISTORY_PREFIX, NONE, Compared, sample_at, side_by_side
from ..contract import TabApi
from ..history import history_labels
from ..markdown import EMPTY, join
from ..session import EditError, preview_of

ONION_LABEL = "Onion skin"
COMPARE_LABEL = "Compare with"
RESET_LABEL = "Reset view"
CAMERA_LABEL = "Camera"
RUN_PREFIX = "run "
"""Starts the *Compare with* label of one of the tab's earlier simulations (``run 2:
front_right, 1.65 m``); no kick name has a space."""
RUNS_KEPT = 8
"""How many of its simulations a tab keeps to compare with (the oldest dropped first)."""


@dataclass(frozen=True)
class ViewHandles:
    camera: viser.GuiDropdownHandle[str]
    reset: viser.GuiButtonHandle
    onion: viser.GuiCheckboxHandle
    compare: viser.GuiDropdownHandle[str]
    table: viser.GuiMarkdownHandle


class ViewOptions:
    """The tab's camera, ghosts and comparison."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        with gui.add_folder("View"):
            self.h = ViewHandles(
                camera=gui.add_dropdown(CAMERA_LABEL, PRESETS, initial_value=PRESETS[0]),
                reset=gui.add_button(RESET_LABEL, icon=viser.Icon.HOME),
                onion=gui.add_checkbox(
                    ONION_LABEL,
                    initial_value=False,
                    hint="Ghost robots at the end poses of the elements before (blue) and after "
                    "(orange) the selected one, and the saved version (grey) at the timeline's "
                    "time.",
                ),
                compare=gui.add_dropdown(COMPARE_LABEL, (NONE,), initial_value=NONE),
                table=add_markdown(gui),
            )
        self.compared: Compared | None = None
        self._saved: tuple[Kick | None, Trajectory | None] = (None, None)
        self._sources: dict[str, tuple[str, str]] = {}
        """Picker label → (kick name, history entry id or "")."""
        self.runs: dict[str, SimOutcome] = {}
        """The tab's simulations of this robot, oldest first, by their picker label."""
        self._simulations = 0
        self.run: tuple[str, SimOutcome] | None = None
        """The simulation compared (its label, its outcome), None when none is."""
        self.h.camera.on_update(tab.guard(self._on_camera))
        self.h.reset.on_click(tab.guard(lambda _: self.reset_view()))
        self.h.onion.on_update(tab.guard(self._on_onion))
        self.h.compare.on_update(tab.guard(self._on_compare))
        self.list_sources()

    # ------------------------------------------------------------------ camera

    @property
    def preset(self) -> Preset:
        return pick(self.h.camera.value, PRESETS)

    def _on_camera(self, event: Any) -> None:
        if event.client is None:
            return
        self.look(self.preset)

    def look(self, preset: Preset) -> None:
        """Look from ``preset`` (as the *Camera* picker does)."""
        self.h.camera.value = preset
        self.tab.view.preset(preset, self.tab.session.kick.kick_foot)
        self.tab.show_time(self.tab.time)

    def reset_view(self) -> None:
        """Back to the framing view (the camera picker to its first choice)."""
        self.h.camera.value = PRESETS[0]
        self.tab.view.frame(self.tab.session.preview(validate=False).traj)

    # ------------------------------------------------------------------ onion skin

    @property
    def onion(self) -> bool:
        return bool(self.h.onion.value)

    def show_onion(self, on: bool) -> None:
        """Turn the onion skin on or off (as its toggle does)."""
        self.h.onion.value = on
        self.update()
        self.tab.show_time(self.tab.time)

    def _on_onion(self, event: Any) -> None:
        if event.client is None:
            return
        self.update()
        self.tab.show_time(self.tab.time)

    def _saved_traj(self) -> Trajectory | None:
        """The saved version's preview (computed once per saved kick), None when there is none
        to show (never saved, or not previewable)."""
        s = self.tab.session
        saved = s.saved_kick
        if saved is None or saved.is_walk_kick:
            return None
        if self._saved[0] is not saved:
            try:
                traj: Trajectory | None = preview_of(saved, s.robot, "cannot show").traj
            except EditError:
                traj = None
            self._saved = (saved, traj)
        return self._saved[1]

    # ------------------------------------------------------------------ comparison

    def list_sources(self) -> None:
        """The picker's choices: nothing, the robot's other kicks in the store, then the
        earlier versions of this kick."""
        s = self.tab.session
        store = self.tab.ctx.store
        sources: dict[str, tuple[str, str]] = {}
        try:
            for name in store.names(s.robot.id):
                if name != s.kick.name:
                    sources[name] = (name, "")
            if s.origin is not None:
                for label, entry in history_labels(
                    store.history.entries(s.origin.robot, s.origin.name)
                ).items():
                    sources[HISTORY_PREFIX + label] = (s.origin.name, entry)
        except KickDesignerError:
            pass
        self._sources = sources
        options = (NONE, *sources, *self._earlier_runs())
        if tuple(self.h.compare.options) != options:
            self.h.compare.options = options
        shown = self.run[0] if self.run is not None else None
        if shown is None and self.compared is not None:
            shown = self.compared.label
        if shown is not None and shown not in options:
            self.forget()

    def _earlier_runs(self) -> list[str]:
        """The labels of the tab's simulations but the one the Simulate tab shows."""
        if not self.runs:
            return []
        latest = self.tab.sim_outcome
        return [
            label
            for label, o in self.runs.items()
            if latest is None or o.result is not latest.result
        ]

    def add_run(self, outcome: SimOutcome) -> None:
        """Keep ``outcome`` (a simulation just finished) to compare with later."""
        self._simulations += 1
        r = outcome.result
        name = outcome.kick.name if outcome.kick is not None else "kick"
        distance = "no distance" if r.distance_m is None else f"{r.distance_m:.2f} m"
        label = f"{RUN_PREFIX}{self._simulations}: {name}, {distance}"
        self.runs[label] = outcome
        while len(self.runs) > RUNS_KEPT:
            del self.runs[next(iter(self.runs))]
        self.list_sources()
        self.show_table()

    def drop_runs(self) -> None:
        """Forget the tab's simulations (another robot: they were of the one before)."""
        self.runs.clear()
        self.list_sources()

    def _on_compare(self, event: Any) -> None:
        if event.client is None:
            return
        self.compare(str(event.target.value))
        self.tab.refresh(validate=False)
        self.show_table()

    def compare(self, label: str) -> None:
        """Compare with the picker's choice ``label`` (:data:`NONE`: nothing)."""
        if label in self.runs:
            self._compare_run(label, self.runs[label])
            return
        if label == NONE or label not in self._sources:
            self.forget()
            return
        self.run = None
        s = self.tab.session
        name, entry = self._sources[label]
        store = self.tab.ctx.store
        if entry:
            kick = parse_kick(store.history.read(s.robot.id, name, entry), entry)
        else:
            kick = store.get(s.robot.id, name).kick
        if kick.is_walk_kick:
            raise EditError(f"{label}: a walk-kick plays its steps, not elements: not compared")
        traj = preview_of(kick, s.robot, f"{label} not compared").traj
        self.compared = Compared(label, kick, traj, validate_kick(kick, s.robot, traj))
        self.h.compare.value = label

    def _compare_run(self, label: str, outcome: SimOutcome) -> None:
        """Compare with the simulation ``outcome``: its results, and the kick it simulated
        drawn as a kick compared (not a walk-kick's steps)."""
        kick = outcome.kick
        self.forget()
        self.run = (label, outcome)
        if kick is not None and not kick.is_walk_kick:
            s = self.tab.session
            traj = preview_of(kick, s.robot, f"{label} not compared").traj
            self.compared = Compared(label, kick, traj, validate_kick(kick, s.robot, traj))
        self.h.compare.value = label

    def forget(self) -> None:
        """Compare with nothing (another robot, the kick or simulation compared gone)."""
        self.compared = None
        self.run = None
        self.h.compare.value = NONE
        self.tab.view.show_ghost("compare", None)
        self.tab.view.show_compare_markers(None, None)
        set_markdown(self.h.table, EMPTY)

    # ------------------------------------------------------------------ drawing

    def update(self) -> None:
        """The onion skin's neighbours (at the selected element)."""
        s = self.tab.session
        view = self.tab.view
        traj = s.preview(validate=False).traj
        n = len(s.kick.elements)
        for name, i in (("previous", s.selected - 1), ("next", s.selected + 1)):
            shown = self.onion and n > 0 and 0 <= i < n and s.kick.type != "preview"
            k = sample_at(traj, float(traj.boundaries[i + 1])) if shown else 0
            view.show_ghost(name, view.qpos_at(traj, k) if shown else None)

    def show_table(self) -> None:
        """The edited kick's figures beside the compared kick's, and the latest simulation's
        results beside the simulation compared (none without a comparison)."""
        s = self.tab.session
        c = self.compared
        tables = []
        if c is not None and s.kick.elements:
            preview = s.preview(validate=False)
            tables.append(side_by_side(s.kick.name, s.kick, preview.traj, preview.report, c))
        if self.run is not None:
            latest = self.tab.sim_outcome
            mine = "not simulated yet" if latest is None else "latest simulation"
            for label, o in self.runs.items():
                if latest is not None and o.result is latest.result:
                    mine = label
            tables.append(sim_markdown.runs_side_by_side((mine, latest), self.run))
        set_markdown(self.h.table, join("\n\n", tables) if tables else EMPTY)

    def show_time(self, t: float) -> None:
        """The ghosts that move with the time: the saved version (onion skin) and the kick
        compared, with its COM and ZMP."""
        view = self.tab.view
        saved = self._saved_traj() if self.onion else None
        shown = None if saved is None else view.qpos_at(saved, sample_at(saved, t))
        view.show_ghost("saved", shown)
        c = self.compared
        if c is None:
            return
        k = sample_at(c.traj, t)
        view.show_ghost("compare", view.qpos_at(c.traj, k))
        view.show_compare_markers(c.traj.com[k], np.asarray(c.traj.zmp[k], dtype=float))
