"""The Simulate tab: simulate the kick in MuJoCo (and randomised trials) in a worker thread,
within the server's compute slots and work limits, then play the simulated robot and ball back
beside the preview."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import viser

from designer.errors import KickDesignerError
from designer.playable import check_playable

from ... import simulation
from ..common import short

if TYPE_CHECKING:
    from ..tab import EditorTab


@dataclass(frozen=True)
class SimulateHandles:
    trials: viser.GuiNumberHandle[int]
    seed: viser.GuiNumberHandle[int]
    run: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    show: viser.GuiCheckboxHandle
    stale: viser.GuiMarkdownHandle
    result: viser.GuiMarkdownHandle


class Simulate:
    """The simulation of one tab: its outcome, whether it is shown, its worker thread."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        self.outcome: simulation.SimOutcome | None = None
        self.show = False
        self.thread: threading.Thread | None = None
        gui = tab.client.gui
        self.h = SimulateHandles(
            trials=gui.add_number("Trials", initial_value=1, min=1, max=20, step=1),
            seed=gui.add_number("Seed", initial_value=0, min=0, max=2**31 - 1, step=1),
            run=gui.add_button("Simulate", icon=viser.Icon.PLAYER_PLAY),
            progress=gui.add_progress_bar(0.0, visible=False, animated=True),
            show=gui.add_checkbox(
                "Show simulated robot and ball (beside the preview)", initial_value=False
            ),
            stale=gui.add_markdown(""),
            result=gui.add_markdown(""),
        )
        self.h.run.on_click(tab.guard(lambda _: self.start()))
        self.h.show.on_update(tab.guard(self._on_show))

    def forget(self) -> None:
        """Drop the outcome (another kick or robot was opened)."""
        self.outcome = None
        self.show = False

    def visible(self) -> bool:
        """True when the simulated robot is shown: asked for, and simulated on this kick."""
        o = self.outcome
        return self.show and o is not None and o.t is not None and o.kick == self.tab.session.kick

    def update(self) -> None:
        """Mark the result out of date when the kick changed since it was simulated."""
        o = self.outcome
        stale = o is not None and o.kick != self.tab.session.kick
        self.h.stale.content = (
            "**Out of date**: the kick changed since this simulation (its robot and ball are "
            "hidden); Simulate again, or Undo back to the simulated kick."
            if stale
            else ""
        )

    def start(self) -> None:
        """Start the simulation in a worker thread (refused, with the reason, when invalid,
        not playable, beyond the work limits or when every compute slot is busy)."""
        tab = self.tab
        h = self.h
        if self.thread is not None and self.thread.is_alive():
            tab.say("a simulation is already running")
            return
        report = tab.session.preview().report
        if report is not None and not report.ok:
            tab.say("the kick is invalid: fix the errors in Check before simulating", True)
            return
        kick, robot = tab.session.kick, tab.session.robot
        trials = int(h.trials.value)
        seed = int(h.seed.value)
        check_playable(kick)  # refusals are shown by the caller (tab.guard)
        simulation.check_work(kick, trials)
        jobs = tab.ctx.jobs
        if not jobs.try_acquire():
            tab.say(
                f"all {jobs.slots} compute slots are busy (other tabs or API clients): "
                "try again in a moment",
                True,
            )
            return
        h.progress.value = 0.0
        h.progress.visible = True
        h.run.disabled = True
        h.result.content = f"simulating {trials} trial(s)…"

        def progress(fraction: float) -> None:
            h.progress.value = float(np.clip(fraction * 100.0, 0, 100))

        def work() -> None:
            try:
                outcome = simulation.run(
                    kick, robot, trials=trials, seed=seed, progress=progress, cancel=tab.closed
                )
            except Exception as exc:  # shown in the panel: the tab goes on either way
                why = str(exc) if isinstance(exc, KickDesignerError) else type(exc).__name__
                with tab.lock:
                    h.result.content = f"**simulation failed:** {short(why, 300)}"
                    h.run.disabled = False
                    h.progress.visible = False
                return
            finally:
                jobs.release()
            with tab.lock:
                self.outcome = outcome
                h.result.content = simulation.markdown(outcome)
                h.run.disabled = False
                h.progress.value = 100.0
                h.progress.visible = False
                tab.ctx.store.save_result_if_unchanged(kick, outcome.summary())
                if outcome.t is not None:
                    h.show.value = True
                    self.show = True
                    tab.player.t = 0.0
                tab.refresh(validate=False)

        self.thread = threading.Thread(target=work, daemon=True)
        self.thread.start()

    def _on_show(self, event: Any) -> None:
        if event.client is None:
            return
        self.show = bool(event.target.value) and self.outcome is not None
        self.tab.refresh(validate=False)
