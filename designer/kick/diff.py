"""What changed between two versions of a kick, field by field: the editor's history preview
("Restore would change …") reads it. Pure functions on the kicks' JSON documents (the fields
of the file): positions in metres, angles in degrees, durations in seconds, as the file holds
them."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

from .io import Kick

MISSING = "(none)"
"""Shown for a field or element one of the two versions does not have."""


@dataclass(frozen=True)
class Change:
    """One changed field: ``where`` (``element 3 (kick) · right_foot.x``, ``description``,
    ``walk.steps[1].x``, ``element 4 (retract) · via[0].pose.z``), its value ``old`` and
    ``new`` as text (:data:`MISSING` when absent)."""

    where: str
    old: str
    new: str

    def line(self) -> str:
        return f"{self.where}: {self.old} → {self.new}"


def _text(value: Any, limit: int = 40) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}" if math.isfinite(value) else str(value)
    if isinstance(value, int):
        return str(value)
    text = value if isinstance(value, str) else json.dumps(value, ensure_ascii=False)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _walk(old: Any, new: Any, path: str, out: list[tuple[str, Any, Any]]) -> None:
    """Append (path, old, new) for every leaf that differs (``...`` for a missing side)."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in list(old) + [k for k in new if k not in old]:
            sub = f"{path}.{key}" if path else str(key)
            _walk(old.get(key, ...), new.get(key, ...), sub, out)
    elif isinstance(old, list) and isinstance(new, list):
        for i in range(max(len(old), len(new))):
            _walk(
                old[i] if i < len(old) else ...,
                new[i] if i < len(new) else ...,
                f"{path}[{i}]",
                out,
            )
    elif old != new or type(old) is not type(new):
        if isinstance(old, int | float) and isinstance(new, int | float) and old == new:
            return  # 1 and 1.0: the same number
        out.append((path, old, new))


def kick_changes(old: Kick, new: Kick) -> list[Change]:
    """The fields that differ from ``old`` to ``new``, in file order; elements by position
    (``element i (label)``, a whole element added or removed as one change). Equal elements
    are skipped unread (an edit changes one element: a diff costs little per refresh)."""
    changes: list[Change] = []
    olds, news = old.elements, new.elements
    for i in range(max(len(olds), len(news))):
        e_old = olds[i].model_dump(mode="json") if i < len(olds) else None
        if i < len(olds) and i < len(news) and olds[i] == news[i]:
            continue
        e_new = news[i].model_dump(mode="json") if i < len(news) else None
        label = (e_new or e_old or {}).get("label") or ""
        where = f"element {i}" + (f" ({label})" if label else "")
        if e_old is None or e_new is None:
            changes.append(Change(where, _element(e_old), _element(e_new)))
            continue
        found: list[tuple[str, Any, Any]] = []
        _walk(e_old, e_new, "", found)
        changes += [Change(f"{where} · {p}", _show(o), _show(n)) for p, o, n in found]
    found = []
    rest = {"elements"}
    _walk(
        old.model_dump(mode="json", exclude=rest),
        new.model_dump(mode="json", exclude=rest),
        "",
        found,
    )
    changes += [Change(p, _show(o), _show(n)) for p, o, n in found]
    return changes


def _element(e: dict[str, Any] | None) -> str:
    """An element added or removed, as one value: its support and duration."""
    return (
        MISSING if e is None else f"an element ({e.get('support')}, {_text(e.get('duration'))} s)"
    )


def _show(value: Any) -> str:
    if isinstance(value, dict) and {"t", "body", "pose"} <= value.keys():  # a via pose
        return f"a via pose ({value['body']} at t={_text(value['t'])})"
    return MISSING if value is ... else _text(value)
