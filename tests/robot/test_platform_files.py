"""Platform folders read safely: regular files only, messages relative to the platforms folder."""

from __future__ import annotations

import json
import os
import shutil
import threading
from pathlib import Path

import pytest
import trimesh

from designer.cli import main
from designer.errors import KickDesignerError, PlatformError, UnknownRobotError
from designer.robot.platform import DEFAULT_ROBOTS_DIR, list_robots, load_robot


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


# --- files the model names (designer/robot/mjcf_files.py) -----------------------------------------


def _plant(robots: Path, xml: str) -> Path:
    """Add ``xml`` at the top of darwin_op's model (after its ``<compiler>``); its folder."""
    model = robots / "darwin_op" / "model.xml"
    anchor = '<compiler angle="degree" autolimits="true"/>'
    text = model.read_text()
    assert anchor in text
    model.write_text(text.replace(anchor, anchor + "\n  " + xml, 1))
    return robots / "darwin_op"


def _load_promptly(robots: Path) -> BaseException | None:
    """What loading darwin_op from ``robots`` raised (None: it loaded), run in a thread with a
    join timeout as a hang guard (a blocked open never returns; this is not a timing test)."""
    outcome: list[BaseException | None] = []

    def load() -> None:
        try:
            load_robot("darwin_op", robots)
            outcome.append(None)
        except BaseException as exc:  # handed to the test
            outcome.append(exc)

    worker = threading.Thread(target=load, daemon=True)
    worker.start()
    worker.join(timeout=60)
    assert outcome, "loading the robot blocked"
    return outcome[0]


def _refused(robots: Path) -> str:
    error = _load_promptly(robots)
    assert isinstance(error, PlatformError), error
    assert isinstance(error, KickDesignerError)
    text = str(error)
    assert str(robots) not in text  # named relative to the platforms folder
    return text


def test_included_files_and_meshes_inside_the_folder_load(robots: Path) -> None:
    folder = _plant(robots, '<compiler meshdir="parts"/><include file="extra/assets.xml"/>')
    (folder / "extra").mkdir()
    (folder / "extra" / "assets.xml").write_text(
        '<mujoco><asset><mesh name="cube" file="cube.stl"/></asset></mujoco>'
    )
    (folder / "parts").mkdir()
    trimesh.creation.box(extents=(0.02, 0.02, 0.02)).export(folder / "parts" / "cube.stl")
    assert _load_promptly(robots) is None
    assert load_robot("darwin_op", robots).mj_model.nmesh == 1


def test_an_included_fifo_is_refused_without_blocking(robots: Path) -> None:
    folder = _plant(robots, '<include file="extra.xml"/>')
    os.mkfifo(folder / "extra.xml")
    text = _refused(robots)
    assert "darwin_op/model.xml: <include file='extra.xml'>" in text
    assert "(darwin_op/extra.xml) is a FIFO" in text
    assert "must be a regular file inside the platform folder" in text


def test_a_mesh_that_is_a_fifo_is_refused_without_blocking(robots: Path) -> None:
    folder = _plant(robots, '<asset><mesh name="m" file="m.stl"/></asset>')
    os.mkfifo(folder / "m.stl")
    assert "<mesh file='m.stl'> (darwin_op/m.stl) is a FIFO" in _refused(robots)


def test_a_fifo_in_a_nested_include_under_meshdir_is_refused(robots: Path) -> None:
    folder = _plant(robots, '<include file="a.xml"/>')
    (folder / "a.xml").write_text(
        '<mujoco><compiler meshdir="meshes"/><include file="b.xml"/></mujoco>'
    )
    (folder / "b.xml").write_text(
        '<mujoco><asset><hfield name="h" file="h.png"/><texture name="t" type="cube"'
        ' fileright="r.png"/></asset></mujoco>'
    )
    (folder / "meshes").mkdir()
    os.mkfifo(folder / "meshes" / "h.png")
    assert "darwin_op/b.xml: <hfield file='h.png'> (darwin_op/meshes/h.png) is a FIFO" in (
        _refused(robots)
    )
    (folder / "meshes" / "h.png").unlink()
    os.mkfifo(folder / "r.png")  # textures: no texturedir, so beside the model
    assert "<texture fileright='r.png'> (darwin_op/r.png) is a FIFO" in _refused(robots)


@pytest.mark.parametrize(
    ("xml", "reason"),
    [
        ('<include file="../secret.xml"/>', "leads out of its folder"),
        ('<asset><mesh name="m" file="../../secret.stl"/></asset>', "leads out of its folder"),
        ('<asset><mesh name="m" file="/etc/hostname"/></asset>', "is an absolute path"),
        ('<include file="/etc/hostname"/>', "is an absolute path"),
        ('<compiler meshdir="/etc"/>', "<compiler meshdir='/etc'> is an absolute path"),
        ('<asset><skin file="link.skn"/></asset>', "leads out of its folder"),
    ],
)
def test_a_file_outside_the_folder_is_refused(robots: Path, xml: str, reason: str) -> None:
    folder = _plant(robots, xml)
    (robots / "secret.xml").write_text("<mujoco/>")
    (robots.parent / "secret.stl").write_bytes(b"")
    (folder / "link.skn").symlink_to(robots.parent / "secret.stl")
    text = _refused(robots)
    assert text.startswith("darwin_op/model.xml: ") and reason in text, text
    assert "must be a regular file inside the platform folder" in text


@pytest.mark.parametrize(
    ("xml", "fifo"),
    [
        ('<compiler assetdir="a"/><asset><texture name="t" type="2d" file="t.png"/></asset>',
         "a/t.png"),
        ('<compiler texturedir="tx"/><asset><texture name="t" type="2d" file="t.png"/></asset>',
         "tx/t.png"),
        ('<compiler meshdir="m" strippath="true"/><asset><mesh name="m" file="deep/x.stl"/>'
         "</asset>", "m/x.stl"),
    ],
)  # fmt: skip
def test_compiler_folders_are_followed(robots: Path, xml: str, fifo: str) -> None:
    folder = _plant(robots, xml)
    (folder / fifo).parent.mkdir(parents=True, exist_ok=True)
    os.mkfifo(folder / fifo)
    assert f"(darwin_op/{fifo}) is a FIFO" in _refused(robots)


def test_an_include_cycle_is_refused(robots: Path) -> None:
    folder = _plant(robots, '<include file="loop.xml"/>')
    (folder / "loop.xml").write_text('<mujoco><include file="loop.xml"/></mujoco>')
    assert "darwin_op/loop.xml: <include file='loop.xml'>: darwin_op/loop.xml is read twice" in (
        _refused(robots)
    )


@pytest.mark.parametrize("model", ["/etc/hostname", "../../etc/hostname", "../op3/model.xml"])
def test_a_model_path_outside_the_folder_is_refused(robots: Path, model: str) -> None:
    toml = robots / "darwin_op" / "platform.toml"
    text = toml.read_text()
    assert '\nmodel = "model.xml"\n' in text
    toml.write_text(text.replace('\nmodel = "model.xml"\n', f"\nmodel = {model!r}\n", 1))
    message = _refused(robots)
    assert (
        f"darwin_op/platform.toml: model: {model!r} breaks the rule: must be a relative path"
        in (message)
    )
    assert "no absolute path, no '..'" in message


def test_a_model_that_is_a_link_out_of_the_folder_is_refused(robots: Path) -> None:
    model = robots / "darwin_op" / "model.xml"
    model.rename(robots / "elsewhere.xml")
    model.symlink_to(robots / "elsewhere.xml")
    assert "darwin_op/model.xml: leads out of its folder" in _refused(robots)


def test_robots_command_reports_a_blocking_robot_and_lists_the_rest(robots: Path, capsys) -> None:
    shutil.copytree(DEFAULT_ROBOTS_DIR / "op3", robots / "op3")
    folder = _plant(robots, '<asset><mesh name="m" file="m.stl"/></asset>')
    os.mkfifo(folder / "m.stl")
    codes: list[int] = []
    worker = threading.Thread(
        target=lambda: codes.append(main(["robots", "--robots", str(robots), "--json"])),
        daemon=True,
    )
    worker.start()
    worker.join(timeout=60)  # hang guard
    assert codes == [1]
    out = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in out["robots"]] == ["op3"]
    (broken,) = out["broken"]
    assert broken.startswith("darwin_op: darwin_op/model.xml: <mesh file='m.stl'>")
    assert "is a FIFO" in broken
