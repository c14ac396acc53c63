"""The File tab's History, as a designer reads it: each stored earlier version by its time (UTC),
the author's action that made it (as the store recorded it at save time) and its revision, and
what Restore would change (field by field, the editor's kick → that version) before restoring."""

from __future__ import annotations

import time

from designer.kick.diff import Change, kick_changes
from designer.kick.io import Kick

from ..store import HistoryEntry
from .markdown import Markdown, join, md

NOT_RECORDED = "action not recorded"
"""Shown for versions saved before the store recorded actions."""
FIRST = " · first kept (never pruned)"
"""Ends the label of the oldest kept version (:attr:`HistoryEntry.first`)."""


def utc(t: float) -> str:
    """``2026-12-14 20:32:35 UTC`` from POSIX seconds."""
    return time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(t))


def history_label(entry: HistoryEntry) -> str:
    """``2026-12-14 20:32:35 UTC · save after retarget from nao · 7ebf12ab``: when the version
    was saved and by which action; without a recorded action, when it was replaced. The oldest
    kept version, which the store never prunes, ends in :data:`FIRST`."""
    mark = FIRST if entry.first else ""
    if entry.action is not None and entry.created is not None:
        return f"{utc(entry.created)} · {entry.action} · {entry.revision[:8]}{mark}"
    return f"{utc(entry.saved)} (replaced) · {NOT_RECORDED} · {entry.revision[:8]}{mark}"


def history_labels(entries: list[HistoryEntry]) -> dict[str, str]:
    """Entry id by label, newest first; labels made unique (``#2``) where two would match."""
    out: dict[str, str] = {}
    for e in entries:
        label = history_label(e)
        n = 2
        while label in out:
            label = f"{history_label(e)} #{n}"
            n += 1
        out[label] = e.id
    return out


MAX_CHANGES_SHOWN = 20


def changes_markdown(changes: list[Change], limit: int = MAX_CHANGES_SHOWN) -> Markdown:
    """A markdown list of at most ``limit`` changes (and how many more), or "no change"; the
    fields' values shown as they are (escaped)."""
    if not changes:
        return Markdown("- no change: the same kick")
    lines = [md("- {}", c.line()) for c in changes[:limit]]
    if len(changes) > limit:
        lines.append(md("- … and {} more", len(changes) - limit))
    return join("\n", lines)


def restore_preview(current: Kick, version: Kick, label: str) -> Markdown:
    """What Restore would change in the editor (``current`` → ``version``), as markdown."""
    changes = kick_changes(current, version)
    return md(
        "**Restore {}** would change (editor now → that version), {} field{}:\n\n{}",
        label,
        len(changes),
        "" if len(changes) == 1 else "s",
        changes_markdown(changes),
    )
