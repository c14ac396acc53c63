"""The Check tab (server/editor/panels/check.py): its report text; in a real editor tab (a
websocket client, no browser), the least-duration search that completes an edit's report in
the background."""

from __future__ import annotations

from designer.errors import Problem
from designer.validate.report import Report, validate_kick
from designer.validate.trajectory_checks import UNSEARCHED_FIX
from server.editor.markdown import text
from server.editor.panels.check import BUSY, SEARCHING, report_markdown
from server.editor.tab import EditorTab

from ....conftest import wait_for
from .test_simulate import front_tab as front_tab


def test_the_verdict_the_margins_and_the_problems_are_separate_paragraphs() -> None:
    """Markdown joins lines of one paragraph: the verdict and the margins used to read "valid,
    no warnings COM margin min ..." on one line."""
    clean = report_markdown(Report(com_margin_min_m=0.0295, zmp_margin_min_m=0.003))
    assert clean.split("\n\n") == [
        "**valid**, no warnings",
        "COM margin min 29.5 mm, ZMP margin min 3.0 mm",
    ]
    report = Report(
        errors=[Problem("elements[2].right_foot.x", "0.3 m: beyond the leg's reach", element=2)],
        warnings=[Problem("", "a warning about the whole kick", severity="warning")],
        com_margin_min_m=-0.001,
    )
    verdict, margins, problems = report_markdown(report).split("\n\n")
    assert verdict == "**INVALID**: 1 error, 1 warning"
    assert margins == "COM margin min -1.0 mm"
    assert problems.split("\n") == [
        "- **error** `elements[2].right_foot.x`: " + text("0.3 m: beyond the leg's reach"),
        "- **warning** `(kick)`: a warning about the whole kick",
    ]


def _searched(tab: EditorTab) -> bool:
    with tab.lock:
        search = tab.check.search
        return search is not None and not search.thread.is_alive()


def test_an_edit_shows_its_report_at_once_and_the_searched_fixes_after(
    front_tab: EditorTab,
) -> None:
    """An edit that makes joints too fast is reported without waiting for the search of each
    fix's least duration, which says it runs; its report then replaces the first, the same as
    the command line's (``validate_kick`` with the search), and the note goes."""
    t = front_tab
    with t.lock:
        t.session.set_field(0, "duration", 0.1)
        t.refresh()
        first = t.session.preview().report
        assert first is not None and first.unsearched == 8
        speed = [p.message for p in first.errors if "no-load" in p.message]
        assert speed and all(m.endswith(UNSEARCHED_FIX) for m in speed)
        shown = t.check.h.report.content
        assert text(UNSEARCHED_FIX) in shown and text(speed[0]) in shown
        assert text(SEARCHING.format("8 joint-speed errors")) in shown
        kick, robot = t.session.kick, t.session.robot
    wait_for(lambda: _searched(t), "the search")
    with t.lock:
        report = t.session.preview().report
        assert report == validate_kick(kick, robot) and report.unsearched == 0
        shown = t.check.h.report.content
        assert text("from 0.1 s to at least 0.118 s, or shorten the motion") in shown
        assert text(SEARCHING.format("")[:20]) not in shown
        assert t.ctx.jobs.running == 0  # the slot is given back


def test_a_newer_kick_cancels_the_search_and_a_busy_server_says_so(front_tab: EditorTab) -> None:
    """A second edit cancels the first edit's search and searches its own; with every compute
    slot taken the report says its fixes are not searched, and an edit after the slots are
    free searches them."""
    t = front_tab
    with t.lock:
        t.session.set_field(0, "duration", 0.1)
        t.refresh()
        first = t.check.search
        t.session.set_field(6, "duration", 0.1)
        t.refresh()
        assert first is not None and first.cancel.is_set() and t.check.search is not first
        kick = t.session.kick
    wait_for(lambda: _searched(t) and not first.thread.is_alive(), "the searches")
    with t.lock:
        report = t.session.preview().report
        assert report == validate_kick(kick, t.session.robot)
        taken = 0
        while t.ctx.jobs.try_acquire():
            taken += 1
        try:
            t.session.set_field(6, "duration", 0.11)
            t.refresh()
            shown = t.check.h.report.content
            assert text(BUSY.format("8 joint-speed errors")) in shown
            assert text(UNSEARCHED_FIX) in shown
        finally:
            for _ in range(taken):
                t.ctx.jobs.release()
        t.session.set_field(6, "duration", 0.12)
        t.refresh()
    wait_for(lambda: _searched(t), "the search")
    with t.lock:
        assert text("from 0.12 s to at least") in t.check.h.report.content
