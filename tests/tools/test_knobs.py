"""The knobs a search changes (designer/tools/knobs.py): per kick type, chosen by hand, set."""

from __future__ import annotations

import pytest

from designer.errors import KickFileError, TuneError
from designer.kick.io import Kick, load_kick
from designer.tools.knobs import (
    WALK_SPANS,
    default_knobs,
    get_value,
    parse_knob,
    values,
    walk_knobs,
    walk_rule,
    with_values,
)

from ..conftest import KICKS

WALK = KICKS / "darwin_op" / "walk_front_right.json"
PREVIEW = KICKS / "darwin_op" / "preview_front_right.json"


def test_a_walk_kicks_knobs_are_its_walk_section_around_its_values() -> None:
    kick = load_kick(WALK)
    ks = default_knobs(kick)
    assert [k.path for k in ks] == list(WALK_SPANS)
    now = values(kick, ks)
    for k, v in zip(ks, now, strict=True):
        assert k.low <= v <= k.high and k.high > k.low
    height = next(k for k in ks if k.path.endswith("swing.height"))
    assert height.unit == "m" and height.high - height.low == pytest.approx(0.02)
    assert kick.walk is not None
    assert now[[k.path for k in ks].index("walk.kick_step.period")] == kick.walk.kick_step.period


def test_a_preview_kicks_knobs_are_its_wind_up_and_strike() -> None:
    kick = load_kick(PREVIEW)
    paths = [k.path for k in default_knobs(kick)]
    assert "elements[2].right_foot.x" in paths and "elements[2].duration" in paths
    assert "elements[1].torso.pitch" in paths and not any("left_foot" in p for p in paths)


def test_with_values_sets_exactly_the_knobs(front_right: Kick) -> None:
    ks = (parse_knob(front_right, "elements[3].right_foot.x=-0.01:0.02"),)
    assert ks[0].unit == "m" and (ks[0].low, ks[0].high) == (-0.01, 0.02)
    moved = with_values(front_right, ks, [0.0123456])
    before, after = front_right.model_dump(), moved.model_dump()
    assert get_value(after, ks[0].path) == 0.01235  # rounded to 10 µm
    after["elements"][3]["right_foot"]["x"] = before["elements"][3]["right_foot"]["x"]
    assert before == after
    walk = load_kick(WALK)
    k = parse_knob(walk, "walk.kick_step.swing.strike_phase=0.4:0.8")
    spec = with_values(walk, (k,), [0.55]).walk
    assert spec is not None and spec.kick_step.swing.strike_phase == 0.55
    with pytest.raises(KickFileError):  # the file's own rules still hold
        with_values(walk, (parse_knob(walk, "walk.kick_step.period=0:1"),), [0.0])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("elements[3].right_foot.x", "must be PATH=LOW:HIGH"),
        ("elements[3].right_foot.x=0.02:0.01", "LOW 0.02 must be below HIGH 0.01"),
        ("elements[3].right_foot.x=a:0.01", "LOW and HIGH must be numbers"),
        ("elements[9].right_foot.x=0:0.01", "the kick has no"),
        ("elements[3].right_foot.q=0:0.01", "no field 'q'"),
        ("elements[3].support=0:1", "is not a number"),
        ("elements[3].right foot=0:1", "is not a field name"),
    ],
)
def test_a_bad_knob_is_refused_by_name(front_right: Kick, text: str, message: str) -> None:
    with pytest.raises(TuneError, match=message.replace("[", r"\[")):
        parse_knob(front_right, text)


def test_a_walk_kicks_ranges_are_clipped_to_the_files_rules() -> None:
    """Wide spans stop at the walk section's own bounds (read from its model), so a candidate
    at either end of every range still loads."""
    kick = load_kick(WALK)
    assert walk_rule("walk.kick_step.swing.strike_phase") == pytest.approx((1e-4, 1 - 1e-4))
    assert walk_rule("walk.kick_step.swing.height") == (0.0, 0.15)
    wide = walk_knobs(kick, scale=100.0)
    for k in wide:
        assert (k.low, k.high) == walk_rule(k.path)
    for end in ("low", "high"):
        with_values(kick, wide, [getattr(k, end) for k in wide])  # loads: no KickFileError
