"""Via poses (format 4): loading, saving, the rules, refusal in earlier versions."""

from __future__ import annotations

import json

import pytest

from designer.errors import KickFileError
from designer.kick.io import (
    FORMAT_V3,
    dump_kick,
    kick_from_dict,
    kick_schema,
    load_kick,
    parse_kick,
)
from tests.conftest import KICKS
from tests.kick.via_helpers import via_doc, with_via


def problems(doc):
    with pytest.raises(KickFileError) as info:
        kick_from_dict(doc)
    return {p.path: p.message for p in info.value.problems}


def test_via_round_trip_is_stable(front_right):
    kick = with_via(front_right, 4, "right_foot", 0.5, z=0.02)
    kick = kick_from_dict(via_doc(kick, 4, "torso", 0.25, x=0.01))
    text = dump_kick(kick)
    again = parse_kick(text)
    assert again == kick and dump_kick(again) == text
    saved = json.loads(text)
    assert saved["format"] == "kick-designer.kick/4"
    via = saved["elements"][4]["via"]
    assert [(v["t"], v["body"]) for v in via] == [(0.5, "right_foot"), (0.25, "torso")]
    assert via[0]["pose"]["z"] == pytest.approx(front_right.elements[4].right_foot.z + 0.02)
    assert all("via" not in e for i, e in enumerate(saved["elements"]) if i != 4)


def test_old_files_load_and_save_unchanged():
    for path in sorted(KICKS.glob("*/*.json")):
        if path.name == "kick.schema.json":
            continue
        text = path.read_text()
        kick = load_kick(path)
        assert all(not e.via for e in kick.elements)
        assert dump_kick(kick) == text, path


@pytest.mark.parametrize("fmt", ["kick-designer.kick/1", "kick-designer.kick/2", FORMAT_V3])
def test_via_in_an_earlier_version_is_refused_by_name(front_right, fmt):
    doc = via_doc(front_right, 4, "right_foot", 0.5)
    doc["format"] = fmt
    found = problems(doc)
    assert found == {
        "elements[4].via": f"via poses need format 'kick-designer.kick/4' (the file says {fmt!r})"
    }


def test_via_rules_name_the_field_value_and_rule(front_right):
    doc = via_doc(front_right, 4, "right_foot", 0.5)
    doc["elements"][4]["via"][0]["t"] = 1.0
    assert problems(doc) == {"elements[4].via[0].t": "1.0 breaks the rule: must be ≤ 0.99"}
    doc = via_doc(front_right, 4, "left_foot", 0.5)  # the support foot of element 4
    assert (
        "'left_foot' stands on the ground in this element (support 'left')"
        in problems(doc)["elements[4].via[0].body"]
    )
    doc = via_doc(front_right, 0, "right_foot", 0.5)  # double support: the torso only
    assert "via poses are for 'torso'" in problems(doc)["elements[0].via[0].body"]
    doc = via_doc(front_right, 3, "right_foot", 0.5)  # the joint-space swing
    assert problems(doc) == {
        "elements[3].profile": "'joint_swing' with via poses: an element with via poses has "
        "profile 'smooth' or 'swing'"
    }
    doc = via_doc(with_via(front_right, 4, "right_foot", 0.5), 4, "right_foot", 0.505)
    assert (
        "0.505 breaks the rule: a body's via times increase, each at least 0.01 after"
        in (problems(doc)["elements[4].via[1].t"])
    )
    doc = via_doc(front_right, 4, "right_foot", 0.5)
    doc["type"] = "preview"
    assert "via poses in a 'preview' kick" in problems(doc)["elements[4].via"]
    doc = via_doc(front_right, 4, "right_foot", 0.5)
    doc["elements"][4]["via"][0]["pose"]["pitch"] = 200.0
    assert problems(doc) == {
        "elements[4].via[0].pose.pitch": "200.0° breaks the rule: must be ≤ 180.0°"
    }


def test_schema_states_the_via_field_with_units_and_frame():
    defs = kick_schema()["$defs"]
    via = defs["Element"]["properties"]["via"]
    assert "format 4" in via["description"] and "stance frame" in via["description"]
    assert "metres and degrees" in defs["ViaPose"]["properties"]["pose"]["description"]
    assert "fraction" in defs["ViaPose"]["properties"]["t"]["description"]
