"""Retargeting kicks between platforms: scaling, then fitting within the new robot's limits,
validated there (every shipped stationary kick to every other platform)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from designer.kick.io import Kick, kick_from_dict, load_kick
from designer.robot.platform import Robot, list_robots, load_robot
from designer.tools.retarget import fit_kick, retarget, scale_kick, stance_width
from designer.validate.report import check_support, validate_kick

from ..conftest import KICKS
from ..kick.via_helpers import with_via

OTHERS = [r for r in list_robots() if r != "darwin_op"]
NUMERIC = {r for r in list_robots() if load_robot(r).spec.legs.ik == "numeric"}


def _stationary() -> list[Path]:
    return sorted(
        p for p in KICKS.glob("*/*.json") if json.loads(p.read_text())["type"] == "stationary"
    )


# every shipped stationary kick to every other analytic-IK platform; to the numeric-IK ones
# (up to 20 s a pair) the reference platform's right kicks (front and side: the left kicks
# are their mirrors, tests/kick/test_mirror.py), darwin_op/front_right -> nao in
# test_darwin_to_nao_was_unreachable_and_is_fitted. Every pair (the left kicks and the other
# platforms' to nao and nimbro_op2x too) is retargeted by ``kick-designer bench --only
# retarget`` (retarget_matrix_valid of retarget_matrix_pairs)
MATRIX = [
    (path, dst)
    for path in _stationary()
    for dst in list_robots()
    if dst != path.parent.name
    and not (
        dst in NUMERIC
        and (
            path.stem.endswith("_left")
            or path.parent.name != "darwin_op"
            or (path.stem, dst) == ("front_right", "nao")
        )
    )
]


def test_same_robot_is_identity(front_right: Kick, darwin: Robot) -> None:
    out = scale_kick(front_right, darwin, darwin)
    for a, b in zip(out.elements, front_right.elements, strict=True):
        for body in ("left_foot", "torso", "right_foot"):
            assert a.pose(body).as_tuple() == pytest.approx(b.pose(body).as_tuple(), abs=1e-12)
    fitted = retarget(front_right, darwin, darwin)
    assert fitted.ok and fitted.adjustments == ()  # a valid kick is left as it is
    assert fitted.kick.elements == front_right.elements


@pytest.mark.parametrize("dst_id", OTHERS)
def test_scaled_by_leg_length_and_width(front_right: Kick, darwin: Robot, dst_id: str) -> None:
    dst = load_robot(dst_id)
    out = scale_kick(front_right, darwin, dst)
    assert out.robot == dst_id
    kick_from_dict(out.model_dump(mode="json"))  # still a valid kick file
    s = dst.leg_length / darwin.leg_length
    w = stance_width(dst) / stance_width(darwin)
    for a, b in zip(out.elements, front_right.elements, strict=True):
        assert a.duration == b.duration
        src_st = darwin.stance_pose("right_foot")
        dst_st = dst.stance_pose("right_foot")
        pa, pb = a.right_foot, b.right_foot
        assert pa.x - dst_st.x == pytest.approx((pb.x - src_st.x) * s)
        assert pa.z - dst_st.z == pytest.approx((pb.z - src_st.z) * s)
        assert pa.y - dst_st.y == pytest.approx((pb.y - src_st.y) * w)
        assert pa.pitch - dst_st.pitch == pytest.approx(pb.pitch - src_st.pitch)
        t_src, t_dst = darwin.stance_pose("torso"), dst.stance_pose("torso")
        assert a.torso.z - t_dst.z == pytest.approx((b.torso.z - t_src.z) * s)
    # the supporting feet stay put on the new robot: no support errors
    assert check_support(out, dst) == []


def test_scale_time_uses_froude(front_right: Kick, darwin: Robot) -> None:
    dst = load_robot(OTHERS[0]) if OTHERS else darwin
    out = scale_kick(front_right, darwin, dst, scale_time=True, name="scaled")
    s = dst.leg_length / darwin.leg_length
    assert out.name == "scaled"
    assert out.duration == pytest.approx(front_right.duration * math.sqrt(s))


@pytest.mark.parametrize(
    ("path", "dst_id"), MATRIX, ids=[f"{p.parent.name}/{p.stem}->{d}" for p, d in MATRIX]
)
def test_every_shipped_kick_retargets_to_a_valid_kick(path: Path, dst_id: str) -> None:
    kick = load_kick(path)
    src, dst = load_robot(kick.robot), load_robot(dst_id)
    result = retarget(kick, src, dst)
    assert result.kick.robot == dst_id
    again = validate_kick(result.kick, dst)  # what validate says of the kick handed back
    assert again.ok, [p.format() for p in again.errors]
    assert result.report.to_json() == again.to_json()
    assert result.unresolved == ()
    kick_from_dict(result.kick.model_dump(mode="json"))  # a well-formed file
    scaled = scale_kick(kick, src, dst)
    if not validate_kick(scaled, dst).ok:  # it had to be fitted: each change is said
        assert result.adjustments
        assert all(a.startswith("elements[") for a in result.adjustments)
        assert "Fitted to" in result.kick.description


def test_darwin_to_nao_was_unreachable_and_is_fitted(front_right: Kick, darwin: Robot) -> None:
    nao = load_robot("nao")
    scaled = validate_kick(scale_kick(front_right, darwin, nao), nao)
    assert sum("unreachable for nao" in p.message for p in scaled.errors) == 14
    result = retarget(front_right, darwin, nao)
    assert result.ok
    # what the matrix test asserts of every pair (this pair's retarget is the slowest there)
    again = validate_kick(result.kick, nao)
    assert again.ok, [p.format() for p in again.errors]
    assert result.report.to_json() == again.to_json()
    assert result.unresolved == ()
    kick_from_dict(result.kick.model_dump(mode="json"))
    assert result.adjustments and all(a.startswith("elements[") for a in result.adjustments)
    assert "Fitted to" in result.kick.description
    # the swing keeps its strike: the kick foot still ends the joint swing ahead of the stance
    strike = result.kick.elements[3].right_foot
    assert strike.x - nao.stance_pose("right_foot").x > 0.02


def test_what_cannot_be_fitted_is_explained_per_element(front_right: Kick, darwin: Robot) -> None:
    nimbro = load_robot("nimbro_op2x")
    scaled = scale_kick(front_right, darwin, nimbro)
    result = fit_kick(scaled, nimbro, max_rounds=0)  # no rounds: its knees stay too fast
    assert not result.ok
    elements = [p.element for p in result.unresolved]
    assert len(elements) == len(set(elements))  # one explanation per element
    assert {p.element for p in result.report.errors} == set(elements)
    for p in result.unresolved:
        assert p.path == f"elements[{p.element}]"
        assert p.message.startswith("cannot be fitted to nimbro_op2x: ")
        assert "(tried: torso step" in p.message
    assert any("no-load speed" in p.message for p in result.unresolved)


def test_via_poses_are_scaled_and_kept_through_fitting(front_right: Kick, darwin: Robot) -> None:
    kick = with_via(front_right, 4, "right_foot", 0.5, z=0.01, x=-0.005)
    kick = with_via(kick, 4, "torso", 0.3, x=0.003)
    dst = load_robot("op3")
    s = dst.leg_length / darwin.leg_length
    fitted = retarget(kick, darwin, dst)
    assert fitted.kick.format == "kick-designer.kick/4"
    foot, torso = fitted.kick.elements[4].via
    assert (foot.body, foot.t, torso.body, torso.t) == ("right_foot", 0.5, "torso", 0.3)
    src, dst_st = darwin.stance_pose("right_foot"), dst.stance_pose("right_foot")
    source = kick.elements[4].via[0].pose
    assert foot.pose.z - dst_st.z == pytest.approx((source.z - src.z) * s)
    assert foot.pose.x - dst_st.x == pytest.approx((source.x - src.x) * s)
    kick_from_dict(fitted.kick.model_dump(mode="json"))  # within the via rules
