"""The Simulate tab: simulate the kick in MuJoCo (and randomised trials) in a worker thread,
within the server's compute slots and work limits, then play the simulated robot and ball back
beside the preview. A walk-kick file is played as ``kick-designer play`` plays it
(:func:`designer.sim.play.play`: from 0.5 m before the ball, walk to it, align, kick inside the
walk; randomised trials with Trials > 1) and its figures shown."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import viser

from designer.errors import KickDesignerError
from designer.limits import check_simulation
from designer.playable import check_playable
from designer.sim.play import (
    PLAY_SECONDS,
    PlayResult,
    check_play_kick,
    play,
    play_trials,
    summarize,
)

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
        if kick.is_walk_kick:
            self._start_play(trials, seed)
            return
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

    def _start_play(self, trials: int, seed: int) -> None:
        """Play the walk-kick file in MuJoCo (``play``: approach, alignment, kick) in a worker
        thread within one compute slot; ``trials`` > 1 runs that many randomised plays."""
        tab = self.tab
        h = self.h
        kick, robot = tab.session.kick, tab.session.robot
        check_play_kick(kick, robot)
        check_simulation(PLAY_SECONDS, trials, "trials")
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
        h.result.content = (
            f"playing {kick.name} ({trials} play(s)): walking to the ball 0.5 m ahead, "
            "aligning, kicking…"
        )

        def work() -> None:
            try:
                if trials == 1:
                    text = play_markdown(play(kick, robot, DEFAULT_APPROACH_M))
                else:
                    results = play_trials(kick, robot, trials, DEFAULT_APPROACH_M, seed, jobs=1)
                    text = play_trials_markdown(summarize(results), seed)
            except Exception as exc:  # shown in the panel: the tab goes on either way
                why = str(exc) if isinstance(exc, KickDesignerError) else type(exc).__name__
                text = f"**play failed:** {short(why, 300)}"
            finally:
                jobs.release()
            with tab.lock:
                h.result.content = text
                h.run.disabled = False
                h.progress.value = 100.0
                h.progress.visible = False

        self.thread = threading.Thread(target=work, daemon=True)
        self.thread.start()

    def _on_show(self, event: Any) -> None:
        if event.client is None:
            return
        self.show = bool(event.target.value) and self.outcome is not None
        self.tab.refresh(validate=False)


DEFAULT_APPROACH_M = 0.5
"""Where ``play`` puts the ball: this far ahead of the feet (the paper's approach)."""


def _fmt(value: object, unit: str, digits: int = 2) -> str:
    return f"{value:.{digits}f} {unit}" if isinstance(value, float) else "—"


def play_markdown(r: PlayResult) -> str:
    """One play's figures as a designer reads them (m, deg, s)."""
    verdict = "**fell**" if r.fell else ("kicked" if r.kicked else "**never met the ball**")
    return "\n".join(
        [
            f"**Play** ({r.approach_m:.2f} m approach at {r.bearing_deg:+.0f}°): {verdict}",
            f"- ball distance: {_fmt(r.distance_m, 'm')}, direction "
            f"{_fmt(r.direction_deg, '°', 1)} from the intended",
            f"- aligned after {_fmt(r.align_time_s, 's')} of walking",
            f"- start time (aligned → foot meets ball): {_fmt(r.start_time_s, 's')}",
            f"- total time (aligned → walking after the ball): {_fmt(r.total_time_s, 's')}",
        ]
    )


def play_trials_markdown(doc: dict[str, Any], seed: int) -> str:
    """The figures of randomised plays (``summarize``'s document): mean ± std."""

    def ms(key: str, unit: str) -> str:
        st = doc[key]
        assert isinstance(st, dict)
        if st.get("mean") is None:
            return "—"
        return f"{st['mean']:.2f} ± {st['std']:.2f} {unit} (n = {st['n']})"

    return "\n".join(
        [
            f"**{doc['trials']} randomised plays** (seed {seed}): {doc['kicked']} kicked, "
            f"{doc['falls']} fell",
            f"- ball distance: {ms('distance_m', 'm')}",
            f"- direction: {ms('direction_deg', '°')}",
            f"- start time: {ms('start_time_s', 's')}",
            f"- total time: {ms('total_time_s', 's')}",
        ]
    )
