"""The Simulate tab's robustness heat map: ball distance and falls over a grid of ball
placements and of side pushes, stabiliser on and off (:mod:`designer.sim.robustness`, the
``kick-designer robustness`` command's function and plot), run in a worker thread within one of
the server's compute slots and the robustness work bound, cancelable, shown as an image."""

from __future__ import annotations

import importlib.util
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import viser

from designer.errors import CancelledError, KickDesignerError
from designer.playable import check_playable
from designer.sim.robustness import Grid, Robustness, check_grid, plot_png, robustness

from ..common import short

if TYPE_CHECKING:
    from ..tab import EditorTab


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


def png_to_array(png: bytes) -> np.ndarray:
    """An (h, w, 3 or 4) uint8 image from PNG bytes (imageio, viser's own dependency)."""
    import imageio.v3 as iio

    return np.asarray(iio.imread(png, extension=".png"))


def summary_markdown(report: Robustness) -> str:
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
    return "\n".join(lines)


@dataclass(frozen=True)
class RobustnessHandles:
    grid: viser.GuiDropdownHandle[str]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    result: viser.GuiMarkdownHandle
    image: viser.GuiImageHandle


class RobustnessPanel:
    """The robustness run of one tab: its worker thread, cancel event and last report."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        self.report: Robustness | None = None
        self.thread: threading.Thread | None = None
        self.cancel_event = threading.Event()
        gui = tab.client.gui
        with gui.add_folder("Robustness", expand_by_default=False):
            self.h = RobustnessHandles(
                grid=gui.add_dropdown("Grid", tuple(GRIDS), initial_value=DEFAULT_GRID),
                run=gui.add_button("Robustness", icon=viser.Icon.GRID_DOTS),
                cancel=gui.add_button("Cancel robustness", visible=False, color="red"),
                progress=gui.add_progress_bar(0.0, visible=False, animated=True),
                result=gui.add_markdown(""),
                image=gui.add_image(np.zeros((1, 1, 3), np.uint8), format="png", visible=False),
            )
        self.h.run.on_click(tab.guard(lambda _: self.start()))
        self.h.cancel.on_click(tab.guard(lambda _: self.cancel()))

    def running(self) -> bool:
        return self.thread is not None and self.thread.is_alive()

    def cancel(self) -> None:
        """Start no further run of the grid (the running one finishes)."""
        self.cancel_event.set()
        if self.running():
            self.cancel_event.set()
            self.h.result.content = "cancelling…"

    def start(self) -> None:
        """Run the chosen grid on the kick in a worker thread (refused, with the reason, when
        the kick is invalid or not playable, the grid beyond the work bound, or every compute
        slot busy)."""
        tab, h = self.tab, self.h
        if self.running() or tab.closed.is_set():
            tab.say("a robustness run is already going")
            return
        report = tab.session.preview().report
        if report is not None and not report.ok:
            tab.say("the kick is invalid: fix the errors in Check before the robustness run", True)
            return
        kick, robot = tab.session.kick, tab.session.robot
        grid = GRIDS.get(h.grid.value, GRIDS[DEFAULT_GRID])
        check_playable(kick)
        check_grid(kick, grid)
        jobs = tab.ctx.jobs
        if not jobs.try_acquire():
            tab.say(
                f"all {jobs.slots} compute slots are busy (other tabs or API clients): "
                "try again in a moment",
                True,
            )
            return
        self.cancel_event = cancel = threading.Event()
        done = 0

        def progress(k: int) -> None:
            nonlocal done
            done += k
            h.progress.value = float(np.clip(100.0 * done / grid.runs, 0, 100))

        h.progress.value = 0.0
        h.progress.visible = True
        h.run.disabled = True
        h.cancel.visible = True
        h.result.content = f"running {grid.runs} simulations…"
        plot = importlib.util.find_spec("matplotlib") is not None

        def work() -> None:
            image: np.ndarray | None = None
            try:
                result = robustness(
                    kick,
                    robot,
                    grid,
                    jobs=1,  # one compute slot: one run at a time, in this process
                    progress=progress,
                    cancel=cancel,  # set by Cancel, and when the tab closes
                    robots_dir=tab.ctx.robots_dir,
                )
                if plot:
                    image = png_to_array(plot_png(result))
            except Exception as exc:  # shown in the panel: the tab goes on either way
                if isinstance(exc, CancelledError):
                    text = f"**robustness cancelled:** {exc}"
                elif isinstance(exc, KickDesignerError):
                    text = f"**robustness failed:** {short(str(exc), 300)}"
                else:
                    text = f"**robustness failed:** {type(exc).__name__}"
                with tab.lock:
                    h.result.content = text
                    self._idle()
                return
            finally:
                jobs.release()
            with tab.lock:
                self.report = result
                text = summary_markdown(result)
                if image is None:
                    text += "\n\n(no heat map: matplotlib, the `plot` extra, is not installed)"
                else:
                    h.image.image = image
                    h.image.visible = True
                h.result.content = text
                self._idle()

        self.thread = threading.Thread(target=work, daemon=True)
        self.thread.start()

    def _idle(self) -> None:
        self.h.run.disabled = False
        self.h.cancel.visible = False
        self.h.progress.visible = False
