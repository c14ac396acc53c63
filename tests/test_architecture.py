"""The packages' import graph has no cycle, ``designer``'s packages import only downward
(:data:`LAYERS`), and ``designer``'s public API loads on first use.

The graph is read from the source with :mod:`ast`: every ``import`` and ``from ... import`` of a
module, at module level or inside a function, is an edge to the module it names (``from a
import b`` to ``a.b`` when that is a module, else to ``a``) and to that module's enclosing
packages (importing ``a.b.c`` runs ``a/b/__init__.py``), but not to the importer's own
enclosing packages (Python has loaded them before the importer). Imports under ``if
TYPE_CHECKING:`` are left out: they never run.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from .conftest import ROOT

Graph = dict[str, set[str]]


def _modules(root: Path, package: str) -> dict[str, tuple[Path, bool]]:
    """Dotted name → (file, is a package) of every module of ``package`` under ``root``."""
    found = {}
    for path in sorted((root / package).rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        found[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return found


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement of ``tree`` that can run (not under ``if TYPE_CHECKING:``)."""
    todo: list[ast.AST] = [tree]
    while todo:
        node = todo.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            todo.extend(node.orelse)
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        todo.extend(ast.iter_child_nodes(node))


def _imported(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> list[str]:
    """The dotted names ``node`` (in ``module``) imports: modules or, for ``from a import b``
    where ``a.b`` is not a module, ``a``."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if node.level:
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        prefix = ".".join(base + ([node.module] if node.module else []))
    else:
        prefix = node.module or ""
    return [prefix, *(f"{prefix}.{alias.name}" for alias in node.names)]


def import_graph(root: Path, package: str) -> Graph:
    """Module → the modules of ``package`` it imports (see the module docstring)."""
    modules = _modules(root, package)
    graph: Graph = {}
    for name, (path, is_package) in modules.items():
        targets: set[str] = set()
        for node in _imports(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            for target in _imported(node, name, is_package):
                if target not in modules:
                    continue
                parts = target.split(".")
                for i in range(1, len(parts) + 1):
                    enclosing = ".".join(parts[:i])
                    if enclosing in modules and not (name + ".").startswith(enclosing + "."):
                        targets.add(enclosing)
        targets.discard(name)
        graph[name] = targets
    return graph


def strongly_connected(graph: Graph) -> list[list[str]]:
    """The groups of more than one module that import each other, each sorted (Tarjan's
    algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return groups


def shortest_cycle(graph: Graph, group: list[str]) -> list[str]:
    """The shortest way from ``group``'s first member back to itself within ``group`` (breadth
    first), as ``[a, b, ..., a]``."""
    start, members = group[0], set(group)
    came_from: dict[str, str] = {}  # breadth first from start, until it is reached again
    frontier = [start]
    while start not in came_from:
        reached = []
        for v in frontier:
            for w in sorted(graph[v] & members):
                if w not in came_from:
                    came_from[w] = v
                    reached.append(w)
        frontier = reached
    back, v = [], came_from[start]
    while v != start:
        back.append(v)
        v = came_from[v]
    return [start, *reversed(back), start]


def cycles(graph: Graph) -> list[list[str]]:
    """One cycle (``[a, b, ..., a]``) through each strongly connected group of modules that
    import each other (:func:`strongly_connected`, then :func:`shortest_cycle`)."""
    return [shortest_cycle(graph, group) for group in strongly_connected(graph)]


@pytest.mark.parametrize("package", ["designer", "server"])
def test_no_import_cycle(package: str) -> None:
    found = cycles(import_graph(ROOT, package))
    assert found == [], "import cycles:\n" + "\n".join(" → ".join(c) for c in found)


LAYERS: tuple[frozenset[str], ...] = tuple(
    frozenset(layer)
    for layer in (
        ("errors", "files", "limits", "cache", "frames"),
        ("kick",),
        ("robot",),
        ("motion",),
        ("feedback",),
        ("walk",),
        ("preview",),
        ("validate",),
        ("controllers",),
        ("sim",),
        ("tools",),
        ("commands",),
        ("cli",),
    )
)
"""designer's packages and top-level modules, lowest first (see each package's docstring)."""

MAY_IMPORT: dict[str, frozenset[str]] = {
    name: layer.union(*LAYERS[:i]) - {name} for i, layer in enumerate(LAYERS) for name in layer
}
"""Each package or top-level module of ``designer`` → what of ``designer`` it may import: its
own layer's other members and every layer below it."""


def layer_violations(
    graph: Graph, package: str, may_import: dict[str, frozenset[str]]
) -> list[str]:
    """Each import in ``graph`` from one part of ``package`` (its first dotted level below the
    package) to another part that ``may_import`` does not allow, as ``"a.b -> c.d"``; a part
    missing from ``may_import`` is one line too. Imports of the package itself are allowed (its
    ``__init__`` holds the public API, loaded lazily), and an edge to a part's ``__init__`` is
    left out when the importer names a module of that part too."""
    found = []
    prefix = package + "."
    parts = {name.removeprefix(prefix).split(".")[0] for name in graph if name.startswith(prefix)}
    found += [f"{part}: in no layer" for part in sorted(parts - set(may_import))]
    for name in sorted(graph):
        if not name.startswith(prefix):
            continue
        mine = name.removeprefix(prefix).split(".")[0]
        targets = {t.removeprefix(prefix) for t in graph[name] if t.startswith(prefix)}
        for target in sorted(targets):
            theirs = target.split(".")[0]
            if theirs == mine or theirs in may_import.get(mine, frozenset()):
                continue
            if target == theirs and any(t.startswith(theirs + ".") for t in targets):
                continue
            found.append(f"{name.removeprefix(prefix)} -> {target}")
    return found


def test_designer_imports_only_downward() -> None:
    found = layer_violations(import_graph(ROOT, "designer"), "designer", MAY_IMPORT)
    assert found == [], "imports against the layers:\n" + "\n".join(found)


def test_a_layer_violation_and_an_unlisted_part_are_found(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/base.py": "import json\n",
            "pkg/low/__init__.py": "",
            "pkg/low/a.py": "from .. import base\nfrom ..high import b\n",
            "pkg/high/__init__.py": "",
            "pkg/high/b.py": "from ..low.a import x\nfrom .. import base\n",
            "pkg/extra.py": "",
        },
    )
    layers = {"base": frozenset(), "low": frozenset({"base"}), "high": frozenset({"base", "low"})}
    found = layer_violations(import_graph(tmp_path, "pkg"), "pkg", layers)
    assert found == ["extra: in no layer", "low.a -> high.b"]


PANELS = ("server.editor.player", "server.editor.live")
"""The editor's panels outside ``server/editor/panels/`` (the timeline, the Live tab)."""


def panel_imports(root: Path) -> dict[str, set[str]]:
    """Each editor panel module (every module of ``server/editor/panels/`` and :data:`PANELS`)
    → the tab and the other panel modules it imports, ``TYPE_CHECKING`` imports included: a
    panel depends on :class:`server.editor.contract.TabApi` only."""
    modules = _modules(root, "server")
    panels = {
        name
        for name, (_, is_package) in modules.items()
        if (name.startswith("server.editor.panels.") and not is_package) or name in PANELS
    }
    found = {}
    for name in sorted(panels):
        path, is_package = modules[name]
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        named = {
            target
            for node in ast.walk(tree)
            if isinstance(node, (ast.Import, ast.ImportFrom))
            for target in _imported(node, name, is_package)
        }
        found[name] = named & ((panels - {name}) | {"server.editor.tab"})
    return found


def test_no_panel_imports_the_tab_or_another_panel() -> None:
    found = panel_imports(ROOT)
    assert "server.editor.panels.check" in found and "server.editor.player" in found
    assert {name: named for name, named in found.items() if named} == {}


def test_a_panel_importing_a_sibling_is_found(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "server/__init__.py": "",
            "server/editor/__init__.py": "",
            "server/editor/tab.py": "",
            "server/editor/player.py": "from .panels.a import A\n",
            "server/editor/panels/__init__.py": "",
            "server/editor/panels/a.py": "import typing\nif typing.TYPE_CHECKING:\n"
            "    from ..tab import EditorTab\n",
            "server/editor/panels/b.py": "from ..contract import TabApi\n",
        },
    )
    found = panel_imports(tmp_path)
    assert found["server.editor.player"] == {"server.editor.panels.a"}
    assert found["server.editor.panels.a"] == {"server.editor.tab"}  # TYPE_CHECKING counts
    assert found["server.editor.panels.b"] == set()


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def test_a_cycle_through_a_function_and_a_package_is_found(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/a.py": "from .sub.b import B\n",
            "pkg/sub/__init__.py": "from .c import C\n",
            "pkg/sub/b.py": "B = 1\n",
            "pkg/sub/c.py": "def f():\n    from .. import a\n",
            "pkg/d.py": "import typing\nif typing.TYPE_CHECKING:\n    from . import a\n",
        },
    )
    graph = import_graph(tmp_path, "pkg")
    assert graph["pkg.a"] == {"pkg.sub", "pkg.sub.b"}  # importing sub.b runs sub/__init__
    assert graph["pkg.d"] == set()  # TYPE_CHECKING imports never run
    assert graph["pkg.sub.b"] == set()  # its own package is not an edge
    assert cycles(graph) == [["pkg.a", "pkg.sub", "pkg.sub.c", "pkg.a"]]


def test_no_cycle_is_reported_in_a_layered_package(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/base.py": "import json\n",
            "pkg/top.py": "import pkg.base\nfrom pkg import base\n",
        },
    )
    graph = import_graph(tmp_path, "pkg")
    assert graph["pkg.top"] == {"pkg.base"}
    assert cycles(graph) == []


def _fresh(code: str) -> object:
    """What ``code`` (which prints one JSON document) prints, run in a new interpreter."""
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return json.loads(done.stdout)


HEAVY = ("mujoco", "pinocchio", "scipy", "designer.robot.platform", "designer.validate.report")


def test_importing_designer_loads_none_of_its_modules() -> None:
    loaded = _fresh(
        "import json, sys, designer; print(json.dumps(sorted(m for m in sys.modules"
        " if m.startswith('designer.') or m in ('mujoco', 'pinocchio', 'scipy'))))"
    )
    assert loaded == []


def test_the_public_api_resolves_each_name_from_its_module() -> None:
    import importlib

    import designer

    assert designer.__all__ == sorted(designer._MODULE_OF)
    for name, module in designer._MODULE_OF.items():
        value = getattr(designer, name)
        assert value is getattr(importlib.import_module(f"designer.{module}"), name)
    assert set(designer.__all__) <= set(dir(designer))
    with pytest.raises(AttributeError, match="no attribute 'load_kicks'"):
        designer.load_kicks  # noqa: B018


def test_help_loads_no_simulator_kinematics_or_validation() -> None:
    loaded = _fresh(
        "import contextlib, io, json, sys\n"
        "from designer.cli import main\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules] + ["
        "'COMMAND' in out.getvalue()]))"
    )
    assert loaded == [True]


NAMED_AFTER_WHAT_THEY_SERVE = ("designer/commands", "server/editor/panels")
"""Folders whose modules are named after a subcommand or an editor panel, so they may share a
name with the library module that does the work (``commands/export.py`` and ``tools/export.py``)."""


def module_names(roots: list[Path], exempt: tuple[Path, ...] = ()) -> dict[str, list[str]]:
    """Each module's or package's last dotted name under ``roots`` → its files (a package as its
    ``__init__.py``), leaving out the roots' own ``__init__.py`` and the modules directly in a
    folder of ``exempt`` (that folder itself still counts)."""
    names: dict[str, list[str]] = {}
    for root in roots:
        for path in sorted(root.rglob("*.py")):
            if path == root / "__init__.py":
                continue
            if path.name != "__init__.py" and path.parent in exempt:
                continue
            name = path.parent.name if path.name == "__init__.py" else path.stem
            names.setdefault(name, []).append(path.relative_to(root.parent).as_posix())
    return names


def shared_names(roots: list[Path], exempt: tuple[Path, ...] = ()) -> dict[str, list[str]]:
    """The names of :func:`module_names` that more than one module or package holds."""
    return {n: files for n, files in module_names(roots, exempt).items() if len(files) > 1}


def test_no_two_modules_share_a_name() -> None:
    exempt = tuple(ROOT / folder for folder in NAMED_AFTER_WHAT_THEY_SERVE)
    found = shared_names([ROOT / "designer", ROOT / "server"], exempt)
    assert found == {}, "modules of the same name:\n" + "\n".join(
        f"{name}: {', '.join(files)}" for name, files in sorted(found.items())
    )


def test_a_shared_name_and_a_module_named_as_a_package_are_found(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/motion/__init__.py": "",
            "pkg/walk/__init__.py": "",
            "pkg/walk/zmp.py": "",
            "pkg/walk/motion.py": "",
            "pkg/sim/__init__.py": "",
            "pkg/sim/zmp.py": "",
            "pkg/commands/__init__.py": "",
            "pkg/commands/walk.py": "",
        },
    )
    found = shared_names([tmp_path / "pkg"], (tmp_path / "pkg" / "commands",))
    assert found == {
        "motion": ["pkg/motion/__init__.py", "pkg/walk/motion.py"],
        "zmp": ["pkg/sim/zmp.py", "pkg/walk/zmp.py"],
    }
    assert "walk" in shared_names([tmp_path / "pkg"])


MAX_FUNCTION_LINES = 60
"""The most lines a function of ``designer/`` or ``server/`` may span, from its ``def`` to its
last line (docstring included, decorators not)."""


LONG_FUNCTIONS: dict[str, str] = {}
"""The functions still over :data:`MAX_FUNCTION_LINES`, each with why: the list can only
shrink (a function split below the limit must leave it)."""


def function_lengths(root: Path, top: str) -> dict[str, int]:
    """Each function and method under ``root/top`` as ``"path::Class.name"`` → its lines."""
    found: dict[str, int] = {}

    def visit(node: ast.AST, path: str, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                name = prefix + child.name
                assert child.end_lineno is not None
                found[f"{path}::{name}"] = child.end_lineno - child.lineno + 1
                visit(child, path, name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, path, prefix + child.name + ".")
            else:
                visit(child, path, prefix)

    for file in sorted((root / top).rglob("*.py")):
        path = file.relative_to(root).as_posix()
        visit(ast.parse(file.read_text(encoding="utf-8")), path, "")
    return found


def long_functions(root: Path, tops: tuple[str, ...], limit: int) -> dict[str, int]:
    """The functions of :func:`function_lengths` over ``limit`` lines."""
    return {name: n for top in tops for name, n in function_lengths(root, top).items() if n > limit}


def test_functions_fit_in_sixty_lines() -> None:
    found = long_functions(ROOT, ("designer", "server"), MAX_FUNCTION_LINES)
    new = sorted(set(found) - set(LONG_FUNCTIONS))
    assert new == [], f"functions over {MAX_FUNCTION_LINES} lines: " + ", ".join(
        f"{name} ({found[name]})" for name in new
    )
    shrunk = sorted(set(LONG_FUNCTIONS) - set(found))
    assert shrunk == [], "within the limit now, take them off LONG_FUNCTIONS: " + ", ".join(shrunk)


def test_a_long_method_is_found_by_its_class(tmp_path: Path) -> None:
    body = "\n".join(f"        x = {i}" for i in range(60))
    code = f"class A:\n    def long(self):\n{body}\n\n    def short(self):\n        pass\n"
    _write(tmp_path, {"pkg/a.py": code})
    assert long_functions(tmp_path, ("pkg",), 60) == {"pkg/a.py::A.long": 61}


OPTIONAL_IMPORTS = frozenset(
    {"matplotlib", "ray", "imageio", "playwright", "PIL", "httpx", "mujoco", "fcntl", "lupa"}
)
"""Top-level names a function may import where it needs them: the optional extras (plot,
cluster, video, test, import), MuJoCo's GL back ends (``mujoco.osmesa``: loading it needs the
library) and POSIX-only ``fcntl``."""

LAZY_FOLDERS = ("designer/commands",)
"""The CLI's subcommands import their library where they run, so that ``--help`` loads none."""


def local_imports(roots: list[Path], exempt: tuple[Path, ...] = ()) -> list[str]:
    """``file:line module`` of every import inside a function under ``roots`` (but not under
    ``exempt``) of a module outside :data:`OPTIONAL_IMPORTS`."""
    found = []
    for root in roots:
        for path in sorted(root.rglob("*.py")):
            if any(path.is_relative_to(e) for e in exempt):
                continue
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for fn in ast.walk(tree):
                if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                for node in _imports(fn):
                    if isinstance(node, ast.ImportFrom):
                        name = "." * node.level + (node.module or "")
                    else:
                        name = node.names[0].name
                    if name.split(".")[0] not in OPTIONAL_IMPORTS:
                        found.append(f"{path.relative_to(root.parent)}:{node.lineno} {name}")
    return sorted(set(found))


def test_functions_import_only_optional_extras() -> None:
    exempt = tuple(ROOT / folder for folder in LAZY_FOLDERS)
    found = local_imports([ROOT / "designer", ROOT / "server"], exempt)
    assert found == [], "function-local imports (move them to the module's top):\n" + "\n".join(
        found
    )


def test_a_function_local_import_is_found(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/a.py": "def f():\n    from .b import g\n    import matplotlib\n    return g\n",
            "pkg/b.py": "import os\n\ndef g():\n    if TYPE_CHECKING:\n        import sys\n",
            "pkg/commands/c.py": "def run():\n    from ..a import f\n",
        },
    )
    found = local_imports([tmp_path / "pkg"], (tmp_path / "pkg" / "commands",))
    assert found == ["pkg/a.py:2 .b"]
