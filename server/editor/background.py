"""A panel's background run (the Simulate tab's simulation, trial playback and video, its
Robustness and Compare views): one worker thread within one of the server's compute slots,
cancelable, driving the panel's run and cancel buttons, its progress bar (per cent of ``total``
units), its markdown result and its figure (a PNG; panels without one pass no image). The
worker writes the progress, the result and the figure under the tab's lock, as every callback
does."""

from __future__ import annotations

import importlib.util
import threading
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import numpy as np
import viser

from designer.errors import CancelledError, KickDesignerError

from .common import LOG, set_markdown, short
from .contract import TabApi
from .markdown import EMPTY, Markdown, md

T = TypeVar("T")

Progress = Callable[[int], None]
"""Called with the units (runs, plays) just finished."""

Compute = Callable[[Progress, threading.Event, bool], tuple[T, bytes | None]]
"""The work, in the worker thread: ``(progress, cancel, plot)`` → the result and its figure (PNG
bytes; ``plot`` False when matplotlib, the ``plot`` extra, is missing: then None)."""


def png_to_array(png: bytes) -> np.ndarray:
    """An (h, w, 3 or 4) uint8 image from PNG bytes (imageio, viser's own dependency)."""
    import imageio.v3 as iio

    return np.asarray(iio.imread(png, extension=".png"))


class PanelRun(Generic[T]):
    """One panel's worker thread, its cancel event, and the handles it drives."""

    def __init__(
        self,
        tab: TabApi,
        name: str,
        run: viser.GuiButtonHandle,
        cancel: viser.GuiButtonHandle,
        progress: Any,  # viser.GuiProgressBarHandle (not exported by viser)
        result: viser.GuiMarkdownHandle,
        image: viser.GuiImageHandle | None,
        also: tuple[viser.GuiButtonHandle, ...] = (),
    ) -> None:
        self.tab, self.name = tab, name
        self.run, self.cancel_button = run, cancel
        self.progress, self.result, self.image = progress, result, image
        self.also = also  # further buttons disabled while a run goes (other uses of the run)
        self.thread: threading.Thread | None = None
        self.cancel_event = threading.Event()
        self.generation = 0
        """Bumped by :meth:`clear`: a run started before finishes without showing anything."""

    def running(self) -> bool:
        return self.thread is not None and self.thread.is_alive()

    def cancel(self) -> None:
        """Start no further unit of the run (the running one finishes)."""
        self.cancel_event.set()
        if self.running():
            set_markdown(self.result, md("cancelling…"))

    def clear(self) -> None:
        """Forget the run's result (another kick was opened): a running run is cancelled and
        shows nothing when it ends; the result text and figure are emptied."""
        self.cancel_event.set()
        self.generation += 1
        set_markdown(self.result, EMPTY)
        if self.image is not None:
            self.image.visible = False

    def start(
        self,
        total: int,
        noun: str,
        compute: Compute[T],
        finish: Callable[[T, bytes | None], Markdown],
        no_figure: str,
    ) -> bool:
        """Run ``compute`` (``total`` units of ``noun``) in a worker thread holding one compute
        slot; ``finish`` (under the tab's lock) keeps the result and gives the markdown shown,
        followed by ``no_figure`` when there is no figure. False, with the reason said, when a
        run is going or every compute slot is busy."""
        if not self._claim_slot():
            return False
        self.cancel_event = cancel = threading.Event()
        generation = self.generation
        progress = self._progress(total, generation)
        self._show_running(total, noun)
        plot = importlib.util.find_spec("matplotlib") is not None and self.image is not None

        def work() -> None:
            try:
                result, png = compute(progress, cancel, plot)
                image = None if png is None else png_to_array(png)
            except Exception as exc:  # shown in the panel: the tab goes on either way
                self._show(generation, self._failure(exc))
                return
            finally:
                self.tab.ctx.jobs.release()
            with self.tab.lock:
                if generation == self.generation:  # else cleared: another kick is open
                    self._show_figure(image, no_figure, finish(result, png))
                self._idle()

        self.thread = threading.Thread(target=work, daemon=True)
        self.thread.start()
        return True

    def _claim_slot(self) -> bool:
        """Take one of the shared compute slots for a new run, or say why not."""
        tab = self.tab
        if self.running() or tab.closed.is_set():
            tab.say(f"a {self.name} run is already going")
            return False
        jobs = tab.ctx.jobs
        if not jobs.try_acquire():
            tab.say(
                f"all {jobs.slots} compute slots are busy (other tabs or API clients): "
                "try again in a moment",
                True,
            )
            return False
        return True

    def _progress(self, total: int, generation: int) -> Callable[[int], None]:
        """The worker's progress callback: ``k`` more units done, shown on the bar under the
        tab's lock while the run is still the panel's."""
        done = 0

        def progress(k: int) -> None:
            nonlocal done
            with self.tab.lock:
                done += k
                if generation == self.generation:
                    self.progress.value = float(np.clip(100.0 * done / max(total, 1), 0, 100))

        return progress

    def _show_running(self, total: int, noun: str) -> None:
        self.progress.value = 0.0
        self.progress.visible = True
        for button in (self.run, *self.also):
            button.disabled = True
        self.cancel_button.visible = True
        set_markdown(self.result, md("running {} {}…", total, noun))

    def _failure(self, exc: Exception) -> Markdown:
        """What the panel says of a run that raised ``exc``."""
        if isinstance(exc, CancelledError):
            return md("**{} cancelled:** {}", self.name, exc)
        if isinstance(exc, KickDesignerError):
            return md("**{} failed:** {}", self.name, short(str(exc), 300))
        LOG.exception("the %s run failed", self.name)  # not the designer's own error: a bug
        return md("**{} failed:** {} (in the server's log)", self.name, type(exc).__name__)

    def _show(self, generation: int, text: Markdown) -> None:
        """Show ``text`` as the result of run ``generation`` (unless cleared since) and
        end the run's display."""
        with self.tab.lock:
            if generation == self.generation:
                set_markdown(self.result, text)
            self._idle()

    def _show_figure(self, image: Any, no_figure: str, text: Markdown) -> None:
        """Show the result ``text`` and the run's figure (``image``, an array or None), or
        say why there is none. Under the tab's lock."""
        if self.image is not None and image is None:
            text = md("{}\n\n({}: matplotlib, the `plot` extra, is not installed)", text, no_figure)
        elif self.image is not None:
            self.image.image = image
            self.image.visible = True
        set_markdown(self.result, text)

    def _idle(self) -> None:
        for button in (self.run, *self.also):
            button.disabled = False
        self.cancel_button.visible = False
        self.progress.visible = False


class RunPanel:
    """A panel whose work runs in one :class:`PanelRun` (``job``): the tab asks it, as it
    asks every such panel, for the run's thread, whether it runs, and to cancel it."""

    job: PanelRun[Any]

    @property
    def thread(self) -> threading.Thread | None:
        """The run's worker thread (None before the first run)."""
        return self.job.thread

    def running(self) -> bool:
        return self.job.running()

    def cancel(self) -> None:
        """Start no further unit of the run (the running one finishes)."""
        self.job.cancel()

    def forget(self) -> None:
        """Drop the result (what it was computed on is no longer open): see
        :meth:`PanelRun.clear`."""
        self.job.clear()
