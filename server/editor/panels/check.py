"""The Check tab: the validation report (errors, warnings, COM and ZMP margins) and one button
per problem that selects its element (the timeline moves to the element's end)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import viser

from designer.validate.report import Report

from ..common import add_markdown, assign, count, set_markdown, short
from ..contract import TabApi
from ..markdown import Markdown, code, join, md

MAX_PROBLEM_BUTTONS = 16


def report_markdown(report: Report) -> Markdown:
    """The Check tab's text of a validation ``report``: the verdict with its error and warning
    counts, the COM and ZMP margins (mm), each its own paragraph, then one list item a
    problem (its severity, the field it names, its message)."""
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
    return join("\n\n", paragraphs)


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

    def _problem_click(self, i: int) -> Callable[[Any], None]:
        def cb(_: Any) -> None:
            tab = self.tab
            element = self._elements[i]
            if element is not None and element < len(tab.session.kick.elements):
                tab.select(element)

        return cb

    def refresh(self) -> None:
        """Validate (cached by the session) and show the report, the table's problem counts and
        the header's state."""
        tab = self.tab
        report = tab.session.preview(validate=True).report
        assert report is not None
        items = [*report.errors, *report.warnings]
        with tab.client.atomic():
            set_markdown(self.h.report, report_markdown(report))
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
