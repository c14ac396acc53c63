"""Bounds on the work one request, command or editor action may start.

Every compute path (generation, validation, export, simulation, trials) goes through these
checks, so a kick that is legal as a file (up to 200 elements of 10 s) cannot make the library
compute for minutes. The bounds are generous for real kicks: a 4 s kick at 100 Hz is 401
samples and about 6 simulated seconds.
"""

from __future__ import annotations

import math

from .errors import WorkLimitError

MAX_SAMPLES = 20_000
"""Trajectory samples one generation may compute (duration × rate + 1)."""

MAX_SIM_SECONDS = 400.0
"""Simulated seconds one simulation request may run, all trials together (s)."""

MAX_ROBUSTNESS_SIM_SECONDS = 2_000.0
"""Simulated seconds one ``robustness`` grid may run (s): its default grid is 156 runs (30
placements and 48 pushes, each with and without the stabiliser), about 1,450 s for a 3.3 s kick;
the bound is raised for that command only."""

MAX_COMPARE_SIM_SECONDS = 2_500.0
"""Simulated seconds one ``compare`` may run (s): each trial plays the three controllers' kicks
(at most about 63 s together, counting each play's whole approach allowance: 20 trials are
about 1,260 s); the bound is raised for that command only."""

SIM_OVERHEAD_S = 6.0
"""Simulated seconds a kick costs beyond its own duration: the settle before it and the ball's
roll after it, at most (s)."""


def samples_for(duration_s: float, rate_hz: float) -> int:
    """Samples of a trajectory ``duration_s`` long at ``rate_hz``: ⌊duration·rate⌋ + 1."""
    return math.floor(duration_s * rate_hz) + 1


def check_samples(duration_s: float, rate_hz: float, field: str = "rate") -> int:
    """The sample count, or :class:`WorkLimitError` when it exceeds :data:`MAX_SAMPLES`."""
    n = samples_for(duration_s, rate_hz)
    if n > MAX_SAMPLES:
        raise WorkLimitError(
            field,
            f"rate {rate_hz:g} Hz × duration {duration_s:g} s = {n} samples; "
            f"the limit is {MAX_SAMPLES} samples",
        )
    return n


def check_simulation(
    duration_s: float, runs: int, field: str = "trials", limit_s: float = MAX_SIM_SECONDS
) -> float:
    """Simulated seconds of ``runs`` simulations of a kick ``duration_s`` long, or
    :class:`WorkLimitError` when they exceed ``limit_s`` (default :data:`MAX_SIM_SECONDS`)."""
    seconds = (duration_s + SIM_OVERHEAD_S) * max(1, runs)
    if seconds > limit_s:
        raise WorkLimitError(
            field,
            f"{runs} run(s) × ({duration_s:g} s kick + {SIM_OVERHEAD_S:g} s settle and roll) = "
            f"{seconds:g} simulated s; the limit is {limit_s:g} s",
        )
    return seconds
