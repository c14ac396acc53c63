"""Golden-file test: the CLI's figures, byte for byte, as they were recorded on today's code.

The safety net of issue 20 (the move of the code into layered packages): for every case below
the command is run through the installed ``kick-designer`` entry point's ``main`` (called with
argv, from the repository's root; all cases in one fresh interpreter that runs nothing else, see
:func:`test_cli_gives_its_golden_bytes`), and its exit code, stdout, stderr and (for ``export``)
output file are compared with ``tests/golden/``:

* ``simulate --json`` of every shipped stationary kick (and one ``--trials 2 --randomize``);
* ``play --json`` of every shipped walk-kick and preview file;
* ``compare --trials 2 --json`` (darwin_op, the default robot, and op3);
* ``export`` of every shipped kick in every format and both units (a walk-kick's refusal too);
* ``validate --json kicks`` (the library);
* ``bench --only core --json``: its sample counts, durations and joint count.

Everything is compared exactly except the values of the keys in :data:`NOT_COMPARED`, which
are wall-clock timings of this host (their keys and order are still compared). A JSON stdout is
kept parsed, in the command's key order, when the command printed exactly
``json.dumps(doc, indent=2)`` (so its bytes are still fixed), else as text. Exports
are stored as their size and sha256, an ``.npz`` as each array's dtype, shape and sha256 of its
bytes (the zip itself holds write times), with a few whole CSV files in
``tests/golden/export/whole/`` so that a failure can be read as a diff.

The figures come from floating point: the goldens are tied to the builds of MuJoCo, pinocchio,
numpy and scipy that ``make venv`` installs on x86-64, and the commands run with the CPU
kernels of numpy and its BLAS held to AVX2's (:data:`PORTABLE_FLOATS`), so that an AVX-512
machine gives the same bytes. Another build may differ in the last digits, which this test
reports as a difference.

Regenerate with ``python -m tests.golden_update`` (it renders every case twice, in two fresh
processes in opposite orders, and writes only when both agree; ``--subprocess`` makes the second
render run each command as its own ``kick-designer`` process). Regenerating is a reviewed
decision, taken when a figure is meant to change and said so in the commit; never a way to make
this test pass.
"""

from __future__ import annotations

import contextlib
import difflib
import hashlib
import io
import json
import os
import subprocess
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"
WHOLE = GOLDEN / "export" / "whole"

NOT_COMPARED: dict[str, frozenset[str]] = {
    # command: keys of its --json (at any depth) whose values are wall-clock figures of the host
    "bench": frozenset(
        {
            "generate_ms",
            "generate_x_realtime",
            "validate_ms",
            "ik_analytic_us_per_sample",
            "ik_numeric_us_per_sample",
            "ik_numeric_remembered_us_per_sample",
            "ik_numeric_over_analytic",
            "generate_front_right_ms",
            "multibody_zmp_front_right_ms",
            "validate_speed_errors_unsearched_ms",
            "validate_speed_errors_searched_ms",
            "preview_gains_ms_n150",
            "preview_boundary_solve_ms",
            # the same over one raw MuJoCo step of the run (designer/tools/bench_baseline.py)
            "generate_in_mujoco_steps",
            "validate_in_mujoco_steps",
            "ik_analytic_per_sample_in_mujoco_steps",
            "ik_numeric_per_sample_in_mujoco_steps",
            "ik_numeric_remembered_per_sample_in_mujoco_steps",
            "generate_front_right_in_mujoco_steps",
            "multibody_zmp_front_right_in_mujoco_steps",
            "validate_speed_errors_unsearched_in_mujoco_steps",
            "validate_speed_errors_searched_in_mujoco_steps",
            "preview_gains_n150_in_mujoco_steps",
            "preview_boundary_solve_in_mujoco_steps",
            "baseline_mujoco_step_us",
        }
    ),
}
"""What is not compared, and nothing else: the value of each of these keys becomes
:data:`TIMING` (each must occur in its command's output, so the list cannot go stale)."""
TIMING = "<wall time: not compared>"
TMP = "$TMP"
"""Stands for the temporary folder of an export's output file in its stdout and stderr."""

FORMATS = ("csv", "json", "npz", "ros2")
UNITS = ("model", "robot")
WHOLE_CSV = (
    ("darwin_op", "front_left", "model"),
    ("darwin_op", "front_left", "robot"),
    ("op3", "preview_front_left", "model"),
)
"""Exports also kept whole (robot, kick, units), in CSV: readable diffs of a failure."""
COMPARE_ROBOTS = ("darwin_op", "op3")


@dataclass(frozen=True)
class Step:
    """One command: its argv (paths relative to the repository) and, for ``export``, the
    format and units of the output file it writes (``-o OUT`` is added when run)."""

    argv: tuple[str, ...]
    export: tuple[str, str] | None = None


@dataclass(frozen=True)
class Case:
    """Commands whose records are kept together in ``tests/golden/<name>.json``."""

    name: str
    steps: tuple[Step, ...]

    @property
    def golden(self) -> Path:
        return GOLDEN / f"{self.name}.json"


def shipped_kicks() -> list[tuple[str, str, str]]:
    """(robot, kick, type) of every kick file in ``kicks/``, sorted (read as plain JSON, so
    that the test does not depend on where the library keeps its loader)."""
    found = []
    for path in sorted((ROOT / "kicks").glob("*/*.json")):
        if path.parent.name.startswith("."):  # kicks/.history/: the editor's replaced versions
            continue
        doc = json.loads(path.read_text(encoding="utf-8"))
        found.append((path.parent.name, path.stem, str(doc.get("type", "stationary"))))
    return found


def kick_path(robot: str, kick: str) -> str:
    return f"kicks/{robot}/{kick}.json"


def robot_option(robot: str) -> tuple[str, ...]:
    """``--robot ROBOT``, or nothing for compare's default robot (the issue's own command)."""
    return () if robot == "darwin_op" else ("--robot", robot)


def cases() -> list[Case]:
    """Every case of the golden test (see the module docstring)."""
    kicks = shipped_kicks()
    out = [
        Case(f"simulate/{r}.{k}", (Step(("simulate", "--json", kick_path(r, k))),))
        for r, k, t in kicks
        if t == "stationary"
    ]
    trials = ("simulate", "--json", "--trials", "2", "--randomize", "--seed", "0")
    out.append(
        Case(
            "simulate/darwin_op.front_left.trials2",
            (Step((*trials, kick_path("darwin_op", "front_left"))),),
        )
    )
    out += [
        Case(f"play/{r}.{k}", (Step(("play", "--json", kick_path(r, k))),))
        for r, k, t in kicks
        if t in ("walk_kick", "preview")
    ]
    out += [
        Case(f"compare/{r}", (Step(("compare", "--trials", "2", "--json", *robot_option(r))),))
        for r in COMPARE_ROBOTS
    ]
    out += [
        Case(
            f"export/{r}.{k}",
            tuple(
                Step(("export", "--format", f, "--units", u, kick_path(r, k)), (f, u))
                for f in FORMATS
                for u in UNITS
            ),
        )
        for r, k, _ in kicks
    ]
    out.append(Case("validate/kicks", (Step(("validate", "--json", "kicks")),)))
    out.append(Case("bench/core", (Step(("bench", "--only", "core", "--json")),)))
    return out


Runner = Callable[[list[str]], tuple[int, str, str]]


def cli_main() -> Callable[[list[str]], int]:
    """The ``main`` of the installed ``kick-designer`` console script (``pyproject.toml``'s
    ``[project.scripts]``), wherever the code keeps it."""
    (script,) = entry_points(group="console_scripts", name="kick-designer")
    main: Callable[[list[str]], int] = script.load()
    return main


def run_in_process(argv: list[str]) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``kick-designer ARGV`` run in this process (stdout and
    stderr are not terminals, as in a pipe; Python warnings are kept out of stderr)."""
    main = cli_main()
    out_bytes, err_bytes = io.BytesIO(), io.BytesIO()
    out = io.TextIOWrapper(out_bytes, encoding="utf-8", newline="\n")
    err = io.TextIOWrapper(err_bytes, encoding="utf-8", newline="\n")
    with (
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
        warnings.catch_warnings(record=True),
    ):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's usage errors
            code = exc.code if isinstance(exc.code, int) else 2
    out.flush()
    err.flush()
    return code, out_bytes.getvalue().decode(), err_bytes.getvalue().decode()


def run_subprocess(argv: list[str]) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of the ``kick-designer`` script beside this Python."""
    script = Path(sys.executable).parent / "kick-designer"
    done = subprocess.run(
        [str(script), *argv], cwd=ROOT, capture_output=True, env=cli_env(), check=False
    )
    return done.returncode, done.stdout.decode(), done.stderr.decode()


PORTABLE_FLOATS = {
    "OPENBLAS_CORETYPE": "Haswell",
    "OPENBLAS_NUM_THREADS": "1",
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
}
"""The commands' floating point held to the same CPU kernels on every x86-64 machine with AVX2:
numpy's and scipy's OpenBLAS pick their kernels by the CPU (``OPENBLAS_CORETYPE=Sandybridge``
moves the exported joint angles' last bits on an AVX2 VM, whose goldens differed from the
previous VM's in 18 files, darwin_op's simulated distance by 3e-4 m), and numpy dispatches its
own loops by it; both are held to the AVX2 ones (MuJoCo and pinocchio are compiled for a fixed
instruction set)."""


def cli_env() -> dict[str, str]:
    """The environment the commands run in: this one without ``KICK_DESIGNER_ROBOTS`` (the
    shipped robots/), with :data:`PORTABLE_FLOATS`."""
    env = {k: v for k, v in os.environ.items() if k != "KICK_DESIGNER_ROBOTS"}
    return env | PORTABLE_FLOATS


@contextlib.contextmanager
def at_root() -> Iterator[None]:
    """In the repository's root, without ``KICK_DESIGNER_ROBOTS``."""
    saved = os.environ.pop("KICK_DESIGNER_ROBOTS", None)
    try:
        with contextlib.chdir(ROOT):
            yield
    finally:
        if saved is not None:
            os.environ["KICK_DESIGNER_ROBOTS"] = saved


def strip(command: str, doc: Any) -> Any:
    """``doc`` with the values of :data:`NOT_COMPARED`'s keys for ``command`` replaced by
    :data:`TIMING`; each of them must occur."""
    keys = NOT_COMPARED.get(command, frozenset())
    seen: set[str] = set()

    def walk(x: Any) -> Any:
        if isinstance(x, dict):
            seen.update(keys & x.keys())
            return {k: TIMING if k in keys else walk(v) for k, v in x.items()}
        if isinstance(x, list):
            return [walk(v) for v in x]
        return x

    stripped = walk(doc)
    missing = keys - seen
    if missing:
        raise AssertionError(f"{command}: NOT_COMPARED names keys it no longer prints: {missing}")
    return stripped


def digest(data: bytes) -> dict[str, Any]:
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def npz_digest(data: bytes) -> dict[str, Any]:
    """Each array of an ``.npz`` (in its order): dtype, shape and the sha256 of its bytes (C
    order); the ``meta`` string array also whole."""
    arrays: dict[str, Any] = {}
    with np.load(io.BytesIO(data), allow_pickle=False) as npz:
        for name in npz.files:
            a = npz[name]
            arrays[name] = {
                "dtype": a.dtype.str,
                "shape": list(a.shape),
                "sha256": hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest(),
            }
            if name == "meta":
                arrays[name]["value"] = json.loads(str(a))
    return {"arrays": arrays}


def record(step: Step, run: Runner, tmp: Path) -> tuple[dict[str, Any], bytes | None]:
    """What ``step`` gives, in the form the goldens keep, and an export's raw bytes."""
    argv = list(step.argv)
    out_file, fmt = None, None
    if step.export is not None:
        fmt = step.export[0]
        out_file = tmp / f"out.{fmt}"
        out_file.unlink(missing_ok=True)
        argv = [*argv[:1], "-o", str(out_file), *argv[1:]]
    code, stdout, stderr = run(argv)
    rec: dict[str, Any] = {"argv": list(step.argv), "exit_code": code}
    stdout, stderr = stdout.replace(str(tmp), TMP), stderr.replace(str(tmp), TMP)
    try:
        doc = json.loads(stdout)
    except ValueError:
        doc = None
    if doc is not None and json.dumps(doc, indent=2) + "\n" == stdout:
        rec["stdout_json"] = strip(step.argv[0], doc)
    else:
        rec["stdout"] = stdout
    rec["stderr"] = stderr
    data = None
    if out_file is not None and out_file.exists():
        data = out_file.read_bytes()
        rec["output"] = npz_digest(data) if fmt == "npz" else digest(data)
    return rec, data


def whole_name(robot: str, kick: str, units: str) -> str:
    return f"{robot}.{kick}.{units}.csv"


def render(case: Case, run: Runner) -> tuple[str, dict[str, bytes]]:
    """The golden text of ``case`` and the whole files it keeps (name → bytes)."""
    records: list[dict[str, Any]] = []
    whole: dict[str, bytes] = {}
    with tempfile.TemporaryDirectory(prefix="golden-") as tmp, at_root():
        for step in case.steps:
            rec, data = record(step, run, Path(tmp))
            records.append(rec)
            if step.export is not None and step.export[0] == "csv" and data is not None:
                robot, kick = Path(step.argv[-1]).parent.name, Path(step.argv[-1]).stem
                if (robot, kick, step.export[1]) in WHOLE_CSV:
                    whole[whole_name(robot, kick, step.export[1])] = data
    return json.dumps(records, indent=1, ensure_ascii=False) + "\n", whole


def diff(expected: str, actual: str, what: str, lines: int = 60) -> str:
    """The first ``lines`` lines of the unified diff golden → now."""
    out = difflib.unified_diff(
        expected.splitlines(), actual.splitlines(), f"golden {what}", f"now {what}", lineterm=""
    )
    shown = [line for _, line in zip(range(lines), out, strict=False)]
    return "\n".join(shown)


CASES = cases()


def files(folder: Path) -> set[str]:
    """The golden files under ``folder`` (``.json`` and ``.csv``), relative, in posix form."""
    return {
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if p.is_file() and p.suffix in (".json", ".csv")
    }


def differing(a: Path, b: Path) -> list[str]:
    """Golden files that differ in bytes between ``a`` and ``b``, or are only in one."""
    names = files(a) | files(b)
    return sorted(
        n
        for n in names
        if not ((a / n).is_file() and (b / n).is_file())
        or (a / n).read_bytes() != (b / n).read_bytes()
    )


def render_fresh(folder: Path, *options: str) -> subprocess.CompletedProcess[str]:
    """Render every case into ``folder`` in a fresh interpreter that runs nothing else
    (``python -m tests.golden_update --render FOLDER``): the library's caches then hold only
    what these cases put there, in their order (see :func:`test_cli_gives_its_golden_bytes`)."""
    cmd = [sys.executable, "-m", "tests.golden_update", "--render", str(folder), *options]
    return subprocess.run(cmd, cwd=ROOT, env=cli_env(), capture_output=True, text=True, check=False)


CASES = cases()


@pytest.mark.slow
def test_cli_gives_its_golden_bytes(tmp_path: Path) -> None:
    """Every case's commands give what was recorded (``python -m tests.golden_update``).

    They run in one fresh interpreter, not in pytest's: a command's last digits may depend on
    what the process computed before (the numeric leg IK remembers its solutions and warm-starts
    from them, so NAO's joint angles move by up to 1.4e-10 rad after other NAO kicks were
    solved in the same process, which an exported CSV shows), and under ``pytest -n`` a worker
    has run other tests first."""
    done = render_fresh(tmp_path)
    assert done.returncode == 0, f"rendering failed:\n{done.stderr[-4000:]}"
    bad = differing(GOLDEN, tmp_path)
    shown = []
    for name in bad[:5]:
        kept, now = GOLDEN / name, tmp_path / name
        if not kept.is_file() or not now.is_file():
            shown.append(f"{name}: {'no golden' if now.is_file() else 'no case'}")
            continue
        shown.append(diff(kept.read_text(encoding="utf-8"), now.read_text(encoding="utf-8"), name))
    assert not bad, f"{len(bad)} golden files differ: {', '.join(bad)}\n" + "\n".join(shown)


def test_goldens_are_the_cases() -> None:
    """Every case has its golden and every golden file its case (a shipped kick added or
    removed changes the set: regenerate, reviewed)."""
    kept = {p.relative_to(GOLDEN).as_posix() for p in GOLDEN.rglob("*.json")}
    wanted = {c.golden.relative_to(GOLDEN).as_posix() for c in CASES}
    assert kept - wanted == set(), "goldens without a case"
    assert wanted - kept == set(), "cases without a golden (python -m tests.golden_update)"
    assert {p.name for p in WHOLE.glob("*.csv")} == {whole_name(*w) for w in WHOLE_CSV}


def test_a_key_not_compared_must_be_printed() -> None:
    """A key of :data:`NOT_COMPARED` that a command no longer prints is an error, not a silent
    no-op (the list says exactly what is not compared)."""
    kept = {"core": {"samples": 401.0, **dict.fromkeys(NOT_COMPARED["bench"], 1.0)}}
    assert strip("bench", kept)["core"] == {"samples": 401.0} | dict.fromkeys(
        NOT_COMPARED["bench"], TIMING
    )
    with pytest.raises(AssertionError, match="generate_ms"):
        strip("bench", {"core": {k: 1.0 for k in NOT_COMPARED["bench"] - {"generate_ms"}}})
