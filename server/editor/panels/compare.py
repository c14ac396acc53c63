"""The Simulate tab's Compare view: the paper's Table I in simulation, the ``play`` approach with
each of the three kick controllers over randomised trials (:func:`designer.sim.compare.compare`,
the ``kick-designer compare`` command's function), run in a worker thread within one of the
server's compute slots and the compare work bound, cancelable, shown as a table beside the
paper's figures, the Figure 8 box plot of the ball distances (m) and Figure 6 (the shipped
preview kick's planned COM and ZMP, x and y in m over s, across the switches walk → preview
sub-controller → walk: :func:`designer.sim.compare.figure6_of`, what ``compare --plot`` writes
beside Figure 8)."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
import viser

from designer.sim.compare import (
    CONTROLLERS,
    LABELS,
    PAPER,
    Comparison,
    compare,
    compare_seconds,
    figure6_of,
    figure8_png,
    shipped_kicks,
)
from designer.sim.play import check_trials

from ..background import PanelRun, Progress, RunPanel, png_to_array
from ..common import add_markdown
from ..contract import TabApi
from ..markdown import Markdown, join, md

DEFAULT_TRIALS = 5
MAX_PANEL_TRIALS = 20


def table_markdown(result: Comparison) -> Markdown:
    """Table I as markdown, one column per controller (narrow enough for the panel): its kick,
    falls and mean ± std distance (m), start and total time (s) over its trials (the mean
    alone for one trial), then the paper's means."""

    def ms(x: object, digits: int = 2) -> str:
        if not isinstance(x, dict) or x.get("mean") is None:
            return "n/a"
        if x.get("n") == 1 or result.trials == 1:  # one trial: no spread to show
            return f"{x['mean']:.{digits}f}"
        return f"{x['mean']:.{digits}f} ± {x['std']:.{digits}f}"

    lines = [
        md(
            "**Compare** ({}: {} randomised trial(s) per controller, seed {}, ball {:g} m ahead "
            "within ±30°)",
            result.robot,
            result.trials,
            result.seed,
            result.approach_m,
        ),
        Markdown(""),
        md("| | {} | {} | {} |", *(Markdown(LABELS[c]) for c in CONTROLLERS)),
        Markdown("|:--|--:|--:|--:|"),
    ]
    summaries = [result.summary(c) for c in CONTROLLERS]
    rows: list[tuple[str, list[str]]] = [
        ("kick", [str(result.kicks[c]) for c in CONTROLLERS]),
        ("falls", [f"{s['falls']}/{s['trials']}" for s in summaries]),
        ("distance m", [ms(s["distance_m"]) for s in summaries]),
        ("start s", [ms(s["start_time_s"]) for s in summaries]),
        ("total s", [ms(s["total_time_s"]) for s in summaries]),
        ("paper: distance m", [f"{PAPER[c]['distance_m']:.2f}" for c in CONTROLLERS]),
        ("paper: start s", [f"{PAPER[c]['start_time_s']:.2f}" for c in CONTROLLERS]),
        ("paper: total s", [f"{PAPER[c]['total_time_s']:.2f}" for c in CONTROLLERS]),
    ]
    lines += [md("| {} | {} | {} | {} |", name, *values) for name, values in rows]
    return join("\n", lines)


@dataclass(frozen=True)
class CompareHandles:
    trials: viser.GuiNumberHandle[int]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    result: viser.GuiMarkdownHandle
    image: viser.GuiImageHandle
    figure6: viser.GuiImageHandle


class ComparePanel(RunPanel):
    """The compare run of one tab: its worker thread, cancel event and last comparison."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.result: Comparison | None = None
        self.png: bytes | None = None  # the last Figure 8, as shown
        self.png6: bytes | None = None  # the last Figure 6, as shown
        gui = tab.client.gui
        with gui.add_folder("Compare", expand_by_default=False):
            self.h = CompareHandles(
                trials=gui.add_number(
                    "Trials per controller",
                    initial_value=DEFAULT_TRIALS,
                    min=1,
                    max=MAX_PANEL_TRIALS,
                    step=1,
                ),
                run=gui.add_button("Compare", icon=viser.Icon.SCALE),
                cancel=gui.add_button("Cancel compare", visible=False, color="red"),
                progress=gui.add_progress_bar(0.0, visible=False, animated=True),
                result=add_markdown(gui),
                image=gui.add_image(np.zeros((1, 1, 3), np.uint8), format="png", visible=False),
                figure6=gui.add_image(np.zeros((1, 1, 3), np.uint8), format="png", visible=False),
            )
        h = self.h
        self.job: PanelRun[Comparison] = PanelRun(
            tab, "compare", h.run, h.cancel, h.progress, h.result, h.image
        )
        self.h.run.on_click(tab.guard(lambda _: self.start()))
        self.h.cancel.on_click(tab.guard(lambda _: self.cancel()))

    def forget(self) -> None:
        """Drop the last comparison (another robot was opened: it compared that robot's
        shipped kicks, whichever kick is open)."""
        self.job.clear()
        self.result = self.png = self.png6 = None
        self.h.figure6.visible = False

    def start(self) -> None:
        """Compare the tab robot's three shipped kicks over the chosen trials in a worker
        thread (refused, with the reason, when the robot lacks one of them, the trials are
        out of 1–20 or beyond the work bound, or every compute slot is busy)."""
        tab = self.tab
        if self.running() or tab.closed.is_set():
            tab.say("a compare run is already going")
            return
        robot = tab.session.robot
        trials = int(self.h.trials.value)
        if not 1 <= trials <= MAX_PANEL_TRIALS:
            tab.say(f"trials {trials}: must be 1 to {MAX_PANEL_TRIALS}", True)
            return
        check_trials(trials)
        kicks = shipped_kicks(robot)  # CompareError naming a missing file
        compare_seconds(kicks, trials)  # WorkLimitError
        preview_kick = kicks["preview"]
        figure6: list[bytes] = []

        def compute(
            progress: Progress, cancel: threading.Event, plot: bool
        ) -> tuple[Comparison, bytes | None]:
            result = compare(
                robot,
                trials,
                seed=0,
                jobs=1,  # one compute slot: one play at a time, in this process
                progress=progress,
                cancel=cancel,  # set by Cancel, and when the tab closes
            )
            if plot:  # Figure 6 needs no simulator: the hybrid controller's own plan
                figure6.append(figure6_of(robot, preview_kick))
            return result, figure8_png(result) if plot else None

        def finish(result: Comparison, png: bytes | None) -> Markdown:
            self.result, self.png = result, png
            self.png6 = figure6[0] if figure6 else None
            if self.png6 is not None:
                self.h.figure6.image = png_to_array(self.png6)
                self.h.figure6.visible = True
            if self.png6 is None:
                return table_markdown(result)
            return md(
                "{}\n\n*Below: Figure 8, the ball distances; then Figure 6, the preview kick's "
                "COM and ZMP across the switches walk → preview sub-controller → walk.*",
                table_markdown(result),
            )

        self.job.start(trials * len(CONTROLLERS), "plays", compute, finish, "no Figure 8")
