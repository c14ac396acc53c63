"""In Chromium: the timeline (issue 23, items 7 and 3): the element blocks with their labels (a
click selects, the timeline goes to the element's end; dragging a block's end changes its
duration), *Speed*, *Loop*, frame stepping, a click on a plot moves the time, and the element
operations (Dup) move the time to the selected element's end."""

from __future__ import annotations

import time
from typing import Any

import pytest

from server.editor import player

from ...conftest import wait_for
from .test_browser import (
    browser,
    designer,
    element_row,
    kick_plots,
    locked,
    open_editor,
    page,
    plots_tab,
    until_it_takes,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _block(page: Any, i: int) -> Any:
    return page.locator(f"[data-kd-element='{i}']")


def _played_speed(tab: Any) -> float:
    """The playback's time over the wall clock's, from one frame's time to one 2 s later. The
    time moves a frame at a time, each once the page drew the one before (a loaded machine's
    page may draw one every second or two)."""
    seen_at = [(time.monotonic(), tab.player.t)]

    def moved() -> bool:
        if tab.player.t != seen_at[-1][1]:
            seen_at.append((time.monotonic(), tab.player.t))
        return len(seen_at) >= 3 and seen_at[-1][0] - seen_at[1][0] > 2.0

    wait_for(moved, "two frames 2 s apart", timeout=120)
    (wall0, t0), (wall1, t1) = seen_at[1], seen_at[-1]
    return float((t1 - t0) / (wall1 - wall0))


def _set_speed(page: Any, speed: float) -> None:
    """Type ``speed`` into the Speed slider's box."""
    box = page.locator(
        "xpath=//label[normalize-space()='Speed']"
        "/following::input[contains(@class, 'mantine-NumberInput-input')][1]"
    )
    box.click()
    box.fill(f"{speed:g}")
    box.press("Enter")


def _end(tab: Any, i: int) -> float:
    return float(tab.session.preview(validate=False).traj.boundaries[i + 1])


def test_blocks_speed_loop_frames_and_a_click_on_a_plot(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    kick = tab.session.kick
    # one block per element, its label on it, its width its share of the duration
    widths = []
    for i, e in enumerate(kick.elements):
        assert e.label in _block(page, i).inner_text()
        widths.append(_block(page, i).bounding_box()["width"])
    total = sum(widths)
    for w, e in zip(widths, kick.elements, strict=True):
        assert w / total == pytest.approx(e.duration / kick.duration, abs=0.01)
    # a click on a block selects its element and moves the time to its end
    _block(page, 3).click()
    wait_for(
        lambda: locked(
            tab, lambda: tab.session.selected == 3 and tab.player.t == pytest.approx(_end(tab, 3))
        ),
        "element 3 selected, the time at its end",
    )
    # frame stepping: one sample on, one back
    rate = tab.session.preview(validate=False).traj.rate
    k = round(tab.player.t * rate)  # the sample shown (an element's end falls between two)
    page.get_by_role("button", name="frame ▶", exact=True).click()
    wait_for(lambda: tab.player.t == pytest.approx((k + 1) / rate, abs=1e-6), "one frame on")
    page.get_by_role("button", name="◀ frame", exact=True).click()
    wait_for(lambda: tab.player.t == pytest.approx(k / rate, abs=1e-6), "one frame back")
    # Speed 0.25×: the time moves a quarter as fast as the wall clock
    _set_speed(page, 0.25)
    wait_for(lambda: tab.player.speed == 0.25, "the speed set")
    with tab.lock:
        tab.player.t = 0.0
    page.get_by_role("button", name="Play", exact=True).click()
    wait_for(lambda: tab.player.playing and tab.player.t > 0.0, "playing")
    assert 0.15 < _played_speed(tab) < 0.35
    # Loop: past the end, the playback goes on from the start
    page.locator(
        "xpath=//label[normalize-space()='Loop']/following::input[@type='checkbox'][1]"
    ).check()
    wait_for(lambda: tab.player.h.loop.value, "Loop on")
    _set_speed(page, 1.0)
    with tab.lock:
        tab.player.t = tab.player.h.scrubber.max - 0.3
    seen: list[float] = []

    def wrapped() -> bool:
        seen.append(tab.player.t)
        return len(seen) > 2 and seen[-1] < seen[-2]

    wait_for(wrapped, "the playback wrapped to the start")
    assert tab.player.playing
    pause = page.get_by_role("button", name="Pause", exact=True)
    until_it_takes(pause.click, lambda: not tab.player.playing, "paused")
    # a click on a plot moves the time to the time clicked
    plots_tab(page)
    over = page.locator(".u-over").first
    box = over.bounding_box()
    page.mouse.click(box["x"] + 0.5 * box["width"], box["y"] + 0.5 * box["height"])
    clicked = kick_plots(page, f"c.posToVal({0.5 * box['width']}, 'x')")[0]
    wait_for(
        lambda: abs(tab.player.t - clicked) < 0.02,
        "the time at the click",
        state=lambda: f"t = {tab.player.t}, clicked {clicked}",
    )
    # Dup selects the copy and moves the time to its end
    page.get_by_role("tab", name="Edit").click()
    element_row(page, 1).click()
    wait_for(lambda: tab.session.selected == 1, "element 1 selected")
    page.get_by_role("button", name="Dup", exact=True).click()
    wait_for(
        lambda: locked(
            tab, lambda: tab.session.selected == 2 and tab.player.t == pytest.approx(_end(tab, 2))
        ),
        "the copy selected, the time at its end",
    )


UNDER_JS = (
    "([x, y]) => { const e = document.elementFromPoint(x, y); "
    "const b = e && e.closest('[data-kd-element]'); "
    "return b ? b.dataset.kdElement : (e ? e.tagName + '.' + e.className : 'nothing'); }"
)
"""JavaScript: the element block at the page's point (x, y) (its number), else what is there."""


def _settled_box(page: Any, i: int) -> Any:
    """Block ``i``'s bounding box once the page's script has hidden its boxes and the block has
    stayed put for 0.3 s (a drag right after the tab opened missed the block's edge under load:
    what moved it was not found)."""
    boxes = [_block(page, i).bounding_box()]

    def settled() -> bool:
        time.sleep(0.3)
        boxes.append(_block(page, i).bounding_box())
        hidden = "Frame shown" not in page.locator("body").inner_text()
        return hidden and boxes[-1] == boxes[-2]

    wait_for(settled, f"block {i} to settle", state=lambda: str(boxes[-3:]))
    return boxes[-1]


def test_dragging_a_blocks_end_changes_its_duration(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    kick = tab.session.kick
    under: list[str] = []

    def edge() -> tuple[float, float] | None:  # block 1's right edge, as the page has it
        block = _settled_box(page, 1)
        x, y = block["x"] + block["width"] - 2, block["y"] + block["height"] / 2
        under.append(page.evaluate(UNDER_JS, [x, y]))
        return (x, y) if under[-1] == "1" else None

    wanted: list[float] = []  # the duration each drag asks for

    def drag() -> None:
        if tab.session.kick.elements[1].duration != kick.elements[1].duration:
            return  # an earlier drag took, late: not twice
        # the edge as the page has it now: the panel's layout may have moved since a drag before
        x, y = wait_for(edge, "block 1's edge under the pointer", state=lambda: str(under[-3:]))
        bar = sum(_block(page, i).bounding_box()["width"] for i in range(len(kick.elements)))
        wanted.append(kick.elements[1].duration + 40 / bar * kick.duration)
        page.mouse.move(x, y)
        page.mouse.down()
        for i in range(1, 5):
            page.mouse.move(x + 10 * i, y)
        page.mouse.up()

    # the drag's message can be lost as a click can (README, Timeline): up to 3 drags
    until_it_takes(
        drag,
        lambda: bool(wanted) and abs(tab.session.kick.elements[1].duration - wanted[-1]) < 0.02,
        "element 1 longer by the drag",
        state=lambda: f"{tab.session.kick.elements[1].duration} s, wanted {wanted} s",
    )
    assert [e.duration for e in tab.session.kick.elements[2:]] == [
        e.duration for e in kick.elements[2:]
    ]
    assert tab.session.selected == 1
    assert "Boundary drag" not in page.locator("body").inner_text()  # the script's box: hidden


SHOWN_FRAME_JS = (
    "(() => { const f = document.querySelector('[data-kd-frame]'); "
    "return f ? parseInt(f.dataset.kdFrame, 10) : -1; })()"
)
"""JavaScript: the number of the playback frame the page shows (-1 before any)."""


def test_playback_sends_a_frame_only_once_the_page_has_drawn_the_one_before(
    designer: Any, page: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Item 7 (Space without lag): the page holds no playback frame it has not drawn ahead of
    a Pause (a page drawing software WebGL at a frame a second would otherwise queue thirty),
    and Space pauses."""
    # a loaded machine's page may take seconds a frame: no frame goes on unreported here
    monkeypatch.setattr(player, "FRAME_WAIT_S", 120.0)
    tab = open_editor(designer, page)
    with tab.lock:
        tab.player.h.loop.value = True
    page.mouse.click(5, 5)  # the focus on the page, not in a field
    page.keyboard.press("Space")
    wait_for(lambda: tab.player.playing, "Space plays")
    wait_for(lambda: tab.player.paced, "the page reporting the frames it draws")
    start = tab.player.frame
    samples = []
    while tab.player.frame < start + 5:
        sent = tab.player.frame  # read first: the page has drawn the frame before it
        samples.append((sent, page.evaluate(SHOWN_FRAME_JS)))
        time.sleep(0.1)
    behind = [(sent, shown) for sent, shown in samples if shown < sent - 1]
    assert not behind, (behind, len(samples))
    assert tab.player.unreported == 0  # each frame went on at the page's report, none timed out
    until_it_takes(lambda: page.keyboard.press("Space"), lambda: not tab.player.playing, "Space")
