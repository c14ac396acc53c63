"""In Chromium: what is typed in a number field is what the kick holds, what a field shows is the
kick's value to the file's precision, and a non-number is refused (issue 19, items 11 and 12)."""

from __future__ import annotations

from typing import Any

from ...conftest import wait_for
from .test_browser import PAGE_WAIT_MS, browser, designer, open_editor, open_path, page

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _type(field: Any, text: str) -> None:
    """Type ``text`` over the field's text, key by key, as a user does, and leave the field."""
    field.click()
    field.press("Control+a")
    field.press_sequentially(text)
    field.press("Tab")


def test_number_fields_show_and_keep_what_is_typed(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    for _ in range(3):  # element 3, the strike: 0.2198 s, right foot x 0.03982 m, pitch −2.466°
        page.get_by_role("button", name="▶", exact=True).click()
    wait_for(lambda: tab.session.selected == 3, "element 3 selected")
    duration = page.get_by_label("Duration (s)", exact=True)
    x = page.get_by_label("x (m)", exact=True).nth(2)  # the right foot's (third pose folder)
    pitch = page.get_by_label("pitch (°)", exact=True).nth(2)
    # shown as the file holds them, not rounded to the step
    wait_for(lambda: duration.input_value() == "0.2198", "0.2198 s shown")
    assert x.input_value() == "0.03982"
    assert pitch.input_value() == "-2.466"
    shipped = tab.session.kick

    # retyping what is shown changes nothing
    shown = (duration.input_value(), x.input_value(), pitch.input_value())
    for field in (duration, x, pitch):
        _type(field, field.input_value())
        wait_for(lambda: tab.session.kick == shipped, "the kick as it was")
    assert (duration.input_value(), x.input_value(), pitch.input_value()) == shown

    # typed, kept: not cut to the step's decimals
    _type(duration, "0.2197")
    wait_for(lambda: tab.session.kick.elements[3].duration == 0.2197, "0.2197 s kept")
    _type(x, "0.03981")
    wait_for(lambda: tab.session.kick.elements[3].right_foot.x == 0.03981, "0.03981 m kept")
    assert duration.input_value() == "0.2197" and x.input_value() == "0.03981"

    # an arrow key adds the step to the value as it is
    pitch.click()
    pitch.press("ArrowUp")
    wait_for(lambda: tab.session.kick.elements[3].right_foot.pitch == -1.966, "−2.466 + 0.5")
    wait_for(lambda: pitch.input_value() == "-1.966", "−1.966 shown")


def test_a_non_number_is_refused_and_the_field_keeps_its_value(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    for _ in range(3):
        page.get_by_role("button", name="▶", exact=True).click()
    wait_for(lambda: tab.session.selected == 3, "element 3 selected")
    z = page.get_by_label("z (m)", exact=True).nth(2)
    wait_for(lambda: z.input_value() == "0.02435", "the right foot's z shown")
    before = tab.session.kick
    z.click()
    z.press("Control+a")
    z.press_sequentially("high")
    # refused at the keystroke: the field still shows its value, and says why
    assert z.input_value() == "0.02435"
    assert z.evaluate("e => e.validationMessage") == "z (m): 'high' is not a number"
    z.press("Tab")
    assert z.input_value() == "0.02435"
    assert tab.session.kick == before
    # a field emptied and left shows its number again, and the kick is unchanged
    z.click()
    z.press("Control+a")
    z.press("Delete")
    z.press("Tab")
    wait_for(lambda: z.input_value() == "0.02435", "the number back")
    assert tab.session.kick == before


def test_a_step_period_typed_key_by_key_is_kept_and_shown(designer: Any, page: Any) -> None:
    tab = open_path(designer, page, "/kick/darwin_op/walk_front_right")
    page.get_by_text("darwin_op / walk_front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    period = page.get_by_label("period (s)", exact=True).nth(1)  # the kick step's

    def kept() -> float:
        walk = tab.session.kick.walk
        assert walk is not None
        return walk.kick_step.period

    # on the way to 0.37 the field sends 0, which the format refuses (a period is over 0.05 s):
    # refused, and not put back over the keystrokes that followed
    _type(period, "0.37")
    wait_for(lambda: kept() == 0.37, "0.37 s kept", state=lambda: f"{kept()} {tab.last_message}")
    page.wait_for_timeout(1500)  # past any put-back
    assert period.input_value() == "0.37" and kept() == 0.37
    # a value the format refuses, typed and left: said, and put back once the field is quiet
    _type(period, "5")
    page.get_by_text("walk.kick_step.period: 5.0 s breaks the rule").first.wait_for(timeout=30000)
    wait_for(lambda: period.input_value() == "0.37", "put back", state=period.input_value)
    assert kept() == 0.37
