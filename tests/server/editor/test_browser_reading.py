"""In Chromium: reading the editor and its panels (issue 23, items 10, 11, 13, 14 and 15): a note
is cleared when it stops being true (a mirror's after its undo), the page's keys work after a
click on a panel's toggle, a one-trial simulation's verdicts are coloured words, not emoji, with
no "± 0.00", and a preview kick simulates from the Simulate tab with trials."""

from __future__ import annotations

import re
from typing import Any

import pytest

from server.editor.common import HELP_LABEL
from server.simulation import PLAY_APPROACH_M

from ...conftest import wait_for
from .test_browser import (
    PAGE_WAIT_MS,
    browser,
    designer,
    file_tab,
    kick_plots,
    locked,
    open_editor,
    open_path,
    page,
    plots_tab,
    scrub,
    set_number,
    text_field,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py

EMOJI = re.compile("[\U0001f300-\U0001faff\u2600-\u27bf]")
"""Pictographs (the coloured discs the result table used), which headless Chromium draws as
empty boxes."""


def test_a_mirror_note_clears_on_undo_and_keys_work_after_a_toggle(
    designer: Any, page: Any
) -> None:
    tab = open_editor(designer, page)
    file_tab(page)
    page.get_by_role("button", name="Mirror", exact=True).click()
    wait_for(lambda: tab.session.kick.name == "front_left", "the mirror")
    page.get_by_text("mirrored: now front_left").first.wait_for(timeout=30000)
    page.get_by_role("button", name="Undo", exact=True).click()
    wait_for(lambda: tab.session.kick.name == "front_right", "the mirror undone")
    wait_for(lambda: locked(tab, lambda: tab.last_message == ""), "the note cleared")
    page.get_by_text("mirrored: now front_left").first.wait_for(state="detached", timeout=30000)
    # a click on a toggle (Follow ball) leaves the focus on its checkbox: → still selects
    follow = page.locator(
        "xpath=//label[normalize-space()='Follow ball']/following::input[@type='checkbox'][1]"
    )
    follow.check()
    follow.uncheck()
    wait_for(lambda: not tab.player.following, "Follow ball off")
    assert page.evaluate("document.activeElement.type") == "checkbox"
    page.keyboard.press("ArrowRight")
    wait_for(lambda: tab.session.selected == 1, "→ selects the next element")
    page.keyboard.press("Space")
    wait_for(lambda: tab.player.playing, "Space plays")
    page.keyboard.press("Space")
    wait_for(lambda: not tab.player.playing, "Space pauses")


def test_one_trial_shows_words_in_colour_and_no_spread(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 1)
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the simulation", timeout=300
    )
    page.get_by_text("Simulation result").first.wait_for(timeout=30000)
    shown = page.locator("body").inner_text()
    assert not EMOJI.search(shown), EMOJI.findall(shown)
    assert "± 0.00" not in shown
    # the verdicts: a word, in its colour
    verdict = page.locator("span", has_text=re.compile(r"^(pass|near|fail)$")).first
    verdict.wait_for(timeout=30000)
    colour = verdict.evaluate("e => getComputedStyle(e).color")
    assert colour in ("rgb(43, 138, 62)", "rgb(217, 72, 15)", "rgb(201, 42, 42)"), colour


def test_a_preview_kick_simulates_from_the_simulate_tab_with_trials(
    designer: Any, page: Any
) -> None:
    """Item 14: a preview kick is played as ``play`` plays it (walk to the ball, the hybrid
    controller's kick), with randomised trials, and played back on the timeline."""
    tab = open_path(designer, page, "/kick/darwin_op/preview_front_right")
    page.get_by_text("darwin_op / preview_front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 2)
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(lambda: locked(tab, tab.sim_visible), "the play shown", timeout=600)
    o = tab.simulate.outcome
    assert o is not None and o.play_approach_m == PLAY_APPROACH_M
    assert o.trials is not None and len(o.trials) == 2
    assert o.t is not None and tab.timeline_end() == pytest.approx(float(o.t[-1]))
    assert o.result.kicked or o.result.fell  # a play's own verdict, not a stationary run's
    page.get_by_text("walk to the ball, align, the hybrid controller's kick").first.wait_for(
        timeout=30000
    )


def test_the_kick_picker_after_a_mirror_and_a_free_name_on_save(designer: Any, page: Any) -> None:
    """Item 12: after Mirror the picker still shows the stored kick being edited; Save under the
    mirrored name (taken) suggests a free one; another robot picked keeps the kick's name."""
    tab = open_editor(designer, page)
    file_tab(page)
    page.get_by_role("button", name="Mirror", exact=True).click()
    wait_for(lambda: tab.session.kick.name == "front_left", "the mirror")
    wait_for(lambda: tab.files.h.kick.value == "front_right", "the picker on the kick edited")
    page.get_by_role("button", name="Save", exact=True).last.click()
    page.get_by_text("Save as front_left_2 (free").first.wait_for(timeout=30000)
    name = text_field(page, "Name")
    wait_for(lambda: name.input_value() == "front_left_2", "the free name suggested")
    page.get_by_label("Robot", exact=True).click()
    page.get_by_role("option", name="op3", exact=True).click()
    wait_for(lambda: tab.files.h.robot.value == "op3", "op3 picked")
    wait_for(lambda: tab.files.h.kick.value == "front_left", "the kick's name kept for op3")


def test_a_walk_kicks_duration_reads_the_same_on_the_library_page_and_in_the_editor(
    designer: Any, page: Any
) -> None:
    """Item 15: the library page's duration of a walk-kick is the editor's header's."""
    page.goto(designer.url)
    row = page.locator("#robot-darwin_op tr", has_text="walk_front_right").first
    row.wait_for(timeout=30000)
    listed = row.locator("td.num").filter(has_text=re.compile(r"^\d+\.\d\d$")).first.inner_text()
    tab = open_path(designer, page, "/kick/darwin_op/walk_front_right")
    page.get_by_text("darwin_op / walk_front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    header = locked(tab, lambda: tab.header.h.status.content).replace("\\", "")
    assert f"foot, {listed} s" in header, (listed, header)
    assert "played from standing" in header


ENLARGED_JS = """() => {
  const over = document.querySelector(".mantine-Modal-body .u-over");
  if (!over) return null;
  const at = l => parseFloat(l.style.left) / over.clientWidth;
  const cursor = over.querySelector(".kd-time-cursor");
  return {
    width: over.clientWidth,
    cursor: cursor && cursor.style.display !== "none" ? at(cursor) : null,
    boundaries: Array.from(over.querySelectorAll(".kd-element-boundary")).map(at),
  };
}"""
"""JavaScript: the enlarged plot's width (px), where its cursor and element lines are drawn (a
share of its plot area's width: the plot spans the kick's time, 0 to the end)."""


def test_an_enlarged_plot_has_the_cursor_and_the_element_lines(designer: Any, page: Any) -> None:
    """Item 15: a plot enlarged (viser's Expand plot) shows the timeline's cursor and the
    element boundaries, and a click on it moves the time."""
    tab = open_editor(designer, page)
    plots_tab(page)
    end = float(tab.player.h.scrubber.max)
    scrub(page, 0.5)
    wait_for(lambda: abs(tab.player.t - 0.5 * end) < 0.05 * end, "the scrub")
    inline = float(kick_plots(page, "c.over.clientWidth")[0])
    plot = page.locator(".uplot-container").first
    plot.hover()
    plot.locator("button").first.click()  # viser's Expand plot, shown on hover
    traj = tab.session.preview(validate=False).traj
    shares = [float(b) / end for b in traj.boundaries]

    def drawn() -> bool:
        shown = page.evaluate(ENLARGED_JS)
        return (
            shown is not None
            and shown["cursor"] is not None
            and abs(shown["cursor"] - tab.player.t / end) < 0.01
            and len(shown["boundaries"]) == len(shares)
            and all(abs(a - b) < 0.01 for a, b in zip(shown["boundaries"], shares, strict=True))
        )

    wait_for(
        drawn,
        "the cursor and element lines on the enlarged plot",
        state=lambda: f"{page.evaluate(ENLARGED_JS)} t {tab.player.t / end} {shares}",
    )
    assert page.evaluate(ENLARGED_JS)["width"] > 1.5 * inline
    box = page.locator(".mantine-Modal-body .u-over").bounding_box()
    assert box is not None
    page.mouse.click(box["x"] + 0.25 * box["width"], box["y"] + box["height"] / 2)
    wait_for(lambda: abs(tab.player.t - 0.25 * end) < 0.02 * end, "the click's time")


def test_the_simulate_tabs_help_is_folded_behind_a_question_mark(designer: Any, page: Any) -> None:
    """Item 15: the Simulate tab's legend of the verdicts is folded away until its "?" is
    clicked (as the element table's)."""
    open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).wait_for(timeout=30000)
    legend = page.get_by_text("Bars: no fall")
    assert not legend.first.is_visible()
    fold = page.locator(f"text='{HELP_LABEL}'").filter(visible=True)
    assert fold.count() == 1  # the Simulate tab's own, the others' in their hidden tabs
    fold.first.click()
    legend.first.wait_for(state="visible", timeout=30000)


def test_the_kick_picker_after_a_retarget_and_a_free_name_on_save(designer: Any, page: Any) -> None:
    """Item 12: after Retarget the picker shows the robot and the name of the kick being
    edited, and Save (op3 has a front_right) suggests a free name."""
    tab = open_editor(designer, page)
    file_tab(page)
    pick = page.get_by_label("To robot", exact=True)
    pick.click()
    page.get_by_role("option", name="op3", exact=True).click()
    page.get_by_role("button", name="Retarget", exact=True).click()
    wait_for(lambda: locked(tab, lambda: tab.session.robot.id == "op3"), "the retarget")
    wait_for(
        lambda: (tab.files.h.robot.value, tab.files.h.kick.value) == ("op3", "front_right"),
        "the picker on the kick edited",
    )
    page.get_by_role("button", name="Save", exact=True).last.click()
    page.get_by_text("Save as front_right_2 (free").first.wait_for(timeout=30000)
    name = text_field(page, "Name")
    wait_for(lambda: name.input_value() == "front_right_2", "the free name suggested")
