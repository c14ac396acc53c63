"""The step queue: steps played one after another with a continuous analytic COM.

Each step, when it starts, gets its :class:`~designer.walk.analytic_zmp.ComSegment` from
:func:`~designer.walk.analytic_zmp.continuous_segment`: it starts from the COM's position and
velocity at that instant and ends with the divergent component ``ξ = x + τ·ẋ`` of the next
queued step's nominal start (the paper's boundary conditions, eq. 14), or at rest over
``C_{i+1}`` when nothing follows. With the queue empty the robot stands: the ZMP holds still at
the capture point ``ξ`` and the COM settles onto it (``x = ξ + (x0 − ξ)·e^{−t/τ}``).

Handing over (the preview kick of the next issue): :meth:`StepQueue.state` gives the COM
state (position, velocity, acceleration: eq. 13's initial value) at any time of the current
step, :meth:`StepQueue.hand_over` that state at the end of the current step together with the
feet and clears what is pending; another sub-controller then drives the COM, and
:meth:`StepQueue.resume` takes it back from whatever state it reached: the next step continues
that position and velocity. Times are s since :meth:`StepQueue.reset`; points (2,) m in the
walk's world frame.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .analytic_zmp import ComSegment, ComState, continuous_segment, nominal_segment
from .se2 import interpolate
from .step import Pose2, Side, Step

StepSource = Callable[[], "Step | None"]
"""Plans the step after the last one queued (``None``: no more steps)."""

STANDING_PERIOD = 1.0
"""Nominal period (s) of the standing segment; it extends past it unchanged."""


def standing_segment(tau: float, position: ArrayLike, velocity: ArrayLike) -> ComSegment:
    """The COM brought to rest from ``position``, ``velocity`` by a still ZMP at ξ."""
    x0 = np.asarray(position, dtype=float)
    xi = x0 + tau * np.asarray(velocity, dtype=float)
    period = STANDING_PERIOD
    return ComSegment(
        period, tau, 0.1 * period, 0.9 * period, xi.copy(), xi.copy(), xi.copy(),
        np.zeros(2), x0 - xi, np.zeros(2),
    )  # fmt: skip


def _nominal(step: Step, tau: float) -> ComSegment:
    return nominal_segment(
        step.period, tau, step.ph_single, step.torso_start[:2], step.zmp, step.torso_end[:2]
    )


def step_segment(step: Step, tau: float, state: ComState, following: Step | None) -> ComSegment:
    """The COM segment of ``step`` starting from ``state``, aiming at ``following``'s nominal
    start (or at rest over the step's end torso point when ``None``)."""
    if following is None:
        target = np.asarray(step.torso_end[:2])
    else:
        target = _nominal(following, tau).state(0.0).divergent(tau)
    return continuous_segment(
        step.period,
        tau,
        step.ph_single,
        state.zmp,
        step.zmp,
        step.torso_end[:2],
        state.position,
        state.velocity,
        target,
    )


@dataclass(frozen=True)
class Handover:
    """What another sub-controller takes over at ``time`` (s): the COM ``state`` (eq. 13), the
    feet (planar sole poses), the torso yaw (rad) and the foot that supported last."""

    time: float
    state: ComState
    left: Pose2
    right: Pose2
    torso_yaw: float
    last_support: Side | None


@dataclass(frozen=True)
class Played:
    """A step as played: its start ``time`` (s) and COM ``segment``."""

    time: float
    step: Step
    segment: ComSegment


class StepQueue:
    """Steps waiting and the one being played, with the COM between them.

    :meth:`push` appends steps, :meth:`advance` moves time on. The queue needs to know the step
    after the current one when the current starts (for its end target): push at least one step
    ahead while walking (:class:`~designer.walk.controller.WalkController` does).
    """

    def __init__(self, tau: float) -> None:
        self.tau = tau
        self.reset((0.0, 0.035, 0.0), (0.0, -0.035, 0.0), (0.0, 0.0))

    def reset(self, left: Pose2, right: Pose2, com: ArrayLike) -> None:
        """Stand on ``left`` and ``right`` with the COM at rest at ``com`` (2,) m; time 0."""
        self.time = 0.0
        self.pending: deque[Step] = deque()
        self.current: Played | None = None
        self.history: list[Played] = []
        self.left, self.right = left, right
        self.torso_yaw = float(interpolate([0.5], left, right)[0, 2])
        self.last_support: Side | None = None
        self._standing = (0.0, standing_segment(self.tau, com, (0.0, 0.0)))
        self._resumed: Handover | None = None

    def push(self, steps: Step | Iterable[Step]) -> None:
        """Queue ``steps`` after those waiting."""
        self.pending.extend([steps] if isinstance(steps, Step) else steps)

    def clear(self) -> list[Step]:
        """Drop the waiting steps (the current one finishes); returns them."""
        dropped = list(self.pending)
        self.pending.clear()
        return dropped

    @property
    def walking(self) -> bool:
        """True while a step is being played."""
        return self.current is not None

    def _segment(self) -> tuple[float, ComSegment]:
        if self.current is not None:
            return self.current.time, self.current.segment
        return self._standing

    def state(self, time: float | None = None) -> ComState:
        """The COM state at ``time`` (s; default now), within the current step or standing."""
        t0, seg = self._segment()
        return seg.state((self.time if time is None else time) - t0)

    def _start_next(self, time: float, source: StepSource | None) -> None:
        if source is not None:
            while len(self.pending) < 2:
                step = source()
                if step is None:
                    break
                self.pending.append(step)
        state = self.state(time)
        if self._resumed is not None and abs(time - self._resumed.time) < 1e-12:
            state = self._resumed.state  # keeps its ZMP, so ẍ = (x − p)/τ² is continuous too
        self._resumed = None
        if not self.pending:
            self.current = None
            self._standing = (time, standing_segment(self.tau, state.position, state.velocity))
            return
        step = self.pending.popleft()
        following = self.pending[0] if self.pending else None
        played = Played(time, step, step_segment(step, self.tau, state, following))
        self.current = played
        self.history.append(played)

    def advance(self, dt: float, source: StepSource | None = None) -> None:
        """Move time on by ``dt`` s, starting queued steps as the current one ends (or at once
        when standing). ``source`` is asked for more steps whenever one starts and fewer than
        two (it and the one after) are waiting; it returns ``None`` when there are no more."""
        end = self.time + dt
        while True:
            if self.current is None:
                if source is not None and not self.pending:
                    step = source()
                    if step is not None:
                        self.pending.append(step)
                if not self.pending:
                    break
                self._start_next(self.time, source)
                continue
            finish = self.current.time + self.current.step.period
            if finish > end + 1e-12:
                break
            self._finish(self.current.step)
            self._start_next(finish, source)
            if self.current is None:
                break
        self.time = end

    def _finish(self, step: Step) -> None:
        self.left, self.right = step.left_end, step.right_end
        self.torso_yaw = step.torso_end[2]
        self.last_support = step.support

    def hand_over(self) -> Handover:
        """End the walk after the current step: clears the waiting steps and returns the state
        at that step's end (or now, when standing) for another sub-controller."""
        self.clear()
        if self.current is None:
            return Handover(
                self.time, self.state(), self.left, self.right, self.torso_yaw, self.last_support
            )
        step = self.current.step
        t_end = self.current.time + step.period
        return Handover(
            t_end, self.state(t_end), step.left_end, step.right_end, step.torso_end[2], step.support
        )

    def resume(self, handover: Handover) -> None:
        """Take the COM back from another sub-controller: stand at ``handover``'s time, feet and
        COM state; the next pushed step continues from that position and velocity, and, when it
        starts at once, from the handover's ZMP (so from its acceleration too)."""
        self.pending.clear()
        self.current = None
        self.time = handover.time
        self.left, self.right = handover.left, handover.right
        self.torso_yaw = handover.torso_yaw
        self.last_support = handover.last_support
        s = handover.state
        # the standing segment keeps position and velocity; its ZMP is at ξ
        self._standing = (
            s_time := handover.time,
            standing_segment(self.tau, s.position, s.velocity),
        )
        del s_time
        self._resumed = handover

    def played(self) -> Sequence[Played]:
        """Every step played since :meth:`reset`, in order (the current one last)."""
        return tuple(self.history)
