import json
import re
import threading

import numpy as np
import pytest

from designer.errors import CancelledError
from designer.kick.io import parse_kick
from designer.robot.platform import load_robot
from designer.validate.report import check_bytes, check_file, validate_kick
from designer.validate.support_polygon import polygon_margin
from designer.validate.trajectory_checks import MAX_SPEED_SEARCHES, UNSEARCHED_FIX

from ..conftest import KICKS
from ..kick.test_io import BAD

# robot-level corpus: file -> (exact JSON path, a fragment of the rule)
ROBOT_LEVEL = {
    "unknown_robot": ("robot", "unknown robot 'terminator': known robots are darwin_op"),
    "unreachable": (
        "elements[3].right_foot",
        "unreachable for darwin_op: the leg would need 0.274 m, its reach is 0.186 m",
    ),
    "support_moves": ("elements[2].left_foot.x", "the left foot supports the robot"),
    "feet_collide": ("elements[1]", "the legs collide"),
    "com_outside": ("elements[1].torso", "outside the support polygon (left support"),
    "too_fast": ("elements[3].duration", "MX-28's 5.24 rad/s no-load speed"),
    "joint_limit": ("elements[3].right_foot", "joint r_hip_yaw would reach 71.7°, its limit is"),
}


@pytest.mark.parametrize("name", sorted(ROBOT_LEVEL))
def test_robot_level_corpus_reports_exact_path(name):
    path, fragment = ROBOT_LEVEL[name]
    kick, report = check_file(BAD / f"{name}.json")
    assert kick is not None and not report.ok
    hits = [p for p in report.errors if fragment in p.message]
    assert hits, [p.format() for p in report.errors]
    assert hits[0].path == path


def test_shipped_kick_is_valid_with_margins(darwin, front_right):
    report = validate_kick(front_right, darwin)
    assert report.ok, [p.format() for p in report.errors]
    assert report.com_margin_min_m > darwin.spec.com_margin_m


def test_reach_is_checked_between_element_ends(darwin, front_right):
    """Both ends reachable, the straight path between them not: the trajectory check catches it."""
    doc = json.loads(front_right.model_dump_json())
    e = doc["elements"][3]["right_foot"]
    # lifting the torso high while the foot stays low is fine at the ends only if reach suffices
    doc["elements"][2]["torso"]["z"] = 0.31
    doc["elements"][3]["torso"]["z"] = 0.31
    e["x"], e["z"] = 0.02, 0.0
    report = validate_kick(parse_kick(json.dumps(doc)), darwin)
    assert any("unreachable" in p.message for p in report.errors)


def test_com_margin_error_then_warning_then_clean(darwin, front_right):
    """Sliding the torso from the middle toward the support foot: error, then warning, then ok."""
    states = []
    for y in np.arange(0.0, 0.046, 0.002):
        doc = json.loads(front_right.model_dump_json())
        for e in doc["elements"][:6]:
            e["torso"]["y"] = float(y)
        report = validate_kick(parse_kick(json.dumps(doc)), darwin)
        com = [p for p in report.errors if "support polygon" in p.message]
        warn = [p for p in report.warnings if "mm inside the support polygon" in p.message]
        states.append("error" if com else "warning" if warn else "ok")
    assert states[0] == "error" and states[-1] == "ok"
    assert "warning" in states
    first_warning, last_error = (
        states.index("warning"),
        len(states) - 1 - states[::-1].index("error"),
    )
    assert last_error < first_warning


def test_kick_standing_on_its_kick_foot_warns(darwin, front_right):
    kick = front_right.model_copy(update={"kick_foot": "left"})
    report = validate_kick(kick, darwin)
    assert any(p.path == "kick_foot" for p in report.warnings)


def test_check_bytes_runs_both_levels():
    kick, report = check_bytes(b'{"format": "kick-designer.kick/1"')
    assert kick is None and "malformed JSON" in report.errors[0].message
    kick, report = check_bytes((KICKS / "darwin_op" / "front_right.json").read_bytes())
    assert kick is not None and report.ok


def test_polygon_margin_signs():
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    m = polygon_margin(square, np.array([[0.0, 0.0], [0.5, 0.0], [2.0, 0.0]]))
    np.testing.assert_allclose(m, [1.0, 0.5, -1.0])


def test_coupled_joints_stay_equal_even_in_a_joint_swing():
    from designer.kick.io import load_kick
    from designer.motion.trajectory import generate
    from designer.robot.platform import load_robot
    from designer.validate.trajectory_checks import check_coupling

    robot = load_robot("nao")
    kick = load_kick(KICKS / "nao" / "front_right.json")
    elements = [
        e.model_copy(update={"profile": "joint_swing"}) if e.profile == "swing" else e
        for e in kick.elements
    ]
    traj = generate(kick.model_copy(update={"elements": elements}), robot)
    assert check_coupling(robot, traj) == []
    # a trajectory whose coupled joints part is reported, at the element where it happens
    q = traj.q.copy()
    q[100:, robot.joint_names.index("RHipYawPitch")] += 0.01
    broken = check_coupling(robot, type(traj)(**{**traj.__dict__, "q": q}))
    assert broken and "share one motor" in broken[0].message
    assert broken[0].element == int(traj.element[100])


STATIONARY = sorted(
    p for p in KICKS.glob("*/*.json") if json.loads(p.read_text())["type"] == "stationary"
)


@pytest.mark.parametrize("path", STATIONARY, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_shipped_stationary_kicks_keep_the_zmp_on_the_support(path):
    """The multibody ZMP (the centre of pressure the support foot needs) stays inside the support
    polygon on every shipped stationary kick: no ZMP warning (the cart-table model's, which lumps
    the swing leg at the COM's height, left it by 2-9 cm during the strike)."""
    _, report = check_file(path)
    assert report.ok, [p.format() for p in report.errors]
    assert not [w for w in report.warnings if "ZMP" in w.message]
    assert report.zmp_margin_min_m is not None and report.zmp_margin_min_m > 0.0


def test_a_too_fast_element_gets_a_zmp_warning_saying_what_to_do(darwin, front_right):
    elements = list(front_right.elements)
    elements[0] = elements[0].model_copy(update={"duration": 0.3})  # the torso shift, was 0.6 s
    fast = front_right.model_copy(update={"elements": elements})
    report = validate_kick(fast, darwin)
    warned = [w for w in report.warnings if "ZMP" in w.message]
    assert len(warned) == 1, [w.format() for w in report.warnings]
    w = warned[0]
    assert w.path == "elements[0].duration" and w.element == 0
    assert "mm outside the support polygon (double support, t=0." in w.message
    assert "the support foot would roll over its edge" in w.message
    assert "lengthen elements[0] from 0.300 s to at least" in w.message
    assert "m/s²" in w.message
    longer = float(w.message.split("to at least ")[1].split(" s")[0])
    # the duration it names (a lower bound) with 10 % more brings the ZMP back in
    elements[0] = elements[0].model_copy(update={"duration": longer * 1.1})
    fixed = validate_kick(front_right.model_copy(update={"elements": elements}), darwin)
    assert not [w for w in fixed.warnings if "ZMP" in w.message]


def _as_v3(kick, **rules):
    return kick.model_copy(update={"format": "kick-designer.kick/3", **rules})


def test_beyond_reach_straighten_makes_the_shortfall_a_warning_and_keeps_joint_limits(darwin):
    kick, report = check_file(BAD / "unreachable.json")
    assert kick is not None and any("unreachable" in p.message for p in report.errors)
    report = validate_kick(_as_v3(kick, beyond_reach="straighten"), darwin)
    assert not any("unreachable" in p.message for p in report.errors)
    hits = [p for p in report.warnings if "straightens toward the target" in p.message]
    assert hits and hits[0].path == "elements[3].right_foot"
    assert "beyond darwin_op's reach by 0.088 m (the leg would need 0.274 m" in hits[0].message


def test_joint_speed_saturate_makes_over_speed_a_warning(darwin):
    kick, report = check_file(BAD / "too_fast.json")
    assert kick is not None
    fast = [p for p in report.errors if "no-load speed" in p.message]
    assert fast
    report = validate_kick(_as_v3(kick, joint_speed="saturate"), darwin)
    assert not any("no-load speed" in p.message for p in report.errors)
    lagging = [p for p in report.warnings if "the servo lags its target" in p.message]
    assert [p.path for p in lagging] == [p.path for p in fast]


def test_a_step_element_warns_of_its_jump_and_an_unknown_joint_offset_is_an_error(
    darwin, front_right
):
    elements = list(front_right.elements)
    elements[3] = elements[3].model_copy(
        update={"profile": "step", "joint_offsets": {"r_hip_rol": 2.0}}
    )
    kick = _as_v3(front_right, elements=elements, joint_speed="saturate")
    report = validate_kick(kick, darwin)
    steps = [p for p in report.warnings if p.path == "elements[3].profile"]
    assert len(steps) == 1 and "'step': the targets jump at t=" in steps[0].message
    assert "at its no-load 5.24 rad/s" in steps[0].message
    unknown = [p for p in report.errors if "joint_offsets" in p.path]
    assert [p.path for p in unknown] == ["elements[3].joint_offsets.r_hip_rol"]
    assert "'r_hip_rol' is not a joint of darwin_op" in unknown[0].message


def test_a_joint_speed_problem_says_the_least_duration_that_fixes_it():
    """Issue 23, item 9: the duration a speed problem names fixes that element's speeds, and
    one millisecond less does not (the least); speed carried in from a neighbour says so."""
    kick, report = check_file(BAD / "too_fast.json")
    assert kick is not None
    robot = load_robot(kick.robot)
    named: dict[int, float] = {}
    for p in report.errors:
        m = re.search(r"lengthen elements\[(\d+)\] from [\d.]+ s to at least ([\d.]+) s", p.message)
        if m:
            named[int(m[1])] = max(named.get(int(m[1]), 0.0), float(m[2]))
    assert named == {3: pytest.approx(named[3])} and named[3] > kick.elements[3].duration

    def speed_problems(duration: float) -> list[str]:
        doc = json.loads(kick.model_dump_json())
        doc["elements"][3]["duration"] = duration
        again = validate_kick(parse_kick(json.dumps(doc)), robot)
        return [p.message for p in again.errors if "no-load" in p.message and p.element == 3]

    assert speed_problems(named[3]) == []
    assert speed_problems(round(named[3] - 0.001, 3))
    carried = [p.message for p in report.errors if p.element == 4 and "no-load" in p.message]
    assert carried and all("comes from the elements around it" in m for m in carried)


def test_a_report_without_the_search_gives_every_verdict_and_counts_what_it_left():
    """``search=False`` (the editor's first report) finds the same problems in the same order;
    only the searched speed fixes say less, and ``unsearched`` counts them. A set ``cancel``
    stops the search."""
    kick, _ = check_file(BAD / "too_fast.json")
    assert kick is not None
    robot = load_robot(kick.robot)
    full, quick = validate_kick(kick, robot), validate_kick(kick, robot, search=False)
    assert full.unsearched == 0
    assert [(p.path, p.severity) for p in quick.errors] == [
        (p.path, p.severity) for p in full.errors
    ]
    assert quick.warnings == full.warnings and quick.ok == full.ok
    changed = [(a, b) for a, b in zip(full.errors, quick.errors, strict=True) if a != b]
    searched_fix = ("to at least", "comes from the elements around it")
    assert changed and all(any(f in a.message for f in searched_fix) for a, _ in changed)
    assert all(b.message.endswith(UNSEARCHED_FIX) for _, b in changed)
    searched = [p for p in full.errors if "no-load" in p.message]
    assert quick.unsearched == min(len(searched), MAX_SPEED_SEARCHES) > 0
    stop = threading.Event()
    stop.set()
    with pytest.raises(CancelledError, match=r"elements\[3\]'s least duration was cancelled"):
        validate_kick(kick, robot, cancel=stop)


def test_joint_targets_name_arm_and_head_joints_and_keep_their_limits(darwin, front_right):
    """A leg joint or an unknown joint in joint_targets is refused by its path; an arm target
    beyond the joint's limit is a limit error at the target's path, an arm too fast for its
    servo a speed error; the kick with arms within both validates."""
    elements = list(front_right.elements)
    elements[1] = elements[1].model_copy(
        update={"joint_targets": {"l_knee": 10.0, "l_shoulder": 5.0, "l_el": -170.0}}
    )
    kick = front_right.model_copy(update={"format": "kick-designer.kick/4", "elements": elements})
    errors = {p.path: p.message for p in validate_kick(kick, darwin).errors}
    assert "a leg joint: the leg IK drives it" in errors["elements[1].joint_targets.l_knee"]
    assert "not a joint of darwin_op" in errors["elements[1].joint_targets.l_shoulder"]
    assert (
        "joint l_el would reach -170.0°, its limit is [-160.0, 0.0]°"
        in (errors["elements[1].joint_targets.l_el"])
    )
    elements[1] = elements[1].model_copy(update={"joint_targets": {"l_el": -90.0}})
    fast = validate_kick(kick.model_copy(update={"elements": elements}), darwin).errors
    assert [p.path for p in fast] == ["elements[2].duration"]  # back to the stance's -30°
    assert "joint l_el would turn at" in fast[0].message
    elements[1] = elements[1].model_copy(update={"joint_targets": {"l_el": -40.0}})
    assert validate_kick(kick.model_copy(update={"elements": elements}), darwin).ok


def test_a_preview_kick_ending_off_the_stance_arms_is_warned():
    kick, _ = check_file(KICKS / "darwin_op" / "preview_front_right.json")
    assert kick is not None
    els = list(kick.elements)
    els[-1] = els[-1].model_copy(update={"joint_targets": {"r_sho_pitch": 10.0}})
    arms = kick.model_copy(update={"format": "kick-designer.kick/4", "elements": els})
    warned = [
        p for p in validate_kick(arms, load_robot("darwin_op")).warnings if "jump back" in p.message
    ]
    assert [p.path for p in warned] == [f"elements[{len(els) - 1}].joint_targets"]
