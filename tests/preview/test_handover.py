"""Walk → preview → walk (paper V.C): the COM across both switches (pure kinematics, no MuJoCo)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from designer.preview.boundary import NO_BOUNDARY
from designer.preview.control import PreviewError, PreviewParams
from designer.preview.handover import (
    PreviewPlan,
    copies_for,
    plan_preview,
    reactive_steps,
    step_reference,
    walk_entry_state,
    walk_jerk,
)
from designer.robot.platform import WalkSpec, load_robot
from designer.validate.support_polygon import polygon_margin
from designer.walk import Handover, StepPlanner, StepQueue
from designer.walk.analytic_zmp import ComState
from designer.walk.step import Step, other

DT = 0.01  # darwin_op's control period (100 Hz), the authors' preview period
KICK_PERIOD = 0.6  # a long kick step, as the paper's preview kick inserts
JUMP = (1e-3, 1e-2, 0.1)  # the bounds: m, m/s, m/s²


def _spec() -> WalkSpec:
    return load_robot("darwin_op").spec.walk


def _pose(a) -> tuple[float, float, float]:
    return (float(a[0]), float(a[1]), float(a[2]))


def _walk(spec: WalkSpec, command: np.ndarray, n_steps: int = 12):
    """The analytic walk from standing, ramped to ``command``, played on the queue at the
    control period until a few steps before the end; returns planner, queue and velocity."""
    planner = StepPlanner(spec)
    queue = StepQueue(spec.t_zmp_s)
    left, right = planner.stance()
    torso = planner.torso_point(left, right)
    queue.reset(_pose(left), _pose(right), torso[:2])
    steps = [planner.step("left", left, right, torso, np.zeros(3), step_height=0.0, kind="start")]
    v = np.zeros(3)
    for _ in range(n_steps):
        last = steps[-1]
        v = planner.ramp(v, command)
        steps.append(
            planner.step(other(last.support), last.left_end, last.right_end, last.torso_end, v)
        )
    queue.push(steps)
    while len(queue.played()) < n_steps - 2:
        queue.advance(DT)
    return planner, queue, v


def _kick_steps(planner: StepPlanner, h: Handover, v: np.ndarray) -> list[Step]:
    """A support step and a long kick step at the walk velocity (the walk-kick's two steps),
    their ZMP at the support sole's point as a preview kick's is (its elements' support centres,
    ``designer.preview.kick_plan``): without the walk's sidestep support modulation
    (``StepPlanner.support_mod``), which is the walk's, for its 0.25 s steps."""
    assert h.last_support is not None
    torso = planner.torso_point(h.left, h.right)
    s1 = other(h.last_support)
    target = planner.swing_target(s1, h.left, h.right, v)
    support = planner.step_to(s1, h.left, h.right, torso, target, kind="support")
    s2 = other(s1)
    left, right = support.left_end, support.right_end
    kick = planner.step_to(
        s2, left, right, support.torso_end, planner.swing_target(s2, left, right, v),
        period=KICK_PERIOD, kind="kick",
    )  # fmt: skip
    return [support, kick]


def _switch(command, weights=None) -> tuple[PreviewPlan, StepQueue, ComState, Handover, StepQueue]:
    spec = _spec()
    planner, queue, v = _walk(spec, np.asarray(command, dtype=float))
    current = queue.current
    assert current is not None
    end_state = current.segment.state(current.step.period)  # eq. 13 at the step's end
    handover = queue.hand_over()
    jerk = walk_jerk(handover.state, current.segment.n, spec.t_zmp_s)
    params = PreviewParams(DT, spec.t_zmp_s, 150)
    kwargs = {} if weights is None else {"weights": weights}
    plan = plan_preview(handover, _kick_steps(planner, handover, v), planner, v, params,
                        jerk=jerk, **kwargs)  # fmt: skip
    return plan, queue, end_state, handover, queue


def _grid() -> list[tuple[float, float, float]]:
    """Walk velocities over darwin_op's range: its limits, the middle and standing still."""
    lo, hi = _spec().velocity_limits
    vx = (lo[0], 0.0, 0.5 * hi[0], hi[0])
    vy = (lo[1], 0.0, hi[1])
    vyaw = (0.0, 0.5 * hi[2])
    return [(float(a), float(b), float(c)) for a, b, c in itertools.product(vx, vy, vyaw)]


def _jumps(a, b) -> np.ndarray:
    return np.array(
        [
            np.abs(np.asarray(a.position) - b.position).max(),
            np.abs(np.asarray(a.velocity) - b.velocity).max(),
            np.abs(np.asarray(a.acceleration) - b.acceleration).max(),
        ]
    )


SIDESTEP_MOD = pytest.mark.xfail(
    strict=True,
    reason="issue 22: sidestepping right at full speed (vy -0.12 m/s) the walk's steps carry the "
    "authors' sidestep support modulation (support_side_y_m 0.02 m: the resumed walk's ZMP 2 cm "
    "off the sole's point); meeting its eq. 14 state from a 0.6 s kick step takes the kick "
    "step's ZMP 1.1-3.0 cm past the left sole's inner edge (ROBOTIS' sole: 23.5 mm inboard of "
    "the ankle; 0 cases fail with the modulation off on the former centred sole, measured; not "
    "darwin_op's COM: the test is the LIPM alone)",
)


def _cases() -> list[object]:
    lo = _spec().velocity_limits[0][1]
    return [pytest.param(c, marks=SIDESTEP_MOD) if c[1] == lo else c for c in _grid()]


@pytest.mark.parametrize("command", _cases())
def test_com_is_continuous_across_both_switches(command):
    """Walk → preview: the preview starts from the walk's COM position, velocity and
    acceleration at its step's end (eq. 13). Preview → walk: with eq. 15's boundary terms and the
    reactive copies the preview COM meets the walk's expected state (eq. 14) within 1 mm,
    1 cm/s, 0.1 m/s², and the resumed walk continues it exactly, on its nominal solution."""
    plan, queue, end_state, _, _ = _switch(command)
    # switch in
    assert np.all(_jumps(plan.state_at(0), end_state) < 1e-12)
    np.testing.assert_allclose(plan.run.zmp[0], end_state.zmp, atol=1e-12)
    np.testing.assert_allclose(plan.run.reference[0], end_state.zmp, atol=1e-12)
    # switch out: the preview meets equation 14 ...
    out = plan.state_at(plan.switch)
    assert np.all(_jumps(out, plan.target) < JUMP), _jumps(out, plan.target)
    assert np.abs(plan.target.acceleration).max() < 1e-12  # eq. 14: ẍ_i(0) = 0
    np.testing.assert_allclose(plan.target.position, plan.resume_steps[0].torso_start[:2])
    # ... and the walk takes the COM back from it: no jump at all, and (having been handed the
    # state it expects) its support point shifts no more than it does in its own steps
    own_shift = max(np.abs(p.segment.shift).max() for p in queue.played()[-4:])
    queue.resume(plan.finish)
    queue.push(list(plan.resume_steps[:3]))
    queue.advance(DT)
    played = queue.played()[-1]
    assert played.step is plan.resume_steps[0]
    assert played.time == pytest.approx(plan.finish.time)
    resumed = played.segment.state(0.0)
    assert np.all(_jumps(resumed, out) < 1e-9)
    assert np.abs(played.segment.shift).max() < own_shift + 1e-3
    # meeting eq. 14 after a long kick step costs ZMP excursions during the kick (the COM must
    # leave the kick step's slow rhythm for the walk's), but the ZMP stays on the support sole
    # in the kick step's single support; turning at full speed it may leave it by up to 1 cm
    # (the paper's "arbitrary ZMP" has its limits: see README)
    margin = _sole_margin(plan, 1)
    assert margin > (-0.01 if command[2] else 0.0), margin


def _sole_margin(plan: PreviewPlan, index: int) -> float:
    """Smallest distance (m) of the preview ZMP inside darwin_op's support sole outline (its
    ``[foot] polygon``, ROBOTIS' box 9.5 mm outboard of the ankle) over step ``index``'s single
    support (negative: outside)."""
    step = plan.steps[index]
    k0 = sum(round(s.period / DT) for s in plan.steps[:index])
    a = k0 + round(step.ph_single[0] * step.period / DT)
    b = k0 + round(step.ph_single[1] * step.period / DT)
    x, y, yaw = step.foot_end(step.support)
    d = plan.run.zmp[a:b] - (x, y)
    c, s = np.cos(yaw), np.sin(yaw)
    local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)
    poly = load_robot("darwin_op").foot_polygon(step.support)
    return float(polygon_margin(poly, local).min())


def test_without_the_boundary_terms_the_walk_is_not_met():
    """The same switch with equation 11 alone misses equation 14 by more than the bounds."""
    _, hi = _spec().velocity_limits
    plan, *_ = _switch((float(hi[0]), 0.0, 0.0), NO_BOUNDARY)
    miss = _jumps(plan.state_at(plan.switch), plan.target)
    assert miss[0] > JUMP[0] and miss[1] > JUMP[1] and miss[2] > JUMP[2]


def test_resume_keeps_the_handover_zmp():
    """StepQueue.resume continues the acceleration too: the first step after it starts from the
    handover's ZMP, not from the capture point (ẍ = (x − p)/τ²)."""
    spec = _spec()
    tau = spec.t_zmp_s
    planner, queue, v = _walk(spec, np.array([0.2, 0.0, 0.0]))
    h = queue.hand_over()
    queue.resume(h)
    last = queue.played()[-1].step
    queue.push(reactive_steps(planner, h.left, h.right, last.torso_end, h.last_support, v, 2))
    queue.advance(DT)
    s = queue.played()[-1].segment.state(0.0)
    np.testing.assert_allclose(s.zmp, h.state.zmp, atol=1e-12)
    np.testing.assert_allclose(s.acceleration, h.state.acceleration, atol=1e-9)
    np.testing.assert_allclose(s.acceleration, (s.position - s.zmp) / tau**2, atol=1e-9)


def test_reference_and_entry_state():
    spec = _spec()
    planner = StepPlanner(spec)
    left, right = planner.stance()
    torso = _pose(planner.torso_point(left, right))
    steps = reactive_steps(planner, _pose(left), _pose(right), torso, None, (0.1, 0.0, 0.0), 3)
    assert [s.support for s in steps] == ["left", "right", "left"]
    ref = step_reference(steps, spec.t_zmp_s, DT)
    assert ref.shape == (3 * round(spec.t_step_s / DT), 2)
    np.testing.assert_allclose(ref[0], steps[0].torso_start[:2])
    mid = round(0.5 * spec.t_step_s / DT)
    np.testing.assert_allclose(ref[mid], steps[0].zmp)  # single support: the support point
    entry = walk_entry_state(steps[1], spec.t_zmp_s)
    np.testing.assert_allclose(entry.position, steps[1].torso_start[:2])
    assert copies_for(PreviewParams(DT, spec.t_zmp_s, 150), spec.t_step_s) == 7
    with pytest.raises(PreviewError, match="whole number of control periods"):
        step_reference(steps, spec.t_zmp_s, 0.007)
    with pytest.raises(PreviewError, match="steps"):
        step_reference([], spec.t_zmp_s, DT)


def test_plan_refuses_a_foreign_t_zmp():
    spec = _spec()
    planner, queue, v = _walk(spec, np.array([0.1, 0.0, 0.0]))
    h = queue.hand_over()
    with pytest.raises(PreviewError) as info:
        plan_preview(h, _kick_steps(planner, h, v), planner, v, PreviewParams(DT, 0.2, 150))
    assert info.value.field == "t_zmp"
