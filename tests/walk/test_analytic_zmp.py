"""The analytic ZMP and COM of a step (paper eqs. 3–7) and their join across steps."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from designer.walk.analytic_zmp import ComState, continuous_segment, nominal_segment
from designer.walk.queue import Handover, standing_segment

T, TAU, PH = 0.25, 0.165, (0.1, 0.9)  # darwin_op's [walk]


def _random_points(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.05, 0.05, 2), rng.uniform(-0.05, 0.05, 2), rng.uniform(-0.05, 0.05, 2)


def test_zmp_is_the_trapezoid_of_equation_3():
    c0, sp, c1 = np.array([0.0, 0.01]), np.array([0.02, 0.045]), np.array([0.06, -0.005])
    seg = nominal_segment(T, TAU, PH, c0, sp, c1)
    t1, t2 = PH[0] * T, PH[1] * T
    p = seg.zmp([0.0, t1 / 2, t1, (t1 + t2) / 2, t2, (t2 + T) / 2, T])
    np.testing.assert_allclose(p[0], c0, atol=1e-15)
    np.testing.assert_allclose(p[1], (c0 + sp) / 2, atol=1e-15)
    np.testing.assert_allclose(p[2:5], [sp, sp, sp], atol=1e-15)
    np.testing.assert_allclose(p[5], (sp + c1) / 2, atol=1e-15)
    np.testing.assert_allclose(p[6], c1, atol=1e-15)
    # the slopes of eqs. 5 and 6 (per phase) over T
    np.testing.assert_allclose(seg.m, (sp - c0) / PH[0] / T)
    np.testing.assert_allclose(seg.n, -(sp - c1) / (1 - PH[1]) / T)


@pytest.mark.parametrize("seed", range(6))
def test_com_satisfies_the_lipm_equation_7(seed):
    """ẍ = (x − p)/τ² on every piece, analytically and by finite differences of x(t)."""
    c0, sp, c1 = _random_points(seed)
    rng = np.random.default_rng(100 + seed)
    segments = [
        nominal_segment(T, TAU, PH, c0, sp, c1),
        continuous_segment(
            T, TAU, PH, c0, sp, c1, c0 + rng.uniform(-0.01, 0.01, 2), rng.uniform(-0.2, 0.2, 2),
            c1 + rng.uniform(-0.02, 0.02, 2),
        ),
    ]  # fmt: skip
    h = 1e-4
    t = np.linspace(h, T - h, 997)
    t = t[np.min(np.abs(t[:, None] - np.array([PH[0] * T, PH[1] * T])), axis=1) > 2 * h]
    for seg in segments:
        p, x, v, a = seg.evaluate(t)
        scale = np.max(np.abs(a)) + 1e-3
        assert np.max(np.abs(a - (x - p) / TAU**2)) < 1e-12 * scale + 1e-12
        _, xm, _, _ = seg.evaluate(t - h)
        _, xp, _, _ = seg.evaluate(t + h)
        fd_v = (xp - xm) / (2 * h)
        fd_a = (xp - 2 * x + xm) / h**2
        assert np.max(np.abs(fd_v - v)) < 1e-6
        assert np.max(np.abs(fd_a - (x - p) / TAU**2)) < 2e-5 * scale


def test_com_and_velocity_are_continuous_inside_the_step():
    c0, sp, c1 = _random_points(7)
    seg = nominal_segment(T, TAU, PH, c0, sp, c1)
    for tb in (PH[0] * T, PH[1] * T):
        _, x, v, _ = seg.evaluate([tb - 1e-12, tb])
        np.testing.assert_allclose(x[0], x[1], atol=1e-11)
        np.testing.assert_allclose(v[0], v[1], atol=1e-9)


def test_nominal_step_meets_the_papers_boundary_conditions():
    """x(0) = C_i, x(T) = C_{i+1} (the conditions of a_p, a_n) and so ẍ(0) = ẍ(T) = 0
    (eq. 14: the COM is over the ZMP at the boundaries)."""
    c0, sp, c1 = _random_points(8)
    seg = nominal_segment(T, TAU, PH, c0, sp, c1)
    _, x, _, a = seg.evaluate([0.0, T])
    np.testing.assert_allclose(x, [c0, c1], atol=1e-14)
    np.testing.assert_allclose(a, 0.0, atol=1e-11)


def test_continuous_step_started_on_the_nominal_solution_is_the_nominal_one():
    c0, sp, c1 = _random_points(9)
    nominal = nominal_segment(T, TAU, PH, c0, sp, c1)
    start, end = nominal.state(0.0), nominal.state(T)
    seg = continuous_segment(
        T, TAU, PH, c0, sp, c1, start.position, start.velocity, end.divergent(TAU)
    )
    np.testing.assert_allclose(seg.shift, 0.0, atol=1e-13)
    np.testing.assert_allclose(seg.a_p, nominal.a_p, atol=1e-13)
    np.testing.assert_allclose(seg.a_n, nominal.a_n, atol=1e-13)


def test_continuous_step_meets_its_three_conditions():
    c0, sp, c1 = _random_points(10)
    x0, v0, xi = np.array([0.003, -0.002]), np.array([0.1, -0.15]), np.array([0.04, 0.02])
    seg = continuous_segment(T, TAU, PH, c0, sp, c1, x0, v0, xi)
    s0, s1 = seg.state(0.0), seg.state(T)
    np.testing.assert_allclose(s0.position, x0, atol=1e-14)
    np.testing.assert_allclose(s0.velocity, v0, atol=1e-13)
    np.testing.assert_allclose(s1.divergent(TAU), xi, atol=1e-14)
    np.testing.assert_allclose(s0.zmp, c0, atol=1e-15)  # the ZMP does not jump


def test_standing_brings_the_com_to_rest_over_the_capture_point():
    seg = standing_segment(TAU, [0.01, -0.02], [0.05, 0.1])
    xi = np.array([0.01, -0.02]) + TAU * np.array([0.05, 0.1])
    s0, s = seg.state(0.0), seg.state(5.0)
    np.testing.assert_allclose(s0.velocity, [0.05, 0.1], atol=1e-15)
    np.testing.assert_allclose(s.position, xi, atol=1e-9)
    np.testing.assert_allclose(s.velocity, 0.0, atol=1e-9)
    np.testing.assert_allclose(s.zmp, xi)


def _walk_history(darwin, command, seconds=3.0):
    from designer.walk import WalkController

    c = WalkController(darwin, compensate=False)
    c.set_command(*command)
    c.start()
    for _ in range(int(seconds / c.dt)):
        c.step()
    c.stop()
    for _ in range(int(2.5 / c.dt)):
        c.step()
    return c


@pytest.mark.parametrize("command", [(0.3, 0.0, 0.0), (0.1, 0.05, 0.8), (0.0, -0.12, 0.0)])
def test_successive_steps_join_in_position_and_velocity(darwin, command):
    c = _walk_history(darwin, command)
    played = c.queue.played()
    assert len(played) > 10
    assert played[-1].step.kind == "stop" and not c.queue.walking
    for before, after in itertools.pairwise(played):
        assert after.time == pytest.approx(before.time + before.step.period, abs=1e-12)
        end = before.segment.state(before.step.period)
        start = after.segment.state(0.0)
        np.testing.assert_allclose(start.position, end.position, atol=1e-12)
        np.testing.assert_allclose(start.velocity, end.velocity, atol=1e-11)
        np.testing.assert_allclose(start.zmp, end.zmp, atol=1e-12)
    # ... and the ZMP stays on the support sole: the support point's shift is small
    walking = [p for p in played if p.step.step_height > 0]
    assert max(np.max(np.abs(p.segment.shift)) for p in walking) < 0.02


def test_steady_walking_is_the_papers_nominal_solution(darwin):
    """At constant speed the continuous steps need no shift: they are eq. 4 with the paper's
    boundary conditions x(0) = C_i, x(T) = C_{i+1}."""
    c = _walk_history(darwin, (0.2, 0.0, 0.0), seconds=6.0)
    # the planner's step lengths settle geometrically (halving each step)
    steady = [p for p in c.queue.played() if p.step.kind == "walk"][16:-1]
    assert len(steady) > 4
    for p in steady:
        assert np.max(np.abs(p.segment.shift)) < 1e-6
        _, x, _, _ = p.segment.evaluate([0.0, p.step.period])
        np.testing.assert_allclose(x[0], p.step.torso_start[:2], atol=1e-6)
        np.testing.assert_allclose(x[1], p.step.torso_end[:2], atol=1e-6)


def test_queue_hands_the_com_over_and_takes_it_back(darwin):
    """The interface for another sub-controller (the preview kick): the state at the current
    step's end (eq. 13's initial value), and a resume that continues a foreign state."""
    from designer.walk import WalkController

    c2 = WalkController(darwin, compensate=False)
    c2.set_command(0.25, 0.0, 0.0)
    c2.start()
    for _ in range(130):
        c2.step()
    queue = c2.queue
    assert queue.walking and queue.pending
    current = queue.current
    assert current is not None
    handover = queue.hand_over()
    assert not queue.pending
    assert handover.time == pytest.approx(current.time + current.step.period)
    expected = current.segment.state(current.step.period)
    np.testing.assert_allclose(handover.state.position, expected.position)
    np.testing.assert_allclose(handover.state.velocity, expected.velocity)
    np.testing.assert_allclose(handover.state.acceleration, expected.acceleration)
    assert handover.left == current.step.left_end and handover.right == current.step.right_end
    # a foreign sub-controller moved the COM on; the walk continues its state
    moved = handover.state.position + np.array([0.01, 0.0])
    foreign = ComState(
        position=moved,
        velocity=handover.state.velocity + np.array([0.05, -0.02]),
        acceleration=np.zeros(2),
        zmp=moved,
    )
    back = Handover(
        handover.time + 0.4, foreign, handover.left, handover.right, handover.torso_yaw,
        handover.last_support,
    )  # fmt: skip
    queue.resume(back)
    np.testing.assert_allclose(queue.state().position, foreign.position)
    np.testing.assert_allclose(queue.state().velocity, foreign.velocity)
    n = len(queue.played())
    for _ in range(60):
        c2.step()
    first = queue.played()[n]
    assert first.time == pytest.approx(back.time)
    s = first.segment.state(0.0)
    np.testing.assert_allclose(s.position, foreign.position, atol=1e-12)
    np.testing.assert_allclose(s.velocity, foreign.velocity, atol=1e-12)
