"""In Chromium: reading the editor (issue 23, items 10, 11, 13 and 15): a note is cleared when it
stops being true (a mirror's after its undo), the page's keys work after a click on a panel's
toggle, and a one-trial simulation's verdicts are coloured words, not emoji, with no "± 0.00"."""

from __future__ import annotations

import re
from typing import Any

from ...conftest import wait_for
from .test_browser import browser, designer, file_tab, locked, open_editor, page, set_number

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
