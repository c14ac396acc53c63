"""What MuJoCo was asked to step in a run, and the same steps again in MuJoCo's own loop.

:class:`StepTrace` records every ``mujoco.mj_step`` call made while it is active (the model,
its physics step, the number of steps, the controls and applied forces they ran with) and the
state each stepped ``MjData`` started and ended from; :func:`replay` steps the same schedule
from the same states with ``mujoco.rollout`` (MuJoCo's C loop, no Python between steps), one
call per run of steps of one physics step, and says whether it ended in the same state bit for
bit. The closed-loop run and its replay then do the same MuJoCo work: their wall times compare
the loop's Python with nothing else (``kick-designer bench --only simulation``).

Units: s; MuJoCo's own state vectors (``mjSTATE_FULLPHYSICS``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from types import TracebackType
from typing import Any

import mujoco
import numpy as np
from mujoco import rollout

from ..frames import FloatArray

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS
INPUTS = int(mujoco.mjtState.mjSTATE_CTRL) | int(mujoco.mjtState.mjSTATE_XFRC_APPLIED)


def _state(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """``data``'s full physics state (``mjSTATE_FULLPHYSICS``)."""
    state = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, state, FULL)
    return state


@dataclass
class Chain:
    """The steps of one ``MjData``: its state and warm start before the first, the inputs of
    every call (rows of ``ctrl`` then ``xfrc_applied``, each with its physics step s and its
    number of steps), and its state after the last."""

    model: mujoco.MjModel
    start: FloatArray
    warmstart: FloatArray
    inputs: list[FloatArray] = field(default_factory=list)
    timesteps: list[float] = field(default_factory=list)
    counts: list[int] = field(default_factory=list)
    end: FloatArray | None = None

    @property
    def steps(self) -> int:
        """Physics steps stepped."""
        return sum(self.counts)


class StepTrace:
    """A context in which every ``mujoco.mj_step`` is recorded (and still run) per ``MjData``
    (:class:`Chain`), in call order. For a benchmark: it wraps ``mujoco.mj_step`` while
    active, so only code that calls it as ``mujoco.mj_step`` is seen."""

    def __init__(self) -> None:
        self.chains: dict[int, Chain] = {}
        self._step: Callable[..., None] | None = None

    @property
    def steps(self) -> int:
        """Physics steps recorded, every ``MjData`` together."""
        return sum(c.steps for c in self.chains.values())

    def __enter__(self) -> StepTrace:
        step = self._step = mujoco.mj_step

        def traced(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
            chain = self.chains.get(id(d))
            if chain is None:
                chain = self.chains[id(d)] = Chain(m, _state(m, d), d.qacc_warmstart.copy())
            chain.inputs.append(np.concatenate((d.ctrl, d.xfrc_applied.ravel())))
            chain.timesteps.append(float(m.opt.timestep))
            chain.counts.append(int(nstep))
            step(m, d, nstep=nstep)
            chain.end = _state(m, d)

        mujoco.mj_step = traced
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        mujoco.mj_step = self._step


@dataclass(frozen=True)
class Segment:
    """A run of steps of one physics step ``timestep`` (s): its inputs (nstep, ninput)."""

    timestep: float
    inputs: FloatArray


def segments(chain: Chain) -> list[Segment]:
    """``chain``'s steps grouped into runs of one physics step, an input row per step."""
    out: list[Segment] = []
    rows: list[FloatArray] = []
    current = None
    for row, dt, n in zip(chain.inputs, chain.timesteps, chain.counts, strict=True):
        if current is not None and dt != current:
            out.append(Segment(current, np.array(rows)))
            rows = []
        current = dt
        rows.extend([row] * n)
    if current is not None:
        out.append(Segment(current, np.array(rows)))
    return out


@dataclass(frozen=True)
class Replay:
    """The recorded steps run again: ``cpu_s`` MuJoCo's CPU time for them (s, the calling
    thread's, so that other processes' load does not count; best of the repeats),
    ``steps`` their number, ``identical`` every chain ended in its recorded state bit for
    bit."""

    cpu_s: float
    steps: int
    identical: bool


def _run_chain(chain: Chain, parts: list[Segment], data: mujoco.MjData) -> tuple[float, bool]:
    """Step ``chain`` again on ``data`` from its start: MuJoCo's CPU time (s, this thread's)
    and whether it ended in the recorded state."""
    model = chain.model
    timestep = model.opt.timestep
    state, warm = chain.start[None].copy(), chain.warmstart[None].copy()
    outputs: list[tuple[Any, Any]] = [
        (
            np.empty((1, len(p.inputs), state.shape[1])),
            np.empty((1, len(p.inputs), model.nsensordata)),
        )
        for p in parts
    ]
    cpu = 0.0
    try:
        for part, (state_out, sensor_out) in zip(parts, outputs, strict=True):
            model.opt.timestep = part.timestep
            t0 = time.thread_time()
            rollout.rollout(
                model,
                data,
                state,
                part.inputs[None],
                control_spec=INPUTS,
                initial_warmstart=warm,
                state=state_out,
                sensordata=sensor_out,
            )
            cpu += time.thread_time() - t0
            state = state_out[:, -1].copy()
            warm = data.qacc_warmstart[None].copy()
    finally:
        model.opt.timestep = timestep
    end = chain.end
    return cpu, end is not None and bool(np.array_equal(state[0], end))


def replay(trace: StepTrace, repeats: int = 3) -> Replay:
    """Run ``trace``'s steps again in ``mujoco.rollout``, each chain on a new ``MjData`` of its
    model (best of ``repeats``)."""
    best, identical = np.inf, True
    plans = [(c, segments(c)) for c in trace.chains.values()]
    for _ in range(repeats):
        cpu = 0.0
        for chain, parts in plans:
            c, same = _run_chain(chain, parts, mujoco.MjData(chain.model))
            cpu, identical = cpu + c, identical and same
        best = min(best, cpu)
    return Replay(float(best), trace.steps, identical)
