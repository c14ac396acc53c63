"""Switching the COM between the analytic walk and the ZMP preview controller (paper V.C).

**Analytic → preview** (equation 13): the preview run starts from the walk's COM position,
velocity and acceleration at the end of its current step (:meth:`StepQueue.hand_over
<designer.walk.queue.StepQueue.hand_over>`), with the walk's jerk there, so the COM is
continuous up to its acceleration.

**Preview → analytic** (equations 14 and 15): the preview steps (a kick sequence: any
:class:`~designer.walk.step.Step` list, long kick steps included) are followed in the ZMP
reference by ``copies`` reactive steps at the current walk velocity, planned by the walk's own
:class:`~designer.walk.planner.StepPlanner` from the feet the preview steps leave; the
boundary terms of equation 15 (:func:`designer.preview.boundary.solve_boundary`) pull the COM
at the switch ``T_r`` (the end of the preview steps) to the state the walk expects at the
start of the first reactive step, its nominal (equation 14): ``x = C_i``, ``ẋ`` of
:func:`~designer.walk.analytic_zmp.nominal_segment`, ``ẍ = 0``. :meth:`StepQueue.resume
<designer.walk.queue.StepQueue.resume>` then takes the COM back from the preview's state.

The ZMP reference of every step is its trapezoid of equation 3 (support point in single
support, ramps between the torso points C: the centre of the support polygon), sampled at the
control period. Points (2,) m in the walk's world frame; times s on the walk's clock.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from ..cache import readonly
from ..frames import FloatArray
from ..walk.analytic_zmp import ComState, nominal_segment
from ..walk.planner import StepPlanner
from ..walk.queue import Handover
from ..walk.step import Pose2, Side, Step, other
from .boundary import DEFAULT_WEIGHTS, BoundaryWeights, solve_boundary
from .control import PreviewError, PreviewParams, PreviewRun

MAX_PREVIEW_STEPS = 64
"""Preview steps one plan may hold."""


def _samples(period: float, dt: float, field: str) -> int:
    n = round(period / dt)
    if n < 1 or abs(n * dt - period) > 1e-9:
        raise PreviewError(field, period, f"must be a whole number of control periods ({dt:g} s)")
    return n


def step_reference(
    steps: Sequence[Step], tau: float, dt: float, whole_periods: bool = True
) -> FloatArray:
    """The ZMP reference (n, 2) m of ``steps`` played one after another, sampled every ``dt``
    s from the first one's start: each step's trapezoid (eq. 3) from ``torso_start`` through
    its support point to ``torso_end``. ``whole_periods``: each period must be a whole number
    of ``dt`` (else :class:`~designer.preview.control.PreviewError`); without, the steps are sampled
    on the ``dt`` grid from the first one's start wherever their boundaries fall (op3's 0.30 s
    steps at 8 ms), ``round(Σ periods / dt)`` samples."""
    if not steps:
        raise PreviewError("steps", "[]", "must hold at least one step")
    if not whole_periods:
        starts = np.concatenate([[0.0], np.cumsum([s.period for s in steps])])
        t = np.arange(round(float(starts[-1]) / dt)) * dt
        which = np.clip(np.searchsorted(starts, t + 1e-9, side="right") - 1, 0, len(steps) - 1)
        out = np.zeros((len(t), 2))
        for i, step in enumerate(steps):
            rows = which == i
            if rows.any():
                seg = nominal_segment(
                    step.period, tau, step.ph_single, step.torso_start[:2], step.zmp,
                    step.torso_end[:2],
                )  # fmt: skip
                out[rows] = seg.zmp(t[rows] - starts[i])
        return out
    parts = []
    for i, step in enumerate(steps):
        k = _samples(step.period, dt, f"steps[{i}].period")
        seg = nominal_segment(
            step.period, tau, step.ph_single, step.torso_start[:2], step.zmp, step.torso_end[:2]
        )
        parts.append(seg.zmp(np.arange(k) * dt))
    return np.concatenate(parts)


def walk_entry_state(step: Step, tau: float) -> ComState:
    """Equation 14: the COM state the analytic walk expects at the start of ``step`` (its
    nominal solution: ``x = C_i``, ``ẋ`` from the boundary conditions, ``ẍ = 0``)."""
    seg = nominal_segment(
        step.period, tau, step.ph_single, step.torso_start[:2], step.zmp, step.torso_end[:2]
    )
    return seg.state(0.0)


def reactive_steps(
    planner: StepPlanner,
    left: Pose2,
    right: Pose2,
    torso: Pose2,
    last_support: Side | None,
    velocity: Sequence[float],
    count: int,
) -> list[Step]:
    """``count`` walk steps at ``velocity`` (vx m/s, vy m/s, vyaw rad/s) from feet ``left``,
    ``right`` and torso point ``torso`` (planar poses), alternating the support foot after
    ``last_support`` (the paper's "N copies of reactive steps with the current walk
    velocity")."""
    steps: list[Step] = []
    support: Side = "left" if last_support is None else other(last_support)
    for _ in range(count):
        step = planner.step(support, left, right, torso, velocity)
        steps.append(step)
        left, right, torso, support = step.left_end, step.right_end, step.torso_end, other(support)
    return steps


def copies_for(params: PreviewParams, step_period: float) -> int:
    """Reactive steps that cover the preview horizon ``N·T`` past the switch, plus one."""
    return math.ceil(params.horizon * params.period / step_period - 1e-9) + 1


@dataclass(frozen=True)
class PreviewPlan:
    """The COM from the switch in to past the switch out.

    ``start`` the walk's handover (eq. 13's state at ``start.time``); ``steps`` the preview
    steps and ``resume_steps`` the reactive copies after them; ``run`` the COM over both
    (``run.state[k]`` at ``start.time + k·dt``); ``switch`` the sample of the switch back
    (``T_r``); ``target`` the walk's expected state there (eq. 14); ``finish`` what
    :meth:`StepQueue.resume` takes: the preview's COM state at ``T_r`` (its ZMP ``C·x``) and the
    feet the preview steps leave. ``t`` (n,) s on the walk's clock.
    """

    start: Handover
    steps: tuple[Step, ...]
    resume_steps: tuple[Step, ...]
    dt: float
    run: PreviewRun
    switch: int
    target: ComState
    finish: Handover

    @property
    def t(self) -> FloatArray:
        return readonly(self.start.time + np.arange(len(self.run.zmp)) * self.dt)

    def state_at(self, k: int) -> ComState:
        """The preview COM at sample ``k`` (x, y per field)."""
        x = self.run.state[k]
        return ComState(position=x[0], velocity=x[1], acceleration=x[2], zmp=self.run.zmp[k])


def hand_back(
    params: PreviewParams,
    reference: ArrayLike,
    start: Handover,
    switch: int,
    entry: Step,
    weights: BoundaryWeights = DEFAULT_WEIGHTS,
    jerk: ArrayLike = (0.0, 0.0),
) -> tuple[PreviewRun, ComState, ComState]:
    """Equation 15 over the ZMP ``reference`` (n, 2) m from ``start``'s COM state (eq. 13, with
    the walk's ``jerk`` m/s³ before it) toward the walk's entry state into ``entry`` (eq. 14)
    at sample ``switch``: the run, that target, and the COM state the run reaches there."""
    target = walk_entry_state(entry, params.t_zmp)
    s0 = start.state
    state = np.stack([s0.position, s0.velocity, s0.acceleration])
    goal = np.stack([target.position, target.velocity, target.acceleration])
    run = solve_boundary(params, reference, state, switch, goal, weights, jerk=jerk)
    x = run.state[switch]
    reached = ComState(position=x[0], velocity=x[1], acceleration=x[2], zmp=run.zmp[switch])
    return run, target, reached


def plan_preview(
    start: Handover,
    steps: Sequence[Step],
    planner: StepPlanner,
    velocity: Sequence[float],
    params: PreviewParams,
    weights: BoundaryWeights = DEFAULT_WEIGHTS,
    jerk: ArrayLike = (0.0, 0.0),
    copies: int | None = None,
) -> PreviewPlan:
    """Plan the preview COM for ``steps`` taken over from the walk at ``start`` (its
    :meth:`~designer.walk.queue.StepQueue.hand_over`, with the walk's ``jerk`` (2,) m/s³ there:
    :func:`walk_jerk`), handing back to ``planner``'s walk at ``velocity`` (3,) after them,
    with ``copies`` reactive steps in the ZMP queue (default :func:`copies_for` the horizon)
    and the boundary ``weights`` of equation 15. ``params``: period, t_zmp and weights of
    equation 11 (its horizon sets the default ``copies``). The first step's ZMP starts at the
    handover's ZMP (its ``torso_start`` x, y are replaced), as the walk's queue does."""
    if not 1 <= len(steps) <= MAX_PREVIEW_STEPS:
        raise PreviewError("steps", len(steps), f"must hold 1 to {MAX_PREVIEW_STEPS} steps")
    tau, dt = params.t_zmp, params.period
    if abs(tau - planner.spec.t_zmp_s) > 1e-12:
        raise PreviewError("t_zmp", tau, f"must be the walk's t_zmp_s {planner.spec.t_zmp_s}")
    n_copies = copies_for(params, planner.period) if copies is None else copies
    if not 1 <= n_copies <= MAX_PREVIEW_STEPS:
        raise PreviewError("copies", n_copies, f"must be in [1, {MAX_PREVIEW_STEPS}]")
    # the first step's ZMP starts where the walk's ended (the queue does the same)
    first = steps[0]
    zmp0 = start.state.zmp
    steps = [
        replace(first, torso_start=(float(zmp0[0]), float(zmp0[1]), first.torso_start[2])),
        *steps[1:],
    ]
    last = steps[-1]
    resume = reactive_steps(
        planner, last.left_end, last.right_end, last.torso_end, last.support, velocity, n_copies
    )
    switch = sum(_samples(s.period, dt, f"steps[{i}].period") for i, s in enumerate(steps))
    reference = step_reference([*steps, *resume], tau, dt)
    run, target, reached = hand_back(params, reference, start, switch, resume[0], weights, jerk)
    finish = Handover(
        time=start.time + switch * dt,
        state=reached,
        left=last.left_end,
        right=last.right_end,
        torso_yaw=last.torso_end[2],
        last_support=last.support,
    )
    return PreviewPlan(start, tuple(steps), tuple(resume), dt, run, switch, target, finish)


def walk_jerk(state: ComState, zmp_rate: Sequence[float], tau: float) -> FloatArray:
    """The analytic COM's jerk (2,) m/s³ from the LIPM: ``d³x/dt³ = (ẋ − ṗ)/τ²`` with the
    ZMP's rate ``zmp_rate`` (m/s) at that instant (a step's end: its second ramp's slope n)."""
    return np.asarray((state.velocity - np.asarray(zmp_rate, dtype=float)) / tau**2)
