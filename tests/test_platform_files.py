"""Platform folders read safely: regular files only, messages relative to the platforms folder."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from designer.errors import PlatformError, UnknownRobotError
from designer.platform import DEFAULT_ROBOTS_DIR, list_robots, load_robot


@pytest.fixture
def robots(tmp_path: Path) -> Path:
    root = tmp_path / "robots"
    root.mkdir()
    shutil.copytree(DEFAULT_ROBOTS_DIR / "darwin_op", root / "darwin_op")
    return root


def test_model_that_is_a_fifo_is_refused_not_read(robots: Path) -> None:
    model = robots / "darwin_op" / "model.xml"
    model.unlink()
    os.mkfifo(model)  # MuJoCo's loader would block on it forever
    with pytest.raises(PlatformError) as info:
        load_robot("darwin_op", robots)
    assert "darwin_op/model.xml: is a FIFO" in str(info.value)
    assert str(robots) not in str(info.value)


def test_broken_platform_toml_is_named_relative_to_the_platforms_folder(robots: Path) -> None:
    (robots / "darwin_op" / "platform.toml").write_text("id = [unclosed\n")
    with pytest.raises(PlatformError) as info:
        load_robot("darwin_op", robots)
    assert str(info.value).startswith("darwin_op/platform.toml: ")
    assert str(robots) not in str(info.value)


def test_robot_folder_that_is_a_file(robots: Path) -> None:
    (robots / "filebot").write_text("not a folder")
    assert list_robots(robots) == ["darwin_op"]
    with pytest.raises(UnknownRobotError):
        load_robot("filebot", robots)


# --- [joint_map] ------------------------------------------------------------------------------


def _edit_joint_map(robots: Path, old: str, new: str) -> None:
    toml = robots / "darwin_op" / "platform.toml"
    text = toml.read_text()
    start = text.index("[joint_map]")
    assert old in text[start:], old
    toml.write_text(text[:start] + text[start:].replace(old, new, 1))


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            'l_knee = { name = "L_KNEE", id = 14, sign = -1 }\n',
            "",
            "darwin_op/platform.toml: joint_map.joints: every model joint needs an entry;"
            " missing: l_knee",
        ),
        (
            "l_knee = {",
            "l_kneee = {",
            "darwin_op/platform.toml: joint_map.joints: no joint 'l_kneee' in the model",
        ),
        (
            'name = "R_KNEE"',
            'name = "L_KNEE"',
            "joint_map.joints.r_knee.name: 'L_KNEE' is also l_knee's: each robot joint name once",
        ),
        ("id = 13,", "id = 14,", "joint_map.joints.r_knee.id: 14 is also l_knee's"),
        (
            'name = "L_KNEE", id = 14, sign = -1',
            'name = "L_KNEE", id = 14, sign = 2',
            "joint_map.joints.l_knee.sign: '2' breaks the rule: Input should be -1 or 1",
        ),
        ("tick_centre = 2048\n", "", "units 'ticks' needs tick_centre"),
        ('units = "ticks"', 'units = "rad"', "tick_min, tick_max: only for units 'ticks'"),
        (
            'units = "ticks"',
            'units = "steps"',
            "joint_map.units: 'steps' breaks the rule: Input should be 'rad', 'deg' or 'ticks'",
        ),
        ("tick_centre = 2048", "tick_centre = 5000", "tick_centre 5000: must be within"),
        (
            'name = "L_KNEE"',
            'name = "L KNEE"',
            "joint_map.joints.l_knee.name: 'L KNEE' breaks the rule: String should match pattern",
        ),
        ("sign = -1 }", "sign = -1, offset = 3 }", "Extra inputs are not permitted"),
    ],
)
def test_a_broken_joint_map_is_refused_naming_the_field(
    robots: Path, old: str, new: str, message: str
) -> None:
    _edit_joint_map(robots, old, new)
    with pytest.raises(PlatformError) as info:
        load_robot("darwin_op", robots)
    assert message in str(info.value)
    assert str(robots) not in str(info.value)


def test_a_platform_without_joint_map_loads(robots: Path) -> None:
    """The map is optional (platforms kept outside this repository): exports stay in model
    units."""
    toml = robots / "darwin_op" / "platform.toml"
    text = toml.read_text()
    toml.write_text(text[: text.index("[joint_map]")])
    assert load_robot("darwin_op", robots).joint_map is None
