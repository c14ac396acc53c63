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
