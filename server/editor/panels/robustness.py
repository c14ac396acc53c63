"""The Simulate tab's robustness heat map: ball distance and falls over a grid of ball
placements and of side pushes, stabiliser on and off (:mod:`designer.sim.robustness`, the
``kick-designer robustness`` command's function and plot), run in a worker thread within one of
the server's compute slots and the robustness work bound, cancelable, shown as an image."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
import viser

from designer.kick.playable import check_playable
from designer.sim.robustness import Grid, Robustness, check_grid, plot_png, robustness

from ..background import PanelRun, Progress, RunPanel
from ..common import add_markdown
from ..contract import TabApi
from ..markdown import Markdown


def grid_label(g: Grid) -> str:
    """``3 × 3 ball placements, 3 × 2 pushes (42 runs)``: what a grid runs."""
    return (
        f"{len(g.depths_m)} × {len(g.sides_m)} ball placements, "
        f"{len(g.push_scales)} × {g.push_times} pushes ({g.runs} runs)"
    )


GRIDS: dict[str, Grid] = {
    grid_label(g): g
    for g in (
        Grid(depths_m=(0.0,), sides_m=(0.0,), push_scales=(3.0,), push_times=1),
        Grid.even(3, 3, 2),
        Grid(),
    )
}
"""The grids offered, by label: the nominal ball and one push (a quick look), a coarse grid,
and the command's default grid."""

DEFAULT_GRID = list(GRIDS)[1]


def summary_markdown(report: Robustness) -> Markdown:
    """The grids' fall counts and the nominal distance, stabiliser on and off."""
    s = report.summary()
    pf, sf = s["placement_falls"], s["push_falls"]
    lines = [
        "**Robustness** (ball distance over the grid; × marks a fall)",
        f"- ball placements: {pf['on']} of {s['placement_cells']} fell with the stabiliser, "
        f"{pf['off']} without",
        f"- side pushes: {sf['on']} of {s['push_cells']} fell with the stabiliser, "
        f"{sf['off']} without; {s['push_falls_only_stabilised']} only with it",
    ]
    nominal = s.get("nominal_distance_m")
    if nominal:
        lines.append(f"- nominal ball: {nominal['on']:.2f} m with, {nominal['off']:.2f} m without")
    return Markdown("\n".join(lines))  # counts and distances only


@dataclass(frozen=True)
class RobustnessHandles:
    grid: viser.GuiDropdownHandle[str]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    result: viser.GuiMarkdownHandle
    image: viser.GuiImageHandle


class RobustnessPanel(RunPanel):
    """The robustness run of one tab: its worker thread, cancel event and last report."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.report: Robustness | None = None
        gui = tab.client.gui
        with gui.add_folder("Robustness", expand_by_default=False):
            self.h = RobustnessHandles(
                grid=gui.add_dropdown("Grid", tuple(GRIDS), initial_value=DEFAULT_GRID),
                run=gui.add_button("Robustness", icon=viser.Icon.GRID_DOTS),
                cancel=gui.add_button("Cancel robustness", visible=False, color="red"),
                progress=gui.add_progress_bar(0.0, visible=False, animated=True),
                result=add_markdown(gui),
                image=gui.add_image(np.zeros((1, 1, 3), np.uint8), format="png", visible=False),
            )
        h = self.h
        self.job: PanelRun[Robustness] = PanelRun(
            tab, "robustness", h.run, h.cancel, h.progress, h.result, h.image
        )
        self.h.run.on_click(tab.guard(lambda _: self.start()))
        self.h.cancel.on_click(tab.guard(lambda _: self.cancel()))

    def forget(self) -> None:
        """Drop the last report (another kick was opened)."""
        self.job.clear()
        self.report = None

    def start(self) -> None:
        """Run the chosen grid on the kick in a worker thread (refused, with the reason, when
        the kick is invalid or not playable, the grid beyond the work bound, or every compute
        slot busy)."""
        tab = self.tab
        if self.running() or tab.closed.is_set():
            tab.say("a robustness run is already going")
            return
        report = tab.session.preview().report
        if report is not None and not report.ok:
            tab.say("the kick is invalid: fix the errors in Check before the robustness run", True)
            return
        kick, robot = tab.session.kick, tab.session.robot
        grid = GRIDS.get(self.h.grid.value, GRIDS[DEFAULT_GRID])
        check_playable(kick)
        check_grid(kick, grid)

        def compute(
            progress: Progress, cancel: threading.Event, plot: bool
        ) -> tuple[Robustness, bytes | None]:
            result = robustness(
                kick,
                robot,
                grid,
                jobs=1,  # one compute slot: one run at a time, in this process
                progress=progress,
                cancel=cancel,  # set by Cancel, and when the tab closes
                robots_dir=tab.ctx.robots_dir,
            )
            return result, plot_png(result) if plot else None

        def finish(result: Robustness, png: bytes | None) -> Markdown:
            self.report = result
            return summary_markdown(result)

        self.job.start(grid.runs, "simulations", compute, finish, "no heat map")
