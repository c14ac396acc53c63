"""The Check tab's report text (server/editor/panels/check.py)."""

from __future__ import annotations

from designer.errors import Problem
from designer.validate.report import Report
from server.editor.markdown import text
from server.editor.panels.check import report_markdown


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
