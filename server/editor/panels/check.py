"""The Check tab: the validation report (errors, warnings, COM and ZMP margins) and one button
per problem that selects its element (the timeline moves to the element's end).

An edit's report is shown at once without the search of each joint-speed error's least fixing
duration (a few generations each: seconds on a robot whose leg IK is numeric); that search runs
next in a worker thread holding one compute slot, and its report replaces the first while the
kick is still the one edited. A newer kick cancels it."""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import viser

from designer.errors import CancelledError
from designer.kick.io import Kick
from designer.motion.trajectory import Trajectory
from designer.validate.report import Report, validate_kick

from ..common import LOG, add_markdown, assign, count, set_markdown, short
from ..contract import TabApi
from ..markdown import Markdown, code, join, md

MAX_PROBLEM_BUTTONS = 16


SEARCHING = "searching the least duration that fixes {}…"
BUSY = (
    "the least duration that fixes {} is not searched: every compute slot is busy (edit again"
    " to retry)"
)


def report_markdown(report: Report, note: str | None = None) -> Markdown:
    """The Check tab's text of a validation ``report``: the verdict with its error and warning
    counts, the COM and ZMP margins (mm), each its own paragraph, then one list item a
    problem (its severity, the field it names, its message), then ``note`` in italics."""
    if report.ok and not report.warnings:
        verdict = md("**valid**, no warnings")
    else:
        verdict = md(
            "**{}**: {}, {}",
            "valid" if report.ok else "INVALID",
            count(len(report.errors), "error"),
            count(len(report.warnings), "warning"),
        )
    paragraphs = [verdict]
    margins = [
        md("{} margin min {:.1f} mm", what, value * 1000)
        for what, value in (("COM", report.com_margin_min_m), ("ZMP", report.zmp_margin_min_m))
        if value is not None
    ]
    if margins:
        paragraphs.append(join(", ", margins))
    problems = [
        md(
            "- **{}** {}: {}",
            "error" if p.severity == "error" else "warning",
            code(p.path or "(kick)"),
            p.message,
        )
        for p in [*report.errors, *report.warnings]
    ]
    if problems:
        paragraphs.append(join("\n", problems))
    if note:
        paragraphs.append(md("_{}_", note))
    return join("\n\n", paragraphs)


@dataclass(frozen=True)
class Search:
    """A running search of a kick's least fixing durations: the ``kick`` and its ``cancel``."""

    kick: Kick
    cancel: threading.Event
    thread: threading.Thread


@dataclass(frozen=True)
class CheckHandles:
    report: viser.GuiMarkdownHandle
    problems: tuple[viser.GuiButtonHandle, ...]


class Check:
    """Validates the session's kick and shows the report."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        self.h = CheckHandles(
            report=add_markdown(gui),
            problems=tuple(
                gui.add_button(f"problem {i}", visible=False) for i in range(MAX_PROBLEM_BUTTONS)
            ),
        )
        for i, b in enumerate(self.h.problems):
            b.on_click(tab.guard(self._problem_click(i)))
        self._elements: list[int | None] = [None] * MAX_PROBLEM_BUTTONS
        self.search: Search | None = None
        """The last search started (its thread may have ended)."""
        self._refused = False  # a search found every slot busy: retried when one of ours ends

    def _problem_click(self, i: int) -> Callable[[Any], None]:
        def cb(_: Any) -> None:
            tab = self.tab
            element = self._elements[i]
            if element is not None and element < len(tab.session.kick.elements):
                tab.select(element)

        return cb

    def refresh(self) -> None:
        """Validate (cached by the session) and show the report, the table's problem counts and
        the header's state; a report whose least durations are unsearched starts their
        search."""
        tab = self.tab
        preview = tab.session.preview(validate=True)
        report = preview.report
        assert report is not None
        note = None
        if report.unsearched:
            note = self._search(preview.kick, preview.traj)
            note = note and note.format(count(report.unsearched, "joint-speed error"))
        items = [*report.errors, *report.warnings]
        with tab.client.atomic():
            set_markdown(self.h.report, report_markdown(report, note))
            for i, b in enumerate(self.h.problems):
                if i < len(items):
                    p = items[i]
                    mark = "[error]" if p.severity == "error" else "[warning]"
                    where = f"E{p.element}" if p.element is not None else "kick"
                    label = short(f"{mark} {where} · {p.path}: {p.message}", 60)
                    assign(b, label=label, hint=p.message, visible=True)
                    self._elements[i] = p.element
                else:
                    assign(b, visible=False)
            tab.validated(report)  # the table, the fields, the header and the plots show it

    def _search(self, kick: Kick, traj: Trajectory) -> str | None:
        """Search ``kick``'s least fixing durations in a worker thread holding a compute slot
        (the search of an earlier kick cancelled). What the report says of it: ``SEARCHING``
        while it runs, ``BUSY`` when every slot is busy, None when it ended without a report
        (it failed: in the log). Under the tab's lock."""
        tab, running = self.tab, self.search
        if running is not None and running.kick is kick and not running.cancel.is_set():
            return SEARCHING if running.thread.is_alive() else None
        if running is not None:
            running.cancel.set()
        jobs = tab.ctx.jobs
        self._refused = not jobs.try_acquire()
        if self._refused:
            return BUSY
        robot, cancel = tab.session.robot, threading.Event()

        def work() -> None:
            report = None
            try:
                report = validate_kick(kick, robot, traj, cancel=cancel)
            except CancelledError:
                pass
            except Exception:  # the first report stays: the tab goes on
                LOG.exception("the least-duration search failed")
            finally:
                jobs.release()
            with tab.lock:
                if tab.closed.is_set():
                    return
                kept = (
                    report is not None
                    and not cancel.is_set()
                    and tab.session.searched(kick, report)
                )
                if kept or self._refused:
                    self._refused = False
                    self.refresh()  # the searched report, or the search a busy slot refused

        thread = threading.Thread(target=work, name="least-duration search", daemon=True)
        self.search = Search(kick, cancel, thread)
        thread.start()
        return SEARCHING

    def cancel(self) -> None:
        """Stop a running search at its next candidate (the tab closes)."""
        if self.search is not None:
            self.search.cancel.set()
