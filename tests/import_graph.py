"""The static import graph of a package's modules (every ``import`` in a module's source,
function-local and ``TYPE_CHECKING`` ones included), for tests of what may import what."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def module_files(package: str) -> dict[str, Path]:
    """Every module of ``package`` (a top-level folder of the repository), by dotted name."""
    files = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        files[".".join(parts)] = path
    return files


def imported_names(name: str, path: Path) -> set[str]:
    """The dotted names module ``name`` (source ``path``) imports, relative imports resolved;
    ``from a import b`` gives ``a`` and ``a.b``."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, *([node.module] if node.module else [])])
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{a.name}" for a in node.names)
    return names


def reachable(package: str, start: str) -> dict[str, set[str]]:
    """The modules of ``package`` that importing the modules under ``start`` loads (their
    parent packages' ``__init__`` included), each with the names it imports."""
    files = module_files(package)
    todo = [m for m in files if m == start or m.startswith(start + ".")]
    seen: dict[str, set[str]] = {}
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen[name] = imported_names(name, files[name])
        for imported in seen[name] | {name}:
            parts = imported.split(".")
            todo.extend(p for k in range(1, len(parts) + 1) if (p := ".".join(parts[:k])) in files)
    return seen
