import json
import os
import stat

import pytest

from designer.errors import KickFileError
from designer.kick import io as kick_io
from designer.kick.io import FORMAT, dump_kick, kick_schema, load_kick, parse_kick, save_kick

from ..conftest import KICKS, ROOT

BAD = ROOT / "tests" / "bad_kicks"

# file -> (exact JSON path reported, a fragment of the rule)
FILE_LEVEL = {
    "malformed": ("", "malformed JSON at line 41 column 25"),
    "duplicate_key": ("elements[1].duration", "duplicate key 'duration'"),
    "unknown_field": ("elements[2].right_foot.zz", "unknown field 'zz'"),
    "missing_field": ("elements[1].torso", "missing required field 'torso'"),
    "wrong_type": ("elements[3].right_foot.x", "valid number (got '0.02')"),
    "nan": ("elements[1].right_foot.z", "finite number (got nan)"),
    "infinity": ("elements[0].duration", "finite number (got inf)"),
    "zero_duration": ("elements[4].duration", "0.0 s breaks the rule: must be > 0.0 s"),
    "absurd_duration": ("elements[4].duration", "120.0 s breaks the rule: must be ≤ 10.0 s"),
    "angle_out_of_range": ("elements[5].torso.pitch", "200.0° breaks the rule: must be ≤ 180.0°"),
    "empty_elements": ("elements", "at least 1 item"),
    "unknown_format": ("format", "unknown format version 'kick-designer.kick/9'"),
    "bad_support": ("elements[0].support", "'left', 'right' or 'double' (got 'both')"),
    "bad_type": ("type", "'stationary', 'walk_kick' or 'preview'"),
    "top_level_extra": ("author", "unknown field 'author'"),
    "bool_as_number": ("elements[0].torso.roll", "valid number (got True)"),
}


@pytest.mark.parametrize("name", sorted(FILE_LEVEL))
def test_bad_file_reports_exact_path(name):
    path, fragment = FILE_LEVEL[name]
    with pytest.raises(KickFileError) as info:
        load_kick(BAD / f"{name}.json")
    problems = info.value.problems
    assert [p.path for p in problems if fragment in p.message] == [path], problems


def test_every_problem_is_reported_not_just_the_first():
    doc = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())
    doc["elements"][0]["duration"] = -1
    doc["elements"][2]["torso"]["yaw"] = 999
    doc["kick_foot"] = "middle"
    with pytest.raises(KickFileError) as info:
        parse_kick(json.dumps(doc))
    paths = {p.path for p in info.value.problems}
    assert paths == {"elements[0].duration", "elements[2].torso.yaw", "kick_foot"}


def test_file_over_one_mebibyte_is_refused(tmp_path):
    big = tmp_path / "big.json"
    big.write_text(" " * (kick_io.MAX_FILE_BYTES + 1))
    with pytest.raises(KickFileError, match="limit is 1048576"):
        load_kick(big)


def test_round_trip_is_identity_and_stable(tmp_path, front_right):
    out = tmp_path / "k.json"
    save_kick(front_right, out)
    again = load_kick(out)
    assert again == front_right
    text = out.read_text()
    assert text == dump_kick(again)
    assert text.endswith("}\n") and '\n  "format"' in text
    assert list(json.loads(text)) == [
        "format",
        "name",
        "robot",
        "type",
        "kick_foot",
        "description",
        "elements",
    ]


def test_shipped_files_are_in_saved_form():
    for path in KICKS.rglob("*.json"):
        hidden = any(part.startswith(".") for part in path.relative_to(KICKS).parts)
        if path.name == "kick.schema.json" or hidden:  # .history/, .results/: the server's
            continue
        assert path.read_text() == dump_kick(load_kick(path)), path


def test_float_noise_is_removed(front_right):
    el = front_right.elements[0]
    noisy = el.model_copy(update={"duration": 0.1 + 0.2})
    kick = front_right.model_copy(update={"elements": [noisy]})
    assert '"duration": 0.3,' in dump_kick(kick)


def test_atomic_save_keeps_old_file_when_writing_fails(tmp_path, front_right, monkeypatch):
    out = tmp_path / "k.json"
    save_kick(front_right, out)
    before = out.read_bytes()

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(kick_io.os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        save_kick(front_right.model_copy(update={"description": "changed"}), out)
    assert out.read_bytes() == before
    assert os.listdir(tmp_path) == ["k.json"]  # no temporary file left behind


def test_schema_has_units_and_matches_published_copy():
    schema = kick_schema()
    pose = schema["$defs"]["Pose"]["properties"]
    assert "metres" in pose["x"]["description"] and "degrees" in pose["yaw"]["description"]
    element = schema["$defs"]["Element"]["properties"]
    assert "seconds" in element["duration"]["description"]
    assert FORMAT in schema["properties"]["format"]["enum"]
    published = json.loads((ROOT / "kicks" / "kick.schema.json").read_text())
    assert published == schema


# ---------------------------------------------------------------------------- hostile input


def _front_right_text() -> str:
    return (KICKS / "darwin_op" / "front_right.json").read_text()


def test_deep_nesting_is_a_problem_not_a_recursion_error():
    for text in ("[" * 10_000 + "]" * 10_000, "{" + '"a":' * 0 + "[" * 100_000):
        with pytest.raises(KickFileError) as info:
            parse_kick(text)
        (problem,) = info.value.problems
        assert f"nesting deeper than {kick_io.MAX_JSON_DEPTH} levels" in problem.message


def test_deep_nesting_inside_a_field_names_the_field():
    deep = "[" * 1000 + "]" * 1000
    text = _front_right_text().replace('"description": "', f'"description": {deep}, "x": "', 1)
    with pytest.raises(KickFileError) as info:
        parse_kick(text)
    (problem,) = info.value.problems
    assert problem.path.startswith("description[0]")
    assert "nesting deeper than" in problem.message
    # a bracket inside a string is text, not nesting
    doc = json.loads(_front_right_text())
    for text in ("]" * 50 + "[" * 50, '"\\' + "[" * 50 + '\\"'):  # quotes, backslashes
        doc["description"] = text
        assert parse_kick(json.dumps(doc)).description == text


def test_huge_numbers_name_their_path_and_the_rule():
    doc = json.loads(_front_right_text())
    doc["elements"][2]["torso"]["x"] = 12345
    text = json.dumps(doc).replace("12345", "1" * 5000, 1)
    with pytest.raises(KickFileError) as info:
        parse_kick(text)
    (problem,) = info.value.problems
    assert problem.path == "elements[2].torso.x" and problem.element == 2
    assert f"numbers may have at most {kick_io.MAX_NUMBER_DIGITS} digits" in problem.message
    assert len(problem.message) < 200
    text = json.dumps(doc).replace("12345", "0." + "3" * 5000, 1)
    with pytest.raises(KickFileError, match="at most 64 digits"):
        parse_kick(text)
    with pytest.raises(KickFileError, match="5000 digits"):
        parse_kick("9" * 5000)


def test_problem_count_and_excerpts_are_capped():
    dup = "{" + ",".join(['"a":1'] * 100_000) + "}"
    with pytest.raises(KickFileError) as info:
        parse_kick(dup)
    problems = info.value.problems
    assert len(problems) == kick_io.MAX_PROBLEMS + 1
    assert "more problems" in problems[-1].message
    assert len(str(info.value)) < 10_000
    doc = json.loads(_front_right_text())
    doc["elements"][0]["label"] = "x" * 300_000
    doc["name"] = "Y" * 300_000
    doc["z" * 100_000] = 1
    with pytest.raises(KickFileError) as info:
        parse_kick(json.dumps(doc))
    for p in info.value.problems:
        assert len(p.message) < 400 and len(p.path) < 200, p


def test_lone_surrogate_text_is_a_kick_file_error():
    with pytest.raises(KickFileError, match="not UTF-8"):
        parse_kick('{"name": "\ud800"}')


def test_fifo_and_folder_are_refused_without_reading(tmp_path):
    from designer.files import FileAccessError

    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    with pytest.raises(FileAccessError, match="FIFO"):
        load_kick(fifo)  # would block forever in read_bytes()
    (tmp_path / "dir.json").mkdir()
    with pytest.raises(FileAccessError, match="folder"):
        load_kick(tmp_path / "dir.json")
    with pytest.raises(FileAccessError, match="no such file"):
        load_kick(tmp_path / "missing.json")
    loop = tmp_path / "loop.json"
    loop.symlink_to(loop)
    with pytest.raises(FileAccessError, match="loop"):
        load_kick(loop)


def test_huge_sparse_file_is_refused_by_its_size(tmp_path):
    huge = tmp_path / "huge.json"
    with open(huge, "wb") as f:
        f.truncate(2 * 1024**3)
    with pytest.raises(KickFileError, match="2147483648 bytes, the limit is 1048576"):
        load_kick(huge)


def test_save_keeps_the_replaced_mode_else_the_umask_default(tmp_path, front_right):
    out = tmp_path / "k.json"
    old = os.umask(0o022)
    try:
        save_kick(front_right, out)
        assert stat.S_IMODE(out.stat().st_mode) == 0o644  # mkstemp's 0600 before
        out.chmod(0o664)
        save_kick(front_right.model_copy(update={"description": "changed"}), out)
        assert stat.S_IMODE(out.stat().st_mode) == 0o664
        assert load_kick(out).description == "changed"
    finally:
        os.umask(old)


def test_save_refuses_a_link_and_a_missing_folder(tmp_path, front_right):
    from designer.files import FileAccessError

    target = tmp_path / "target.json"
    target.write_text("keep me")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    with pytest.raises(FileAccessError, match="symbolic link"):
        save_kick(front_right, link)
    assert target.read_text() == "keep me" and link.is_symlink()
    with pytest.raises(FileAccessError, match="does not exist"):
        save_kick(front_right, tmp_path / "no" / "such" / "k.json")
    assert not (tmp_path / "no").exists()


def _v3(doc: dict) -> dict:
    """``doc`` (a format 1 kick) as format 3 with a step element, joint offsets and the rules."""
    doc = json.loads(json.dumps(doc))
    doc["format"] = "kick-designer.kick/3"
    doc["beyond_reach"] = "straighten"
    doc["joint_speed"] = "saturate"
    doc["elements"][1]["profile"] = "step"
    doc["elements"][2]["profile"] = "linear"
    doc["elements"][1]["joint_offsets"] = {"r_hip_roll": -5.0}
    return doc


def test_format_3_loads_saves_stably_and_earlier_files_are_written_as_before():
    doc = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())
    v1 = parse_kick(json.dumps(doc))
    assert v1.beyond_reach == "refuse" and v1.joint_speed == "limit"
    text = dump_kick(v1)
    assert "beyond_reach" not in text and "joint_offsets" not in text and "joint_speed" not in text
    v3 = parse_kick(json.dumps(_v3(doc)))
    assert v3.elements[1].profile == "step" and v3.elements[1].joint_offsets == {"r_hip_roll": -5.0}
    assert v3.beyond_reach == "straighten" and v3.joint_speed == "saturate"
    saved = dump_kick(v3)
    assert dump_kick(parse_kick(saved)) == saved
    assert '"beyond_reach": "straighten"' in saved and '"joint_offsets"' in saved
    assert '"joint_offsets"' not in json.dumps(json.loads(saved)["elements"][0])


def test_format_3_fields_in_an_earlier_version_are_refused_by_name():
    doc = _v3(json.loads((KICKS / "darwin_op" / "front_right.json").read_text()))
    doc["format"] = FORMAT
    with pytest.raises(KickFileError) as info:
        parse_kick(json.dumps(doc))
    found = {p.path: p.message for p in info.value.problems}
    assert set(found) == {
        "beyond_reach",
        "joint_speed",
        "elements[1].profile",
        "elements[1].joint_offsets",
        "elements[2].profile",
    }
    assert all("needs format 'kick-designer.kick/3'" in m for m in found.values())
    doc["format"] = "kick-designer.kick/3"
    doc["elements"][1]["joint_offsets"] = {"r_hip_roll": 200.0}
    with pytest.raises(KickFileError, match=r"200\.0° breaks the rule"):
        parse_kick(json.dumps(doc))


def _v4(doc: dict) -> dict:
    """``doc`` (a format 1 darwin_op kick) as format 4 with arm and head targets."""
    doc = json.loads(json.dumps(doc))
    doc["format"] = "kick-designer.kick/4"
    doc["elements"][1]["joint_targets"] = {"l_sho_pitch": -30.0, "r_sho_roll": -40.0}
    doc["elements"][2]["joint_targets"] = {"head_pan": 12.5}
    return doc


def test_format_4_joint_targets_round_trip_and_old_files_have_none():
    doc = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())
    old = parse_kick(json.dumps(doc))
    assert all(e.joint_targets == {} for e in old.elements)
    assert "joint_targets" not in dump_kick(old)
    v4 = parse_kick(json.dumps(_v4(doc)))
    assert v4.elements[1].joint_targets == {"l_sho_pitch": -30.0, "r_sho_roll": -40.0}
    saved = dump_kick(v4)
    assert dump_kick(parse_kick(saved)) == saved
    assert parse_kick(saved) == v4
    assert '"joint_targets"' not in json.dumps(json.loads(saved)["elements"][0])
    # format 3's fields are format 4's too
    v34 = _v3(doc) | {"format": "kick-designer.kick/4"}
    assert parse_kick(json.dumps(v34)).elements[1].joint_offsets == {"r_hip_roll": -5.0}


def test_joint_targets_in_format_3_are_refused_by_name_and_degrees_bounded():
    doc = _v4(json.loads((KICKS / "darwin_op" / "front_right.json").read_text()))
    doc["format"] = "kick-designer.kick/3"
    with pytest.raises(KickFileError) as info:
        parse_kick(json.dumps(doc))
    found = {p.path: p.message for p in info.value.problems}
    assert set(found) == {"elements[1].joint_targets", "elements[2].joint_targets"}
    assert all("need format 'kick-designer.kick/4'" in m for m in found.values())
    doc["format"] = "kick-designer.kick/4"
    doc["elements"][1]["joint_targets"] = {"l_sho_pitch": -181.0}
    rule = r"joint_targets\.l_sho_pitch: -181\.0° breaks the rule"
    with pytest.raises(KickFileError, match=rule):
        parse_kick(json.dumps(doc))


def test_schema_gives_joint_targets_in_degrees_per_joint_name():
    element = kick_schema()["$defs"]["Element"]["properties"]["joint_targets"]
    (per_joint,) = element["patternProperties"].values()
    assert "degrees" in per_joint["description"] and per_joint["maximum"] == 180.0
    assert "format 4" in element["description"]
