"""Real-browser tests: Debian's Chromium (headless, SwiftShader WebGL) driven by Playwright.

The real designer (uvicorn + viser, free ports) runs in this process on a copy of the kicks;
the tests edit through the GUI and check the server's state and the files on disk. On failure a
screenshot is saved under ``tests/artifacts/``.
"""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar
from urllib.parse import parse_qsl, urlencode, urlsplit, urlunsplit

import numpy as np
import pytest

from designer.kick.io import BODIES, parse_kick
from server.editor.common import UNSAVED_TEXT
from server.web_bench import BROWSER_ARGS as ARGS
from server.web_bench import CHROMIUM

from ...conftest import KICKS, ROOT, wait_for

ARTIFACTS = ROOT / "tests" / "artifacts"
T = TypeVar("T")

pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason="Debian's chromium is not installed at /usr/bin/chromium"
)
playwright_api = pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    from server.app import start

    root = tmp_path_factory.mktemp("browser")
    shutil.copytree(KICKS, root / "kicks")
    d = start(host="127.0.0.1", port=0, viser_port=0, kicks_dir=root / "kicks", full_lighting=False)
    yield d
    d.stop()


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with playwright_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any, request: pytest.FixtureRequest) -> Iterator[Any]:
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    # a hang guard, not a timing bar: a page drawing software WebGL on 2 loaded cores draws a
    # frame every second or two, and a click waits for two (Playwright's "stable" check)
    context.set_default_timeout(PAGE_WAIT_MS)
    pg = context.new_page()
    failures = request.session.testsfailed
    yield pg
    # the test's failure is counted before its fixtures are torn down
    if request.session.testsfailed > failures:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        pg.screenshot(path=str(ARTIFACTS / f"{request.node.name}.png"), full_page=True)
    context.close()


PAGE_WAIT_MS = 90000
"""How long a page may take to appear (ms) before a test gives up."""
TEST_DPR = 0.25
"""The 3D view's pixel ratio in these tests (viser's ``fixedDpr`` page option): Chromium draws
WebGL in software here and redraws the view every frame, so a quarter of the resolution (a
sixteenth of the pixels) takes about a third off these tests' time against half (README, Tests).
Nothing here reads the view's pixels: positions are read from the page's layout and the
server's state."""


def editor_address(url: str) -> str:
    """``url`` (the designer's editor address) with the 3D view at :data:`TEST_DPR`."""
    parts = urlsplit(url)
    query = [*parse_qsl(parts.query, keep_blank_values=True), ("fixedDpr", str(TEST_DPR))]
    return urlunsplit(parts._replace(query=urlencode(query)))


def open_editor(designer: Any, page: Any) -> Any:
    """Open a new editor tab and return its server-side :class:`EditorTab`."""
    before = set(designer.context.tabs)
    page.goto(editor_address(designer.editor_url))
    guard = designer.guard
    new = wait_for(
        lambda: set(designer.context.tabs) - before,
        "the editor tab to connect",
        timeout=PAGE_WAIT_MS / 1000,
        state=lambda: (
            f"{guard.open_tabs} websocket(s) open, {len(designer.context.tabs)} tab(s) built,"
            f" last refusals {guard.refused[-3:]}"
        ),
    )
    tab = designer.context.tabs[next(iter(new))]
    # a hang guard, not a timing bar: with two tabs drawing the field in software WebGL on a
    # 2-core machine that also runs MuJoCo tests, a page can take over 30 s to appear
    page.get_by_text(f"{tab.session.robot.id} / {tab.session.kick.name}").first.wait_for(
        timeout=PAGE_WAIT_MS
    )
    return tab


def set_number(page: Any, label: str, value: float, nth: int = 0) -> None:
    field = page.get_by_label(label, exact=True).nth(nth)
    field.click()
    field.fill(str(value))
    field.press("Enter")
    field.press("Tab")


def test_edit_duration_plots_save(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    assert tab.session.kick.name == "front_right"
    old_plot_end = float(tab.plots.h.x.data[0][-1])
    old_duration = tab.session.kick.elements[0].duration
    set_number(page, "Duration (s)", 0.9)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.9, "the duration edit")
    # the server regenerated: plots and timeline cover the longer kick
    wait_for(lambda: float(tab.plots.h.x.data[0][-1]) > old_plot_end + 0.25, "the plots to refresh")
    assert float(tab.plots.h.x.data[0][-1]) == pytest.approx(
        old_plot_end + 0.9 - old_duration, 0.02
    )
    assert tab.player.h.scrubber.max == pytest.approx(tab.session.kick.duration, abs=0.02)
    page.get_by_text("unsaved changes").first.wait_for(timeout=30000)
    # save through the GUI: the file on disk changes, through the store's revision check
    page.get_by_role("button", name="Save", exact=True).first.click()
    path = designer.kicks_dir / "darwin_op" / "front_right.json"
    wait_for(lambda: parse_kick(path.read_bytes()).elements[0].duration == 0.9, "the saved file")
    page.get_by_text("saved darwin_op/front_right").first.wait_for(timeout=30000)
    assert not tab.session.dirty
    assert len(designer.context.store.history.entries("darwin_op", "front_right")) >= 1


def test_pose_field_moves_ik_preview_and_gizmo(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    # select element 3 (the kick) with the element dropdown's next button, three times
    for _ in range(3):
        page.get_by_role("button", name="▶", exact=True).click()
    wait_for(lambda: tab.session.selected == 3, "element 3 selected")
    knee = tab.session.robot.joint_names.index("r_knee")
    before_q = tab.session.preview().traj.q.copy()
    before_gizmo = tab.view.gizmo("right_foot").position.copy()
    new_x = round(tab.session.kick.elements[3].right_foot.x - 0.02, 3)  # the field shows mm
    set_number(page, "x (m)", new_x, nth=2)  # the right foot's x (third pose folder)
    wait_for(lambda: tab.session.kick.elements[3].right_foot.x == new_x, "the pose edit")
    after_q = tab.session.preview().traj.q
    assert abs(after_q[:, knee] - before_q[:, knee]).max() > 1e-3  # the IK result moved
    assert tab.view.gizmo("right_foot").position[0] == pytest.approx(new_x)
    assert tab.view.gizmo("right_foot").position[0] != pytest.approx(before_gizmo[0])


def test_tabs_edit_their_own_copies(page: Any, tmp_path: Any) -> None:
    """Two tabs of one browser on a designer of their own (no tab of another test counts
    toward its tab limit): each edits its own copy."""
    from server.app import start

    shutil.copytree(KICKS, tmp_path / "kicks")
    d = start(
        host="127.0.0.1", port=0, viser_port=0, kicks_dir=tmp_path / "kicks", full_lighting=False
    )
    try:
        a = open_editor(d, page)
        b = open_editor(d, page.context.new_page())
        set_number(page, "Duration (s)", 0.75)
        wait_for(lambda: a.session.kick.elements[0].duration == 0.75, "tab A's edit")
        assert b.session.kick.elements[0].duration != 0.75
        assert a.view is not b.view
    finally:
        d.stop()


def test_landing_page_lists_kicks_and_opens_one(designer: Any, page: Any) -> None:
    page.goto(designer.url)
    page.get_by_text("darwin_op").first.wait_for(timeout=30000)
    link = page.locator("#robot-darwin_op").get_by_role("link", name="front_left", exact=True)
    before = set(designer.context.tabs)
    link.click()
    new = wait_for(lambda: set(designer.context.tabs) - before, "the linked editor tab")
    tab = designer.context.tabs[next(iter(new))]
    assert (tab.session.robot.id, tab.session.kick.name) == ("darwin_op", "front_left")
    page.get_by_text("darwin_op / front_left").first.wait_for(timeout=30000)


def test_simulate_in_background_then_playback(designer: Any, page: Any) -> None:

    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    # the UI stays responsive while it runs: an edit goes through meanwhile
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.65)
    field = page.get_by_label("Duration (s)", exact=True).first
    wait_for(
        lambda: tab.session.kick.elements[0].duration == 0.65,
        "an edit during the run",
        state=lambda: (
            f"duration {tab.session.kick.elements[0].duration}, the field shows"
            f" {field.input_value()!r}, simulating {tab.simulate.running()},"
            f" last message {tab.last_message!r}"
        ),
    )
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None),
        "the simulation result",
        timeout=120,
    )
    assert tab.simulate.outcome is not None
    assert tab.simulate.outcome.result.distance_m > 0.0
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_text("Simulation result").first.wait_for(timeout=30000)
    page.get_by_text("Ball speed").first.wait_for(timeout=30000)  # read as a designer reads it
    # undo back to the simulated kick: the simulated robot and ball play back
    tab.session.undo()
    with tab.lock:
        tab.simulate.show = True
        tab.refresh(validate=False)
    assert tab.sim_visible()
    assert tab.view.sim_ball.visible


def unsaved(page: Any) -> Any:
    """The header's bold "unsaved changes" (what the page's beforeunload script looks for)."""
    return page.locator("strong").filter(has_text=re.compile(f"^{UNSAVED_TEXT}$")).first


def file_tab(page: Any) -> None:
    page.get_by_role("tab", name="File").click()


def text_field(page: Any, label: str) -> Any:
    """A viser text input (its label is not tied to the input): the first input after it."""
    return page.locator(f"xpath=//label[normalize-space()='{label}']/following::input[1]").first


def test_mirror_then_save_as_asks_before_replacing(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    right = designer.kicks_dir / "darwin_op" / "front_right.json"
    before = right.read_bytes()
    file_tab(page)
    page.get_by_role("button", name="Mirror", exact=True).click()
    wait_for(lambda: tab.session.kick.name == "front_left", "the mirror")
    name = text_field(page, "Name")
    wait_for(lambda: name.input_value() == "front_left", "the Name field to follow the kick")
    # the name the kick was opened under, typed back: Save as asks, Cancel writes nothing
    name.fill("front_right")
    name.press("Enter")
    wait_for(lambda: tab.files.h.new_name.value == "front_right", "the typed name")
    page.get_by_role("button", name="Save as", exact=True).click()
    page.get_by_text("Replace darwin_op/front_right?").wait_for(timeout=30000)
    page.get_by_role("button", name="Cancel", exact=True).click()
    page.get_by_text("Replace darwin_op/front_right?").wait_for(state="hidden", timeout=30000)
    assert right.read_bytes() == before
    assert tab.session.dirty
    # Save (not as) under the mirrored name is refused: front_left exists
    page.get_by_role("button", name="Save", exact=True).last.click()
    page.get_by_text("already exists").first.wait_for(timeout=30000)
    assert parse_kick(right.read_bytes()).kick_foot == "right"


def test_open_with_unsaved_changes_asks_and_the_page_warns(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    set_number(page, "Duration (s)", 0.7)
    wait_for(lambda: tab.session.dirty, "the edit")
    unsaved(page).wait_for(timeout=30000)
    file_tab(page)
    page.get_by_role("button", name="Open", exact=True).click()
    page.get_by_text("has unsaved changes").first.wait_for(timeout=30000)
    page.get_by_role("button", name="Cancel", exact=True).click()
    assert tab.session.kick.elements[0].duration == 0.7
    page.get_by_role("button", name="New", exact=True).click()
    page.get_by_role("button", name="Drop the changes", exact=True).click()
    wait_for(lambda: not tab.session.dirty and len(tab.session.kick.elements) == 1, "New")
    unsaved(page).wait_for(state="detached", timeout=30000)
    # edited again: leaving the page asks (beforeunload)
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.8)
    unsaved(page).wait_for(timeout=30000)
    with page.expect_event("dialog", timeout=30000) as dialog:
        page.close(run_before_unload=True)
    assert dialog.value.type == "beforeunload"
    dialog.value.accept()


def test_timeline_runs_to_the_simulation_end(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the simulation", timeout=120
    )
    page.get_by_text("Simulation result").first.wait_for(timeout=30000)
    outcome = tab.simulate.outcome
    kick_end = tab.session.kick.duration
    assert outcome.t[-1] > kick_end + 1.0  # the ball rolls on after the kick
    wait_for(
        lambda: tab.player.h.scrubber.max == pytest.approx(outcome.t[-1], abs=0.02), "the range"
    )
    assert "valid" in tab.header.h.status.content  # the header keeps its validation state
    # Play from just before the kick's end runs on past it (at 0.1x: the page draws a frame in
    # 0.3-2 s in software WebGL and playback waits for it, so at 1x the timeline's last second
    # could end before the page shows Pause)
    with tab.lock:
        tab.player.t = kick_end - 0.1
        tab.player.h.speed.value = 0.1
    page.get_by_role("button", name="Play", exact=True).click()
    wait_for(lambda: tab.player.t > kick_end + 0.3, "playback past the kick's end", timeout=20)
    # the slider follows the playback a frame later
    wait_for(lambda: tab.player.h.scrubber.value > kick_end + 0.2, "the slider past the kick's end")
    pause = page.get_by_role("button", name="Pause", exact=True)
    until_it_takes(pause.click, lambda: not tab.player.playing, "pause")
    assert tab.view.sim_ball.visible
    # an edit: the result is marked out of date and the simulated robot and ball hidden
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.66)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.66, "the edit")
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_text("Out of date").first.wait_for(timeout=30000)
    assert not tab.view.sim_ball.visible
    assert tab.player.h.scrubber.max == pytest.approx(tab.session.kick.duration, abs=0.02)


def test_token_and_tab_limit_in_the_browser(browser: Any, tmp_path: Any) -> None:
    from server.app import start

    shutil.copytree(KICKS, tmp_path / "kicks")
    d = start(
        host="127.0.0.1",
        port=0,
        viser_port=0,
        kicks_dir=tmp_path / "kicks",
        token="tk",
        max_tabs=1,
        full_lighting=False,
    )
    contexts = [browser.new_context() for _ in range(3)]
    for c in contexts:
        c.set_default_timeout(PAGE_WAIT_MS)  # a hang guard (see the page fixture)
    try:
        bare = contexts[0].new_page()
        response = bare.goto(d.editor_url.split("?")[0])
        assert response.status == 403
        assert "access token" in bare.content()
        first = contexts[1].new_page()
        first.goto(editor_address(d.editor_url))
        first.get_by_text("darwin_op / front_right").first.wait_for(timeout=PAGE_WAIT_MS)
        assert len(d.context.tabs) == 1
        second = contexts[2].new_page()
        second.goto(editor_address(d.editor_url))
        second.get_by_text("already serves 1 editor tabs").first.wait_for(timeout=PAGE_WAIT_MS)
        assert len(d.context.tabs) == 1
    finally:
        for c in contexts:
            c.close()
        d.stop()


def simulate_tab_robustness(page: Any) -> None:
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_text("Robustness", exact=True).first.click()  # open the folder
    page.get_by_role("button", name="Robustness", exact=True).wait_for(timeout=30000)


def test_robustness_heat_map_appears_after_the_run(designer: Any, page: Any) -> None:
    from server.editor.panels.robustness import GRIDS

    tab = open_editor(designer, page)
    quick = next(iter(GRIDS))  # the nominal ball and one push: 6 runs
    with tab.lock:
        tab.robustness.h.grid.value = quick
    simulate_tab_robustness(page)
    images_before = page.locator("img").count()
    page.get_by_role("button", name="Robustness", exact=True).click()
    wait_for(lambda: tab.robustness.report is not None, "the robustness grid", timeout=180)
    report = tab.robustness.report
    assert report.placement_distance_m.shape == (2, 1, 1)
    assert report.push_distance_m.shape == (2, 2, 1, 1)
    page.get_by_text("side pushes:").first.wait_for(timeout=30000)
    wait_for(lambda: page.locator("img").count() > images_before, "the heat map image")
    assert tab.robustness.h.image.visible
    assert tab.robustness.h.image.image.shape[0] > 100  # the plot, not the 1-pixel placeholder
    assert designer.context.jobs.running == 0  # its compute slot is given back


def test_robustness_run_can_be_cancelled(designer: Any, page: Any) -> None:
    from server.editor.panels.robustness import GRIDS

    tab = open_editor(designer, page)
    with tab.lock:
        tab.robustness.h.grid.value = list(GRIDS)[-1]  # the full grid: 156 runs
    simulate_tab_robustness(page)
    page.get_by_role("button", name="Robustness", exact=True).click()
    page.get_by_role("button", name="Cancel robustness", exact=True).click()
    page.get_by_text("robustness cancelled").first.wait_for(timeout=60000)
    assert tab.robustness.report is None
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot to be released")


def element_row(page: Any, i: int) -> Any:
    """The element table's row button of element ``i`` (its label starts with the markers)."""
    return page.get_by_role("button").filter(has_text=re.compile(rf"^[▶•]*\s*{i} · ")).first


def until_it_takes(
    act: Callable[[], None],
    done: Callable[[], bool],
    what: str,
    state: Callable[[], str] | None = None,
) -> None:
    """Do ``act`` (a click, a key) until ``done()``, at most 3 times, 10 s each (``state``: what
    the last wait's error says was seen). viser's panel sends every input's messages through
    one sender that keeps only the latest of each 50 ms: a click can still be lost now and then
    (README, Timeline)."""
    for _ in range(2):
        act()
        try:
            wait_for(done, what, timeout=10.0)
            return
        except AssertionError:
            pass
    act()
    wait_for(done, what, timeout=10.0, state=state)


def locked(tab: Any, read: Callable[[], T]) -> T:
    """``read()`` under the tab's lock: a callback (a click's selection and its redraw) holds
    the lock from its first change to its last, so what is read is before it or after it,
    never in between."""
    with tab.lock:
        return read()


def test_rows_dropdown_and_legend_select_elements_under_their_gizmos(
    designer: Any, page: Any
) -> None:
    """One editor tab, three ways to select an element: the table's rows (the legend explains
    their markers), the element dropdown's ◀ and ▶ (the timeline goes with them), and the
    robot drawn under the selected element's gizmos; the Profile field shows the element's
    own profile."""
    tab = open_editor(designer, page)
    assert tab.session.selected == 0
    assert tuple(tab.element.h.fields["profile"].options) == (
        "smooth",
        "swing",
        "joint_swing",
        "linear",
        "step",
    )
    legend = page.get_by_text("the number of validation problems in it").first
    assert not legend.is_visible()  # folded away behind its "?" (issue 23, item 15)
    page.get_by_text("?", exact=True).first.click()
    legend.wait_for(timeout=30000)
    page.get_by_text("marks the selected element").first.wait_for(timeout=30000)
    element_row(page, 2).click()
    wait_for(lambda: tab.session.selected == 2, "element 2 selected by its row")
    wait_for(lambda: element_row(page, 2).inner_text().startswith("▶"), "the row marked ▶")
    label = text_field(page, "Label")
    wait_for(lambda: label.input_value() == tab.session.kick.elements[2].label, "its fields")
    traj = tab.session.preview(validate=False).traj
    element_row(page, 3).click()  # the strike: its gizmos at the strike's end poses
    # the click's callback selects, moves the timeline, then redraws (gizmos last): wait for
    # all of it under the tab's lock (read unlocked, the selection and the time can already be
    # set while the gizmos still sit on element 2's poses)
    wait_for(
        lambda: locked(
            tab,
            lambda: tab.session.selected == 3 and tab.player.t == pytest.approx(traj.boundaries[4]),
        ),
        "element 3 selected and the timeline at its end",
    )
    with tab.lock:
        t = tab.player.t
        k = round(t * traj.rate)
        gizmos = {body: tab.view.gizmo(body).position.copy() for body in BODIES}
    strike = tab.session.kick.elements[3]
    for body in BODIES:
        target = strike.pose(body).as_tuple()[:3]  # the gizmo stands on the element's end pose
        assert gizmos[body] == pytest.approx(target, abs=1e-6), body
        # the robot is drawn at the sample nearest the end time, which falls between samples:
        # within the body's travel over that gap at the speed it has there (the kick foot
        # ~1.8 m/s at the strike); at time 0 the kick foot's gizmo was centimetres from the foot
        path = traj.pose(body)[:, :3]
        speed = max(float(np.linalg.norm(path[j + 1] - path[j])) * traj.rate for j in (k - 1, k))
        travel = speed * abs(t - traj.t[k])
        assert gizmos[body] == pytest.approx(path[k], abs=travel + 0.001), body
    at_start = traj.pose("right_foot")[0, :3]
    assert abs(gizmos["right_foot"] - at_start).max() > 0.03
    # the element dropdown's ◀ and ▶ select the same way, the timeline with them
    page.get_by_role("button", name="◀", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.player.t == pytest.approx(traj.boundaries[3])),
        "◀ moves the timeline",
    )
    wait_for(lambda: tab.session.selected == 2, "◀ selects element 2")
    page.get_by_role("button", name="▶", exact=True).click()
    wait_for(lambda: tab.session.selected == 3, "▶ selects element 3 (the strike)")
    assert tab.session.kick.elements[3].profile == "joint_swing"
    profile = page.get_by_label("Profile", exact=True)
    wait_for(lambda: profile.input_value() == "joint_swing", "the Profile field to say joint_swing")


def test_keys_undo_redo_play_and_step_elements(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    before = tab.session.kick
    set_number(page, "Duration (s)", 0.77)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.77, "the edit")
    page.evaluate("document.activeElement.blur()")  # no field has the focus
    page.keyboard.press("Control+z")
    wait_for(lambda: tab.session.kick == before, "Ctrl+Z undoes")
    page.keyboard.press("Control+Shift+z")
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.77, "Ctrl+Shift+Z redoes")
    page.keyboard.press("Control+z")
    wait_for(lambda: tab.session.kick == before, "undone again")
    page.keyboard.press("Control+y")
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.77, "Ctrl+Y redoes")
    page.keyboard.press("ArrowRight")
    wait_for(lambda: tab.session.selected == 1, "→ selects the next element")
    page.keyboard.press("ArrowRight")
    wait_for(lambda: tab.session.selected == 2, "→ again")
    page.keyboard.press("ArrowLeft")
    wait_for(lambda: tab.session.selected == 1, "← selects the previous element")
    page.keyboard.press("Space")
    wait_for(lambda: tab.player.playing, "Space plays")
    page.keyboard.press("Space")
    wait_for(lambda: not tab.player.playing, "Space pauses")
    # typed into a field, the keys are the field's
    name = text_field(page, "Label")
    name.click()
    name.press("ArrowLeft")
    name.press("Space")
    assert tab.session.selected == 1 and not tab.player.playing


def page_path(page: Any) -> str:
    """The page's address path as the page sees it (``history.replaceState`` included)."""
    return str(page.evaluate("location.pathname"))


def test_the_address_keeps_the_open_kick_across_a_reload(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    wait_for(lambda: page_path(page) == "/kick/darwin_op/front_right", "the address")
    with tab.lock:
        tab.files.open_kick("darwin_op", "side_right")
    wait_for(lambda: page_path(page) == "/kick/darwin_op/side_right", "the address follows")
    before = set(designer.context.tabs)
    page.reload()
    new = wait_for(lambda: set(designer.context.tabs) - before, "the reloaded tab")
    again = designer.context.tabs[next(iter(new))]
    assert (again.session.robot.id, again.session.kick.name) == ("darwin_op", "side_right")
    page.get_by_text("darwin_op / side_right").first.wait_for(timeout=30000)


def test_landing_links_open_the_kick_in_the_tab_that_follows_them(
    designer: Any, browser: Any, page: Any
) -> None:
    page.goto(designer.url)
    link = page.locator("#robot-darwin_op").get_by_role("link", name="side_right", exact=True)
    link.wait_for(timeout=30000)
    assert "/kick/darwin_op/side_right" in (link.get_attribute("href") or "")
    other = browser.new_context()
    try:
        before = set(designer.context.tabs)
        link.click()  # this tab follows the link while another opens the plain editor
        plain = other.new_page()
        plain.goto(editor_address(designer.editor_url))
        new = wait_for(
            lambda: (
                len(set(designer.context.tabs) - before) == 2
                and set(designer.context.tabs) - before
            ),
            "both tabs",
        )
        opened = {designer.context.tabs[c].session.kick.name for c in new}
        assert opened == {"side_right", "front_right"}
        page.get_by_text("darwin_op / side_right").first.wait_for(timeout=60000)
        plain.get_by_text("darwin_op / front_right").first.wait_for(timeout=60000)
        assert page_path(page) == "/kick/darwin_op/side_right"
    finally:
        other.close()


def in_view(camera: Any, point: Any, margin: float = 0.9) -> bool:
    """True when ``point`` (m) lies within the camera's vertical field of view (times
    ``margin``) around its viewing direction (+z of its OpenCV-convention frame, ``wxyz``)."""
    from designer.frames import wxyz_to_matrix

    eye = np.asarray(camera.position, dtype=float)
    ahead = wxyz_to_matrix(np.asarray(camera.wxyz, dtype=float))[:, 2]
    to = np.asarray(point, dtype=float) - eye
    cos = float(ahead @ to / np.linalg.norm(ahead) / np.linalg.norm(to))
    return bool(np.degrees(np.arccos(np.clip(cos, -1, 1))) < margin * np.degrees(camera.fov) / 2)


def longest_out_of_view(samples: Sequence[tuple[Any, ...]]) -> int:
    """The most playback frames one run of consecutive samples ``(_, seen, ..., frame)`` not
    seen spans (a sample's last item is the frame it was taken at). The camera is the page's
    report, which may come a frame after the ball moved: a camera that follows keeps it at 1."""
    spells, start = [0], None
    for sample in samples:
        seen, frame = sample[1], sample[-1]
        if not seen and start is None:
            start = frame
        elif seen and start is not None:
            spells.append(frame - start)
            start = None
    if start is not None:
        spells.append(samples[-1][-1] - start + 1)
    return max(spells)


def project(page: Any, camera: Any, point: Any) -> tuple[float, float]:
    """The page's pixel (x, y) where the tab's camera draws ``point`` (m): a pinhole of the
    camera's vertical field of view over the scene's canvas (OpenCV axes, ``wxyz``)."""
    from designer.frames import wxyz_to_matrix

    box = page.locator("canvas").first.bounding_box()
    R = wxyz_to_matrix(np.asarray(camera.wxyz, dtype=float))
    p = R.T @ (np.asarray(point, dtype=float) - np.asarray(camera.position, dtype=float))
    f = box["height"] / 2 / np.tan(camera.fov / 2)
    return (
        float(box["x"] + box["width"] / 2 + f * p[0] / p[2]),
        float(box["y"] + box["height"] / 2 + f * p[1] / p[2]),
    )


def pick_option(page: Any, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label``."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def test_field_ball_and_framing_before_any_simulation(designer: Any, page: Any) -> None:
    from server.editor.scene import FIELDS

    tab = open_editor(designer, page)
    view = tab.view
    # the turf and the KidSize field's lines at true scale: 9 m × 6 m inside the lines
    lines = np.asarray(view.field_lines.points)
    field = FIELDS["kid"]
    assert lines[..., 0].max() - lines[..., 0].min() == pytest.approx(
        field.length + 2 * field.goal_depth
    )
    assert lines[..., 1].max() - lines[..., 1].min() == pytest.approx(field.width)
    assert np.asarray(view.turf.dimensions)[:2] == pytest.approx(
        (field.length + 2 * field.border, field.width + 2 * field.border)
    )
    # the ball waits in front of the kick foot (right), on the ground, before any simulation
    assert tab.simulate.outcome is None
    ball = np.asarray(view.ball.position)
    foot = tab.session.preview(validate=False).traj.right_foot[0]
    radius = tab.session.robot.ball.diameter_m / 2
    assert ball[2] == pytest.approx(radius)
    assert ball[1] == pytest.approx(foot[1], abs=1e-6)
    assert radius < ball[0] - foot[0] < radius + 0.1
    # opening the big robot's kick frames it: head, feet and ball in view
    with tab.lock:
        tab.files.open_kick("nimbro_op2x", "front_right")
    page.get_by_text("nimbro_op2x / front_right").first.wait_for(timeout=60000)
    traj = tab.session.preview(validate=False).traj
    head = (0.0, 0.0, 1.2 * float(traj.torso[0, 2]))  # above the torso site
    points = [head, traj.right_foot[0, :3], traj.left_foot[0, :3], view.ball.position]
    camera = tab.client.camera
    try:
        wait_for(lambda: all(in_view(camera, p) for p in points), "the robot in view", 30)
    except AssertionError as exc:
        seen = [in_view(camera, p) for p in points]
        raise AssertionError(f"{seen}: camera {camera.position} {camera.wxyz}") from exc


def open_path(designer: Any, page: Any, path: str) -> Any:
    """Open the editor at ``path`` (``/kick/<robot>/<name>``) and return its tab."""
    before = set(designer.context.tabs)
    page.goto(editor_address(urlunsplit(urlsplit(designer.editor_url)._replace(path=path))))
    new = wait_for(lambda: set(designer.context.tabs) - before, "the editor tab to connect")
    return designer.context.tabs[next(iter(new))]


def test_a_walk_kick_file_opens_with_its_steps_edits_and_saves(designer: Any, page: Any) -> None:
    tab = open_path(designer, page, "/kick/darwin_op/walk_front_right")
    page.get_by_text("darwin_op / walk_front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    assert tab.session.kick.name == "walk_front_right" and not tab.last_message
    # the step table: the steps the walk plays from standing, the kick step among them
    page.get_by_role("button", name=re.compile(r"^\d · kick step · left · 0\.40 s")).wait_for(
        timeout=30000
    )
    end = tab.player.h.scrubber.max
    assert end == pytest.approx(float(tab.session.preview(validate=False).traj.t[-1]))
    # the plots: the walk's analytic COM and reference ZMP beside the full-body COM and ZMP
    labels = [series.get("label") for series in tab.plots.h.x.series]
    assert labels[-2:] == ["walk COM x", "reference ZMP x"] and len(tab.plots.h.x.data) == 8
    # an edit of the kick step's period: the play from standing is longer by as much
    set_number(page, "period (s)", 0.5, nth=1)  # the support step's is the first
    wait_for(
        lambda: tab.session.kick.walk is not None and tab.session.kick.walk.kick_step.period == 0.5,
        "the period edit",
    )
    wait_for(lambda: tab.player.h.scrubber.max > end + 0.05, "the timeline to follow")
    page.get_by_role("button", name=re.compile(r"kick step · left · 0\.50 s")).wait_for(
        timeout=30000
    )
    # a value the format refuses: the field, the value and the rule are shown; nothing changes
    set_number(page, "period (s)", 5.0, nth=1)
    page.get_by_text(re.compile(r"walk\.kick_step\.period: 5\.0 s breaks the rule")).first.wait_for(
        timeout=30000
    )
    assert tab.session.kick.walk.kick_step.period == 0.5
    page.get_by_role("button", name="Save", exact=True).first.click()
    path = designer.kicks_dir / "darwin_op" / "walk_front_right.json"

    def saved_period() -> float | None:
        walk = parse_kick(path.read_bytes()).walk
        return walk.kick_step.period if walk is not None else None

    wait_for(lambda: saved_period() == 0.5, "the saved file")
    wait_for(lambda: not tab.session.dirty, "the session marked saved")  # after the write


PLOTS_JS = (
    "Object.values((window.__viserTestpoints || {}).uplots || {}).map(e => e.chart)"
    ".filter(c => c.series.length && c.series[0].label === 'kick time (s)' && c.bbox.width > 0)"
)
"""JavaScript: the page's uPlot charts over the kick's time (viser keeps each chart in
``__viserTestpoints``), drawn (laid out, not in a hidden tab)."""

CURSOR_TIME_JS = (
    "(l => l && l.style.display !== 'none' ? c.posToVal(parseFloat(l.style.left), 'x') : null)"
    "(c.over.querySelector('.kd-time-cursor'))"
)
"""JavaScript, of a chart ``c``: the time (s) where its cursor line is drawn, else null."""

EDGE_INK_JS = """(() => {
  const cv = c.ctx.canvas, W = cv.width, H = cv.height;
  const d = c.ctx.getImageData(0, 0, W, H).data, ink = (x, y) => d[4 * (y * W + x) + 3] > 96;
  let n = 0;
  for (let x = 0; x < W; x++) n += ink(x, 0) + ink(x, H - 1);
  for (let y = 0; y < H; y++) n += ink(0, y) + ink(W - 1, y);
  return n;
})()"""
"""JavaScript, of a chart ``c``: the inked pixels on its canvas's outermost ring. The canvas
clips what is drawn beyond it, so a tick label (or a curve) cut by the plot's edge leaves ink
there; a plot whose labels all fit leaves none."""


def kick_plots(page: Any, expr: str) -> list[Any]:
    """``expr`` (JavaScript, of a chart ``c``) for each plot over the kick's time in the page."""
    return list(page.evaluate(f"{PLOTS_JS}.map(c => {expr})"))


def plots_tab(page: Any, n: int = 5) -> None:
    """Show the Plots tab and wait for its ``n`` plots to be laid out."""
    page.get_by_role("tab", name="Plots").click(timeout=PAGE_WAIT_MS)  # a hang guard
    wait_for(lambda: len(kick_plots(page, "1")) == n, f"the {n} plots drawn", timeout=120)


def scrub(page: Any, fraction: float) -> None:
    """Click the timeline's slider track at ``fraction`` of its length (a user's scrub)."""
    track = page.locator(
        "xpath=//label[normalize-space()='Time (s)']"
        "/following::*[contains(@class, 'mantine-Slider-track')][1]"
    )
    boxes: list[Any] = []

    def point() -> tuple[float, float] | None:  # the track settled, and the slider at the point
        # the GUI panel scrolls: a track above or below the viewport cannot be clicked
        track.scroll_into_view_if_needed(timeout=PAGE_WAIT_MS)
        boxes.append(track.bounding_box())
        if len(boxes) < 2 or boxes[-1] is None or boxes[-1] != boxes[-2]:
            return None
        x = boxes[-1]["x"] + fraction * boxes[-1]["width"]
        y = boxes[-1]["y"] + boxes[-1]["height"] / 2
        return (x, y) if page.evaluate(ON_SLIDER_JS, [x, y]) else None

    # the panel's layout can still move as a tab's plots arrive: a click measured before that
    # would miss the track
    x, y = wait_for(point, "the timeline's slider to settle", state=lambda: str(boxes[-2:]))
    page.mouse.click(x, y)


ON_SLIDER_JS = (
    "([x, y]) => { const e = document.elementFromPoint(x, y);"
    " return !!(e && e.closest('.mantine-Slider-root')); }"
)
"""JavaScript: whether a Mantine slider is what the page has at the point ``[x, y]`` (px)."""


def page_timeline_seconds(page: Any) -> float:
    """The kick's duration (s) as the page's timeline shows it: its blocks' total and its
    slider's end, or -1 while they disagree (one of them not redrawn yet)."""
    blocks = page.locator("span[data-kd-duration]").first.get_attribute("data-kd-duration")
    slider = page.locator(
        "xpath=//label[normalize-space()='Time (s)']/following::*[@role='slider'][1]"
    ).get_attribute("aria-valuemax")
    if blocks is None or slider is None:
        return -1.0
    shown = float(blocks.replace("\\", ""))
    return shown if abs(shown - float(slider)) < 0.01 else -1.0


def cursors_at(page: Any, t: float, tol: float = 0.02) -> bool:
    """True when every plot's cursor line is drawn at ``t`` (s, within ``tol``: about a pixel)."""
    times = kick_plots(page, CURSOR_TIME_JS)
    return bool(times) and all(x is not None and abs(x - t) < tol for x in times)


def test_plots_show_elements_the_kick_leg_unclipped_labels_and_cursors_on_the_timeline(
    designer: Any, page: Any
) -> None:
    """One editor tab's Plots: every joint of the kick leg, the element boundaries and no
    clipped label; then the cursors follow the timeline on a scrub and on playback."""
    tab = open_editor(designer, page)
    plots_tab(page)
    traj = tab.session.preview(validate=False).traj
    leg = list(tab.session.robot.spec.legs.right)  # front_right: the right leg kicks
    titles = kick_plots(page, "c.root.querySelector('.u-title').textContent")
    labels = kick_plots(page, "c.series.slice(1).map(s => s.label)")
    # every joint of the kick leg at once, each labelled, in degrees and in its range
    assert labels[titles.index("Joints (°)")] == ["element", *leg]
    ranges = next(i for i, t in enumerate(titles) if t.startswith("Joints in their range"))
    assert labels[ranges] == ["element", *leg, "lower limit", "upper limit"]
    drawn = kick_plots(page, "Array.from(c.data[5])")  # the knee (after t and element)
    index = tab.session.robot.joint_names.index(leg[3])
    assert drawn[titles.index("Joints (°)")] == pytest.approx(
        np.degrees(traj.q[:, index]), abs=1e-9
    )
    # the element boundaries: dashed lines at each element's start (its number there) and at
    # the kick's end, within a sample and a pixel
    n = len(tab.session.kick.elements)
    numbers = [*(str(i) for i in range(n)), None]

    def boundaries_drawn() -> bool:
        # the page script draws them after the data has arrived: poll (a loaded machine lags)
        lines = kick_plots(
            page,
            "Array.from(c.over.querySelectorAll('.kd-element-boundary'))"
            ".map(l => [c.posToVal(parseFloat(l.style.left), 'x'), l.dataset.element || null])",
        )
        return len(lines) == 5 and all(
            len(drawn) == len(traj.boundaries)
            and np.allclose([x for x, _ in drawn], traj.boundaries, atol=0.03)
            and [e for _, e in drawn] == numbers
            for drawn in lines
        )

    wait_for(boundaries_drawn, "every plot's element boundaries at the elements' starts")
    # no tick label (nor anything else) is cut by a plot's edge (polled: a redraw may be under
    # way)
    wait_for(
        lambda: kick_plots(page, EDGE_INK_JS) == [0] * 5,
        "no ink on the plots' edges",
        state=lambda: f"edge ink {kick_plots(page, EDGE_INK_JS)} in {titles}",
    )
    # the cursors: with the timeline at time 0, then scrubbed and played
    wait_for(lambda: cursors_at(page, 0.0), "the cursors at time 0")
    end = tab.player.h.scrubber.max
    scrub(page, 0.6)  # the user drags the timeline: the plots' cursors go with it
    wait_for(lambda: abs(tab.player.t - 0.6 * end) < 0.05 * end, "the scrub on the server")
    wait_for(lambda: cursors_at(page, tab.player.t), "the cursors at the scrubbed time")
    scrub(page, 0.25)
    wait_for(lambda: abs(tab.player.t - 0.25 * end) < 0.05 * end, "the scrub back")
    wait_for(lambda: cursors_at(page, tab.player.t), "the cursors back with it")
    # playback: the cursors go on with the time the playback moves. Paused halfway (a page
    # drawing software WebGL on a loaded machine may draw a frame every few seconds, so what
    # it shows while playing is not sampled): the cursors stand where the playback stopped.
    # The kick made longer (its first element 5 s): time for the pause on a loaded machine
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 5.0)
    wait_for(lambda: tab.player.h.scrubber.max > end + 4, "the longer kick")
    end = tab.player.h.scrubber.max
    # the page shows the longer kick's timeline (its blocks and its slider) before the click: a
    # click while they are redrawn lands on whatever moved under it (a loaded machine lags)
    wait_for(lambda: abs(page_timeline_seconds(page) - end) < 0.01, "the longer kick's timeline")
    plots_tab(page)
    # to the start with the slider's Home key (a click on the track's very first pixel may land
    # on its border, outside the track)
    page.locator(
        "xpath=//label[normalize-space()='Time (s)']/following::*[@role='slider'][1]"
    ).press("Home")
    wait_for(
        lambda: tab.player.t == 0.0,
        "the scrub to the start",
        state=lambda: f"t {tab.player.t}",
    )
    page.get_by_role("button", name="Play", exact=True).click()
    wait_for(lambda: tab.player.t > 1.0, "the playback past 1 s", timeout=60)
    with tab.lock:  # paused at once (a click could land seconds later in a slow page)
        tab.player.toggle()
        paused = tab.player.t
    assert 1.0 < paused < end - 0.5
    wait_for(lambda: cursors_at(page, paused), "the cursors where the playback paused")
    # played on to the end: the cursors at the end
    page.get_by_role("button", name="Play", exact=True).click()
    wait_for(lambda: not tab.player.playing and tab.player.t >= end - 1e-6, "the end", 60)
    wait_for(lambda: cursors_at(page, end), "the cursors at the end")


def toggle_full_lighting(page: Any, tab: Any) -> None:
    """This designer opens tabs in plain lighting (software WebGL); the toggle turns full
    lighting on and off again."""
    lighting = page.locator(
        "xpath=//label[normalize-space()='Full lighting']/following::input[@type='checkbox'][1]"
    )
    assert not lighting.is_checked() and not tab.view.full_lighting
    lighting.check()
    wait_for(lambda: tab.view.full_lighting, "full lighting")
    lighting.uncheck()
    wait_for(lambda: not tab.view.full_lighting, "plain lighting")


def test_simulated_com_zmp_over_the_plan_and_the_camera_follows_the_ball(
    designer: Any, page: Any
) -> None:
    import types

    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(lambda: locked(tab, tab.sim_visible), "the simulation shown", timeout=180)
    o = tab.simulate.outcome
    # the COM and ZMP plots: the simulated COM and measured ZMP, from the run the Simulate
    # panel shows, over the planned ones and on to the simulation's end (the ball's roll)
    with tab.lock:
        labels = [series.get("label") for series in tab.plots.h.x.series]
        data = [np.asarray(d) for d in tab.plots.h.x.data]
    assert labels[2:4] == ["COM x", "ZMP x"] and labels[-2:] == [
        "simulated COM x",
        "simulated ZMP x",
    ]
    t = data[0]
    assert t[-1] == pytest.approx(o.t[-1], abs=0.011)
    assert data[-2] == pytest.approx(np.interp(t, o.t, o.com[:, 0]))
    measured = np.isfinite(o.zmp[:, 0])
    kick = t <= o.t[measured][-1]
    assert data[-1][kick] == pytest.approx(np.interp(t[kick], o.t[measured], o.zmp[measured, 0]))
    plots_tab(page)
    wait_for(
        lambda: "simulated COM x" in kick_plots(page, "c.series.map(s => s.label)")[0],
        "the simulated COM drawn in the page",
    )
    toggle_full_lighting(page, tab)
    # Follow ball: the camera keeps the simulated ball in view as the kick plays
    camera = tab.client.camera
    start = types.SimpleNamespace(
        position=camera.position.copy(), wxyz=camera.wxyz.copy(), fov=camera.fov
    )
    ball_end = o.ball[-1] + tab.view.sim_offset
    assert not in_view(start, ball_end)  # the ball rolls out of the opening view
    page.locator(
        "xpath=//label[normalize-space()='Follow ball']/following::input[@type='checkbox'][1]"
    ).check()
    wait_for(lambda: tab.player.following, "Follow ball on")
    with tab.lock:
        tab.player.t = 0.0
    page.get_by_role("button", name="Play", exact=True).click()
    ball_start = o.ball[0] + tab.view.sim_offset
    samples: list[tuple[float, bool, int]] = []

    def sample() -> bool:
        if tab.player.playing:
            with tab.lock:
                ball = tab.view.sim_ball.position.copy()
                frame = tab.player.frame
            if np.linalg.norm(ball[:2] - ball_start[:2]) > 0.05:  # kicked, rolling
                samples.append((tab.player.t, in_view(camera, ball, margin=1.0), frame))
        return not tab.player.playing and tab.player.t > o.t[-1] - 0.02

    wait_for(sample, "the playback to the simulation's end", timeout=120)
    assert samples and samples[-1][1] and longest_out_of_view(samples) <= 1, samples
    wait_for(lambda: in_view(camera, ball_end), "the ball at rest in view")
    assert camera.look_at[:2] == pytest.approx(ball_end[:2], abs=0.01)
    # an edit: the simulated curves go with the simulated robot
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.7)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.7, "the edit")
    with tab.lock:
        labels = [series.get("label") for series in tab.plots.h.x.series]
    assert "simulated COM x" not in labels
    assert len(tab.plots.h.x.data[0]) == len(tab.session.preview(validate=False).traj.t)
