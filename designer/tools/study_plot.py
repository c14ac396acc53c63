"""A study's candidates and Pareto front as a PNG scatter plot (the editor's Tune panel)."""

from __future__ import annotations

import io

import optuna
from optuna.trial import TrialState

from .study import pareto, result_of, spec_of

PLOT_DPI = 80


def front_png(study: optuna.Study) -> bytes:
    """The valid complete candidates of ``study`` in its first two objectives (one objective:
    over the candidate number), the Pareto front joined and coloured, candidate 0 (the kick the
    study started from) a red star. Needs matplotlib (the ``plot`` extra); the Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    spec = spec_of(study)
    names = [o.name for o in spec.objectives]
    done = [
        t
        for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        if result_of(t).get("valid")
    ]
    front = pareto(study)

    def xy(t: optuna.trial.FrozenTrial) -> tuple[float, float]:
        return (t.values[0], t.values[1]) if len(names) > 1 else (t.number, t.values[0])

    fig = Figure(figsize=(6, 4.5), dpi=PLOT_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    if done:
        xs, ys = zip(*map(xy, done), strict=True)
        ax.scatter(xs, ys, s=18, c="0.6", label="candidates")
    if front:
        xs, ys = zip(*map(xy, front), strict=True)
        ax.plot(xs, ys, "o-", c="tab:blue", label="Pareto front")
    start = [t for t in done if t.number == 0]
    if start:
        ax.plot(*xy(start[0]), "*", c="red", ms=14, label="the kick (candidate 0)")
    ax.set_xlabel(names[0] if len(names) > 1 else "candidate")
    ax.set_ylabel(names[1] if len(names) > 1 else names[0])
    ax.set_title(f"{study.study_name}: {len(done)} valid candidates")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
