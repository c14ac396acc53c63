"""Kick searches as Optuna studies (designer/tools/study.py, ``kick-designer tune``): they
persist, resume after ``kill -9``, share one storage between processes, prune, give the same
study wherever the steps run, and give Pareto fronts whose points validate and play."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import optuna
import pytest

from designer.cli import main
from designer.kick.io import Kick, kick_from_dict, load_kick
from designer.robot.platform import Robot
from designer.sim.play import play
from designer.tools.knobs import default_knobs, parse_knob, strike_element, values
from designer.tools.objectives import parse_objectives
from designer.tools.study import (
    GRACE_S,
    StudySpec,
    open_storage,
    open_study,
    result_of,
    run_study,
    storage_url,
    summary,
    trial_kick,
)
from designer.validate.report import validate_kick

from ..conftest import KICKS, ROOT, wait_for

FRONT = KICKS / "darwin_op" / "front_right.json"
WALK = KICKS / "darwin_op" / "walk_front_right.json"
PREVIEW = KICKS / "darwin_op" / "preview_front_right.json"
FINISHED = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)


def _slowed(tmp_path: Path, seconds: float = 0.3) -> Path:
    """The shipped front kick with a slower strike (most of its neighbours validate), as a file."""
    kick = load_kick(FRONT)
    doc = kick.model_dump()
    doc["elements"][strike_element(kick)]["duration"] = seconds
    path = tmp_path / "slow.json"
    path.write_text(json.dumps(kick_from_dict(doc).model_dump()))
    return path


def _tune(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, Any]:
    assert main(["tune", *args, "--json"]) == 0, capsys.readouterr().err
    doc: dict[str, Any] = json.loads(capsys.readouterr().out)
    return doc


def _study(db: Path, name: str) -> optuna.Study:
    return optuna.load_study(study_name=name, storage=storage_url(str(db), ROOT))


def test_a_study_records_its_candidates_and_resumes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src, db = _slowed(tmp_path), tmp_path / "studies.db"
    args = [str(src), "--storage", str(db), "--study", "s", "--trials", "1"]
    first = _tune(capsys, *args, "--candidates", "6", "--batch", "3")
    assert first["candidates"] == 6 and first["run"]["complete"] + first["run"]["invalid"] == 6
    again = _tune(capsys, *args, "--candidates", "4", "--batch", "3")
    assert again["candidates"] == 10  # resumed: the first run's candidates are kept
    study = _study(db, "s")
    trials = study.get_trials(states=FINISHED)
    kick = load_kick(src)
    ks = default_knobs(kick)
    assert trials[0].params == {k.path: float(v) for k, v in zip(ks, values(kick, ks), strict=True)}
    assert len({tuple(t.params.values()) for t in trials}) == 10  # the resumed run asked anew
    assert trial_kick(study, trials[0]) == kick  # the file's own kick is candidate 0
    shown = _tune(capsys, "--show", "s", "--storage", str(db))
    assert {"study", "candidates", "objectives", "pareto"} <= set(shown)
    assert shown["candidates"] == 10 and shown["objectives"] == [
        {"name": "score", "sense": "maximize"}
    ]
    complete = [t for t in trials if t.state == optuna.trial.TrialState.COMPLETE]
    best = max((t for t in complete if result_of(t)["valid"]), key=lambda t: t.values[0])
    assert [p["candidate"] for p in shown["pareto"]] == [best.number]
    out = tmp_path / "best.json"
    picked = _tune(capsys, "--best", "s", "--storage", str(db), "-o", str(out))
    assert picked["candidate"] == best.number and load_kick(out) == trial_kick(study, best)
    listed = _tune(capsys, "--list", "--storage", str(db))
    assert listed == [
        {"study": "s", "kick": "darwin_op/front_right", "objectives": ["score"], "candidates": 10}
    ]


def test_a_study_refuses_a_run_that_asks_another_search(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src, db = _slowed(tmp_path), tmp_path / "studies.db"
    args = ["tune", str(src), "--storage", str(db), "--study", "s", "--trials", "0"]
    assert main([*args, "--candidates", "1"]) == 0
    capsys.readouterr()
    assert main([*args, "--candidates", "1", "--objectives", "distance,falls"]) == 2
    err = capsys.readouterr().err
    assert "study 's' searches objectives" in err and '["distance", "falls"]' in err
    assert main([*args, "--knob", "elements[3].duration=0.25:0.35"]) == 2
    assert "study 's' searches knobs" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--knob", "elements[3].right_foot.x=1:0"], "LOW 1.0 must be below HIGH 0.0"),
        (["--objectives", "distance,falls", "--sampler", "cmaes"], "cmaes: optimises one"),
        (["--objectives", "speed"], "'speed' is not one of"),
        (["--pick", "min:falls"], "--pick chooses the point of --best NAME"),
        (["--candidates", "0"], "--candidates must be at least 1"),
        (["--sampler", "de"], "--sampler de keeps no study: give -o OUT"),
    ],
)
def test_bad_tune_options_are_refused_by_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    db = tmp_path / "studies.db"
    assert main(["tune", str(FRONT), "--storage", str(db), *extra]) == 2
    assert message in capsys.readouterr().err


def test_reading_back_a_missing_study_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["tune", "--show", "nope", "--storage", str(tmp_path / "s.db")]) == 2
    assert "no study 'nope'" in capsys.readouterr().err
    assert main(["tune", "--best", "nope", "--storage", str(tmp_path / "s.db")]) == 2
    assert "--best NAME writes the kick to -o OUT" in capsys.readouterr().err


def _spec(kick: Kick, objectives: str = "score", trials: int = 2, *knobs: str) -> StudySpec:
    ks = tuple(parse_knob(kick, k) for k in knobs) or default_knobs(kick)
    return StudySpec(kick, ks, parse_objectives(objectives, kick.type), trials, "trials")


def _history(study: optuna.Study) -> list[tuple[Any, ...]]:
    return [(t.state, t.params, t.values, result_of(t)) for t in study.get_trials()]


def test_the_same_seed_gives_the_same_study_in_one_process_and_on_the_pool(
    tmp_path: Path, darwin: Robot
) -> None:
    kick = load_kick(_slowed(tmp_path))
    studies = []
    for jobs in (1, 2):
        storage = open_storage(storage_url(str(tmp_path / f"jobs{jobs}.db"), ROOT))
        study = open_study(storage, "s", _spec(kick), "tpe", seed=3, batch=3)
        run_study(study, storage, darwin, 6, batch=3, jobs=jobs)
        studies.append(_history(study))
    assert studies[0] == studies[1]
    assert len({json.dumps(h[1]) for h in studies[0]}) == 6


@pytest.mark.slow
def test_pruning_stops_low_candidates_and_counts_the_simulations_saved(
    tmp_path: Path, darwin: Robot
) -> None:
    """The trials are the steps: a candidate in the bottom quarter at a step stops there, and
    the steps it did not run are counted; ``prune=False`` runs them all."""
    kick = load_kick(_slowed(tmp_path))
    spec = _spec(
        kick, "score", 3, "elements[3].duration=0.2:0.4", "elements[3].right_foot.z=0:0.05"
    )
    docs = {}
    for prune in (True, False):
        storage = open_storage(storage_url(str(tmp_path / f"prune{prune}.db"), ROOT))
        study = open_study(storage, "s", spec, "tpe", seed=1, prune=prune, batch=4)
        counts = run_study(study, storage, darwin, 16, batch=4)
        docs[prune] = summary(study)
        assert counts.saved == docs[prune]["simulations_saved"]
        valid = docs[prune]["complete"] + docs[prune]["pruned"]
        assert docs[prune]["simulations"] + counts.saved == 4 * valid
    assert docs[True]["pruned"] > 0 and docs[True]["simulations_saved"] > 0
    assert docs[False]["pruned"] == 0 and docs[False]["simulations_saved"] == 0
    for t in _study(tmp_path / "pruneTrue.db", "s").get_trials(states=FINISHED):
        r = result_of(t)  # a pruned candidate keeps the figures of the steps it ran
        if t.state == optuna.trial.TrialState.PRUNED:
            assert 1 <= r["simulations"] < 4 and r["figures"]["trials"] == r["simulations"] - 1
        else:
            assert r["simulations"] == (4 if r["valid"] else 0)


def _tune_process(src: Path, db: Path, *extra: str) -> subprocess.Popen[bytes]:
    argv = [sys.executable, "-m", "designer.cli", "tune", str(src), "--storage", str(db)]
    return subprocess.Popen(
        [*argv, "--study", "s", "--trials", "1", "--batch", "2", *extra],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        cwd=ROOT,
    )


def _states(db: Path) -> dict[str, int]:
    try:
        trials = _study(db, "s").get_trials(deepcopy=False)
    except KeyError:
        return {}
    return {s.name: sum(t.state == s for t in trials) for s in optuna.trial.TrialState}


@pytest.mark.slow
def test_a_study_survives_kill_9_and_resumes(tmp_path: Path) -> None:
    src, db = _slowed(tmp_path), tmp_path / "studies.db"
    proc = _tune_process(src, db, "--candidates", "200")
    try:
        wait_for(
            lambda: _states(db).get("COMPLETE", 0) >= 4 and _states(db).get("RUNNING", 0) > 0,
            "4 candidates finished and more running",
            timeout=300,
        )
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    killed = _states(db)
    done = killed["COMPLETE"] + killed["PRUNED"]
    stale = [
        t.params for t in _study(db, "s").get_trials(states=(optuna.trial.TrialState.RUNNING,))
    ]
    assert stale  # the candidates it was running when killed
    time.sleep(GRACE_S + 1)  # their heartbeat goes stale
    again = _tune_process(src, db, "--candidates", "4")
    assert again.wait(timeout=600) == 0, again.stderr.read() if again.stderr else ""
    study = _study(db, "s")
    after = study.get_trials(deepcopy=False)
    assert sum(t.state in FINISHED for t in after) == done + 4  # nothing finished was lost
    assert not [t for t in after if t.state == optuna.trial.TrialState.RUNNING]
    finished = [t.params for t in after if t.state in FINISHED]
    # the killed candidates were asked again and ran (with the knob values they had drawn: one
    # killed while drawing them keeps those it had, the sampler draws the rest)
    assert all(any(p.items() <= f.items() for f in finished) for p in stale)


@pytest.mark.slow
def test_two_processes_share_one_sqlite_study_without_losing_candidates(tmp_path: Path) -> None:
    src, db = _slowed(tmp_path), tmp_path / "studies.db"
    assert _tune_process(src, db, "--candidates", "1").wait(timeout=300) == 0  # made once
    procs = [_tune_process(src, db, "--candidates", "6", "--seed", str(s)) for s in (1, 2)]
    for p in procs:
        assert p.wait(timeout=600) == 0, p.stderr.read() if p.stderr else ""
    trials = _study(db, "s").get_trials(deepcopy=False)
    assert sum(t.state in FINISHED for t in trials) == 1 + 2 * 6
    assert len({json.dumps(t.params, sort_keys=True) for t in trials}) == len(trials)


def test_optuna_dashboard_loads_the_study(tmp_path: Path, darwin: Robot) -> None:
    dashboard = pytest.importorskip("optuna_dashboard")
    from wsgiref.util import setup_testing_defaults

    kick = load_kick(_slowed(tmp_path))
    url = storage_url(str(tmp_path / "studies.db"), ROOT)
    storage = open_storage(url)
    study = open_study(storage, "darwin_op/slow", _spec(kick, "distance,falls", 0), "nsga2")
    run_study(study, storage, darwin, 3, batch=3)
    app = dashboard.wsgi(url)

    def get(path: str) -> dict[str, Any]:
        environ: dict[str, Any] = {"PATH_INFO": path}
        setup_testing_defaults(environ)
        status: list[str] = []
        body = b"".join(app(environ, lambda s, h, *_: status.append(s)))
        assert status[0].startswith("200"), status
        doc: dict[str, Any] = json.loads(body)
        return doc

    studies = get("/api/studies")["study_summaries"]
    assert [s["study_name"] for s in studies] == ["darwin_op/slow"]
    detail = get(f"/api/studies/{studies[0]['study_id']}")
    assert len(detail["trials"]) == 3 and detail["objective_names"] == ["distance", "falls"]


@pytest.mark.slow
@pytest.mark.parametrize("file", [WALK, PREVIEW], ids=["walk_kick", "preview"])
def test_a_played_kicks_pareto_front_validates_and_plays(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], darwin: Robot, file: Path
) -> None:
    db = tmp_path / "studies.db"
    args = [str(file), "--storage", str(db), "--objectives", "distance,falls", "--trials", "1"]
    doc = _tune(capsys, *args, "--candidates", "6", "--batch", "3", "--sampler", "nsga2")
    assert doc["objectives"] == [
        {"name": "distance", "sense": "maximize"},
        {"name": "falls", "sense": "minimize"},
    ]
    front = doc["pareto"]
    assert front and all(p["figures"]["valid"] for p in front)
    study = _study(db, doc["study"])
    for point in front:
        kick = trial_kick(study, study.trials[point["candidate"]])
        assert validate_kick(kick, darwin).ok
        played = play(kick, darwin)  # the nominal step of the study, played again
        assert played.distance_m == pytest.approx(point["values"]["distance"])
        assert played.kicked and float(played.fell) <= point["values"]["falls"]
    out = tmp_path / "best.json"
    _tune(
        capsys,
        "--best",
        doc["study"],
        "--storage",
        str(db),
        "-o",
        str(out),
        "--pick",
        "falls<=0,max:distance",
    )
    assert validate_kick(load_kick(out), darwin).ok


def test_tune_generates_the_files_trajectory_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The file's kick is validated and then run as candidate 0 on the trajectory its
    validation generated (``--sampler de`` as well: its score before the search)."""
    from designer.motion.trajectory import generate
    from designer.sim.trials import _PLANS

    from ..conftest import spy_calls

    _PLANS.clear()
    calls = spy_calls(monkeypatch, generate)
    args = ["--storage", str(tmp_path / "s.db"), "--trials", "0", "--candidates", "1"]
    doc = _tune(capsys, str(FRONT), *args)
    assert doc["candidates"] == 1 and doc["pareto"][0]["candidate"] == 0
    assert len(calls) == 1
