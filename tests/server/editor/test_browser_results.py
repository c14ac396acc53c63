"""Real-browser tests (Debian's Chromium, Playwright) of the editor's results and files: the
joint-trajectory export as a plain download, the readable history with its diff, the trials
table with one trial played back, and the rendered video download. Same set-up as
``tests/server/editor/test_browser.py`` (its fixtures)."""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from typing import Any

import pytest

from designer.kick.io import parse_kick
from designer.motion.interpolate import sample_times
from server.editor.sim_markdown import run_label as simulation_label

from ...conftest import wait_for
from .test_browser import (
    PAGE_WAIT_MS,
    browser,
    designer,
    file_tab,
    locked,
    open_editor,
    page,
    set_number,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, imported for pytest


@pytest.fixture(autouse=True)
def patient(page: Any) -> None:
    """A hang guard, not a timing bar: with software WebGL on 2 loaded cores an input can take
    over 30 s (Playwright's default) to settle after a tab switch."""
    page.set_default_timeout(PAGE_WAIT_MS)


def choose(page: Any, label: str, option: str) -> None:
    """Pick ``option`` in the viser dropdown labelled ``label``."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option).click()


def test_kick_download_and_the_export_button_send_plain_files(designer: Any, page: Any) -> None:
    """One editor tab's File tab: the kick's download is the kick; the export button sends
    the joint trajectory as CSV, then as ROS 2 YAML in the robot's units."""
    tab = open_editor(designer, page)
    file_tab(page)
    with page.expect_download(timeout=60000) as info:
        page.get_by_role("button", name="Download", exact=True).click()
    kick = parse_kick(Path(info.value.path()).read_bytes())
    assert kick == tab.session.kick
    page.get_by_text("Export joint trajectory", exact=True).first.click()  # open the folder
    set_number(page, "Rate (Hz)", 50)
    wait_for(lambda: tab.export.h.rate.value == 50, "the typed rate")
    with page.expect_download(timeout=60000) as info:
        page.get_by_role("button", name="Export trajectory", exact=True).click()
    download = info.value
    assert download.suggested_filename == "darwin_op_front_right.csv"
    text = Path(download.path()).read_text()
    rows = list(csv.reader(io.StringIO(text)))
    names = list(tab.session.robot.joint_names)
    assert rows[0] == ["time", *names]
    duration = tab.session.kick.duration
    # duration × rate + 1 samples (and the end instant when it falls between two)
    assert len(rows) - 1 == len(sample_times(duration, 50))
    assert math.floor(duration * 50) + 1 <= len(rows) - 1 <= math.floor(duration * 50) + 2
    assert abs(float(rows[-1][0]) - duration) < 1e-6
    # robot units in ROS 2 YAML: the robot's own joint names
    choose(page, "Format", "ROS 2 JointTrajectory (YAML)")
    choose(page, "Units", "robot (its joint names, signs and servo units)")
    with page.expect_download(timeout=60000) as info:
        page.get_by_role("button", name="Export trajectory", exact=True).click()
    ros = info.value
    assert ros.suggested_filename.endswith(".yaml")
    import yaml

    doc = yaml.safe_load(Path(ros.path()).read_text())
    joint_map = tab.session.robot.joint_map
    assert joint_map is not None
    robot_names = list(joint_map.names)
    assert doc["joint_names"] == robot_names
    assert len(doc["points"]) == len(rows) - 1


def test_history_shows_time_action_and_a_diff_before_restore(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    old_duration = tab.session.kick.elements[0].duration
    set_number(page, "Duration (s)", 0.85)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.85, "the duration edit")
    file_tab(page)
    page.get_by_role("button", name="Save", exact=True).first.click()
    wait_for(lambda: not tab.session.dirty, "the save")
    page.get_by_text("History", exact=True).first.click()  # open the folder
    # the newest entry: the version the save replaced, with a readable UTC time
    version = page.get_by_label("Version", exact=True)
    wait_for(
        lambda: re.search(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC", version.input_value()),
        "a readable time in the history",
    )
    # what Restore would change, old (the editor) → new (that version), before restoring
    page.get_by_text(f"0.85 → {old_duration:g}").first.wait_for(timeout=30000)
    page.get_by_text("element 0").first.wait_for(timeout=30000)
    page.get_by_role("button", name="Restore into the editor", exact=True).click()
    wait_for(lambda: tab.session.kick.elements[0].duration == old_duration, "the restore")
    page.get_by_role("button", name="Save", exact=True).first.click()
    wait_for(lambda: not tab.session.dirty, "the second save")
    # the version saved after the edit now lists with the action that made it
    wait_for(
        lambda: any("save" in o and "UTC" in o for o in tab.files.h.history.options),
        "the action in the history",
    )
    labels = list(tab.files.h.history.options)
    assert any("restore" in o for o in labels) or any("· save ·" in o for o in labels), labels


def test_trials_table_plays_one_trial_back_and_renders_its_video(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 3)
    set_number(page, "Seed", 7)
    wait_for(lambda: tab.simulate.h.trials.value == 3 and tab.simulate.h.seed.value == 7, "trials")
    page.get_by_role("button", name="Simulate", exact=True).click()
    # a long run can be cancelled: the button shows while it runs
    page.get_by_role("button", name="Cancel simulation", exact=True).wait_for(timeout=30000)
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the trials", timeout=300
    )
    o = tab.simulate.outcome
    assert o is not None and len(o.trials) == 3
    # the table of runs: one row per trial, with the figures and the perturbation
    page.get_by_text("Runs", exact=True).first.wait_for(timeout=30000)
    row = page.locator("tr").filter(has_text="trial 2").first
    row.wait_for(timeout=30000)
    assert f"{o.trials[1].distance_m:.2f}" in row.inner_text()
    perturbation = page.locator("li").filter(has_text="trial 2: push").first
    perturbation.wait_for(timeout=30000)
    assert "friction ×" in perturbation.inner_text()
    # play trial 2 back: re-simulated from seed 7, index 1 — the same run as its row
    choose(page, "Run", simulation_label(o, 1))
    page.get_by_role("button", name="Play back this run", exact=True).click()
    wait_for(
        lambda: locked(
            tab, lambda: tab.simulate.outcome is not None and tab.simulate.outcome.shown == 1
        ),
        "trial 2 played back",
        timeout=300,
    )
    again = tab.simulate.outcome
    assert again is not None and again.shown_result is not None
    assert again.shown_result.to_json() == o.trials[1].to_json()
    assert again.t is not None and tab.sim_visible()
    assert tab.player.h.scrubber.max >= float(again.t[-1]) - 0.05  # the timeline holds it
    page.get_by_text("Played back: trial 2").first.wait_for(timeout=30000)
    # render that run: an MP4 arrives as a download, and plays in the page
    choose(page, "Video size", "320 × 240")
    with page.expect_download(timeout=600000) as info:
        page.get_by_role("button", name="Render video", exact=True).click()
    video = info.value
    assert video.suggested_filename == "darwin_op_front_right_trial2.mp4"
    data = Path(video.path()).read_bytes()
    assert data[4:8] == b"ftyp"  # an MP4 (ISO base media) file
    page.locator("video").first.wait_for(state="attached", timeout=30000)
    assert tab.simulate.video is not None and tab.simulate.video.data == data
    assert designer.context.jobs.running == 0  # every compute slot given back


def press(page: Any, name: str) -> None:
    """Click the button ``name`` once it shows, without Playwright's wait for a still layout: a
    Cancel button sits under a progress bar that moves with every update."""
    button = page.get_by_role("button", name=name, exact=True)
    button.wait_for(state="visible")
    button.dispatch_event("click")


def test_cancel_a_long_trials_run_and_a_video(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 20)
    wait_for(lambda: tab.simulate.h.trials.value == 20, "the trials")
    page.get_by_role("button", name="Simulate", exact=True).click()
    press(page, "Cancel simulation")
    page.get_by_text("simulation cancelled").first.wait_for(timeout=300000)
    assert tab.simulate.outcome is None
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot given back")
    # one run, then a video of it, cancelled: no file is sent
    set_number(page, "Trials", 1)
    wait_for(lambda: tab.simulate.h.trials.value == 1, "one trial")
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the simulation", timeout=300
    )
    choose(page, "Video size", "640 × 480")
    page.get_by_role("button", name="Render video", exact=True).click(timeout=60000)
    press(page, "Cancel video")
    page.get_by_text("video cancelled").first.wait_for(timeout=300000)
    assert tab.simulate.video is None
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot given back")
