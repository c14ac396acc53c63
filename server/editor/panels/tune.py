"""The Simulate tab's Tune view: an Optuna study of the kick (:mod:`designer.tools.study`, the
``kick-designer tune`` command's functions) over the knobs and objectives picked, run in a
worker thread within one of the server's compute slots, bound by the simulation work limit,
cancelable; its progress, its Pareto front (a scatter plot of two objectives, the kick it
started from marked) and a point of it loaded as an unsaved, undoable edit. Studies live in the
kick library's ``.studies.db``, so ``kick-designer tune --list`` and optuna-dashboard see them."""

from __future__ import annotations

import hashlib
import json
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
import viser

from designer.errors import KickDesignerError
from designer.kick.io import Kick
from designer.limits import check_simulation
from designer.sim.play import play_seconds
from designer.tools.knobs import check_knobs, default_knobs, parse_knob
from designer.tools.objectives import parse_objectives
from designer.tools.study import (
    STUDIES_FILE,
    StudySpec,
    open_storage,
    open_study,
    pareto,
    run_study,
    storage_url,
    summary,
    trial_kick,
)
from designer.tools.study_plot import front_png

from ..background import PanelRun, Progress, RunPanel
from ..common import add_markdown
from ..contract import TabApi
from ..markdown import Markdown, md

OBJECTIVE_SETS = ("score", "distance,falls", "distance,total_time", "trial_distance,falls")
CANDIDATES = ("4", "8", "16")
TRIALS = ("0", "1", "2")
BATCH = 4
NO_POINT = "(run a study first)"


@dataclass(frozen=True)
class TuneOutcome:
    """A finished run: the study's summary (``tune --show``'s document) and its Pareto front's
    kicks, in the order of ``summary["pareto"]``."""

    summary: dict[str, Any]
    kicks: tuple[Kick, ...]


@dataclass(frozen=True)
class TuneHandles:
    objectives: viser.GuiDropdownHandle[str]
    knobs: viser.GuiTextHandle
    candidates: viser.GuiDropdownHandle[str]
    trials: viser.GuiDropdownHandle[str]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    result: viser.GuiMarkdownHandle
    image: viser.GuiImageHandle
    point: viser.GuiDropdownHandle[str]
    load: viser.GuiButtonHandle


def point_label(point: dict[str, Any]) -> str:
    """``candidate 7: distance 1.52, falls 0``: a Pareto point as the dropdown shows it."""
    values = ", ".join(f"{n} {v:.3g}" for n, v in point["values"].items())
    return f"candidate {point['candidate']}: {values}"


def summary_markdown(doc: dict[str, Any]) -> Markdown:
    """The study's counts and its Pareto front."""
    lines = [
        md(
            "**Tune** study `{}`: {} candidates ({} pruned, {} invalid), {} simulations,"
            " {} saved by pruning",
            doc["study"],
            doc["candidates"],
            doc["pruned"],
            doc["invalid"],
            doc["simulations"],
            doc["simulations_saved"],
        ),
        *(md("- {}", point_label(p)) for p in doc["pareto"]),
    ]
    return Markdown("\n".join(lines))


class TunePanel(RunPanel):
    """The tune run of one tab: its worker thread, cancel event and last outcome."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.outcome: TuneOutcome | None = None
        gui = tab.client.gui
        with gui.add_folder("Tune", expand_by_default=False):
            self.h = TuneHandles(
                objectives=gui.add_dropdown("Objectives", OBJECTIVE_SETS),
                knobs=gui.add_text("Knobs", initial_value="", hint="PATH=LOW:HIGH; … (default)"),
                candidates=gui.add_dropdown("Candidates", CANDIDATES, initial_value="8"),
                trials=gui.add_dropdown("Trials", TRIALS, initial_value="1"),
                run=gui.add_button("Tune", icon=viser.Icon.ADJUSTMENTS),
                cancel=gui.add_button("Cancel tune", visible=False, color="red"),
                progress=gui.add_progress_bar(0.0, visible=False, animated=True),
                result=add_markdown(gui),
                image=gui.add_image(np.zeros((1, 1, 3), np.uint8), format="png", visible=False),
                point=gui.add_dropdown("Pareto point", (NO_POINT,)),
                load=gui.add_button("Load point", disabled=True),
            )
        h = self.h
        self.job: PanelRun[TuneOutcome] = PanelRun(
            tab, "tune", h.run, h.cancel, h.progress, h.result, h.image, also=(h.load,)
        )
        h.run.on_click(tab.guard(lambda _: self.start()))
        h.cancel.on_click(tab.guard(lambda _: self.cancel()))
        h.load.on_click(tab.guard(lambda _: self.load()))

    def forget(self) -> None:
        """Drop the last outcome (another kick was opened)."""
        self.job.clear()
        self.outcome = None
        self.h.point.options = (NO_POINT,)
        self.h.load.disabled = True

    def spec(self) -> StudySpec:
        """The study the panel's inputs ask for on the kick being edited (a
        :class:`~designer.errors.TuneError` naming a bad knob or objective, a
        :class:`~designer.errors.WorkLimitError` for work beyond the simulation limit)."""
        kick = self.tab.session.kick
        texts = [t.strip() for t in self.h.knobs.value.split(";") if t.strip()]
        knobs = tuple(parse_knob(kick, t) for t in texts) or default_knobs(kick)
        check_knobs(kick, knobs)
        objectives = parse_objectives(self.h.objectives.value, kick.type)
        trials = int(self.h.trials.value)
        runs = int(self.h.candidates.value) * (trials + 1)
        seconds = kick.duration if kick.type == "stationary" else play_seconds(kick)
        check_simulation(seconds, runs, "candidates")
        return StudySpec(kick, knobs, objectives, trials, "trials")

    def start(self) -> None:
        """Run the study on the kick in a worker thread (refused, with the reason, when the kick
        is invalid, an input is bad, or every compute slot is busy)."""
        tab = self.tab
        if self.running() or tab.closed.is_set():
            tab.say("a tune run is already going")
            return
        report = tab.session.preview().report
        if report is not None and not report.ok:
            tab.say("the kick is invalid: fix the errors in Check before tuning", True)
            return
        try:
            spec = self.spec()
        except KickDesignerError as exc:  # a bad knob or objective, or too much work
            tab.say(str(exc), True)
            return
        robot, candidates = tab.session.robot, int(self.h.candidates.value)
        url = storage_url(str(tab.ctx.store.root / STUDIES_FILE), tab.ctx.store.root)
        digest = hashlib.sha1(json.dumps(spec.attrs(), sort_keys=True).encode()).hexdigest()
        name = f"editor/{robot.id}/{spec.kick.name}/{digest[:10]}"
        sampler = "tpe" if len(spec.objectives) == 1 else "nsga2"

        def compute(
            progress: Progress, cancel: threading.Event, plot: bool
        ) -> tuple[TuneOutcome, bytes | None]:
            storage = open_storage(url)
            study = open_study(storage, name, spec, sampler, batch=BATCH)
            run_study(study, storage, robot, candidates, BATCH, None, 1, progress, cancel)
            front = tuple(trial_kick(study, t) for t in pareto(study))
            return TuneOutcome(summary(study), front), front_png(study) if plot else None

        def finish(outcome: TuneOutcome, png: bytes | None) -> Markdown:
            self.outcome = outcome
            labels = tuple(point_label(p) for p in outcome.summary["pareto"]) or (NO_POINT,)
            self.h.point.options = labels
            self.h.point.value = labels[0]
            return summary_markdown(outcome.summary)

        self.job.start(candidates, "candidates", compute, finish, "no Pareto plot")

    def load(self) -> None:
        """Make the Pareto point chosen the kick being edited (unsaved; Undo takes it back)."""
        outcome = self.outcome
        labels = [point_label(p) for p in outcome.summary["pareto"]] if outcome else []
        if outcome is None or self.h.point.value not in labels:
            self.tab.say("run a study first: no Pareto point to load", True)
            return
        self.tab.session.set_kick(outcome.kicks[labels.index(self.h.point.value)])
        self.tab.refresh()
        self.tab.say(f"loaded {self.h.point.value} (unsaved; Undo takes it back)")
