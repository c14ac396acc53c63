"""The versions a kick had: each replaced or deleted version of ``<robot>/<name>.json`` kept
under ``.history/<robot>/<name>/`` as ``<UTC stamp>-<revision>.json`` — the oldest for good,
plus the newest :data:`HISTORY_KEEP` (:func:`history_to_prune`) — and how each was made
(:data:`ACTIONS_FILE`)."""

from __future__ import annotations

import calendar
import contextlib
import json
import os
import re
import stat
import time
from dataclasses import dataclass
from typing import Any

from designer.files import FileAccessError, atomic_write_at, read_regular
from designer.kick.io import MAX_FILE_BYTES

from .failures import BadNameError, InvalidKickError, NotFoundError, StoreError
from .folder import HISTORY_DIR, StoreFolder, check_name, revision_of

HISTORY_KEEP = 20
"""Replaced versions kept per kick besides the first one (newest first)."""
ACTIONS_FILE = "actions.json"
"""In each kick's history folder: how each stored revision was made, ``{revision: {"action",
"saved"}}`` (the author's action as the saver named it, and when, POSIX s), for the revisions
still stored. History entries saved before it was written list without an action."""
MAX_ACTION_CHARS = 120
_HISTORY_RE = re.compile(r"[0-9]{8}T[0-9]{6}\.[0-9]{6}Z-[0-9a-f]{16}")


def _stamp(now: float) -> str:
    """UTC time stamp with microseconds, sortable as text: ``20260101T120000.000001Z``."""
    micros = round(now * 1e6)
    return time.strftime("%Y%m%dT%H%M%S", time.gmtime(micros // 1_000_000)) + (
        f".{micros % 1_000_000:06d}Z"
    )


@dataclass(frozen=True)
class HistoryEntry:
    """One replaced version: ``id`` names it, ``saved`` is when it was replaced (POSIX s);
    ``action`` how that version was made (``save``, ``save as after retarget from darwin_op``,
    ...) and ``created`` when (POSIX s), None where the store did not record it (versions saved
    before it did)."""

    id: str
    revision: str
    saved: float
    size: int
    action: str | None = None
    created: float | None = None
    first: bool = False
    """The oldest version kept, which the store never prunes (:func:`history_to_prune`)."""

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "revision": self.revision,
            "saved": self.saved,
            "size": self.size,
            "action": self.action,
            "created": self.created,
            "first": self.first,
        }


class KickHistory:
    """The kept versions of every kick in ``folder``; writes happen under the folder's lock,
    taken by the caller (:meth:`server.store.library.KickStore.put` and ``delete``)."""

    def __init__(self, folder: StoreFolder) -> None:
        self.folder = folder

    def keep(self, robot: str, name: str, data: bytes) -> None:
        with self.folder.open((HISTORY_DIR, robot, name), create=True) as fd:
            assert fd is not None
            now = time.time()
            entry = f"{_stamp(now)}-{revision_of(data)}.json"
            while _exists(fd, entry):  # two saves within a microsecond
                now += 1e-6
                entry = f"{_stamp(now)}-{revision_of(data)}.json"
            atomic_write_at(fd, entry, data, f"{HISTORY_DIR}/{robot}/{name}/{entry}")
            for old in history_to_prune(_entries(fd)):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(f"{old}.json", dir_fd=fd)

    def _actions(self, fd: int) -> dict[str, dict[str, Any]]:
        """The action log of the history folder ``fd`` (empty when absent or unreadable)."""
        try:
            data = read_regular(
                ACTIONS_FILE, limit=MAX_FILE_BYTES, dir_fd=fd, follow_symlinks=False
            ).data
            doc = json.loads(data)
        except (FileAccessError, OSError, ValueError):
            return {}
        if not isinstance(doc, dict):
            return {}
        return {
            k: v
            for k, v in doc.items()
            if isinstance(v, dict)
            and isinstance(v.get("action"), str)
            and isinstance(v.get("saved"), int | float)
        }

    def record_action(self, robot: str, name: str, revision: str, action: str) -> None:
        """Remember how ``revision`` was made (under the store lock), keeping the log to the
        revisions still stored. A failure to write it loses the note, never the save."""
        text = " ".join(str(action).split())[:MAX_ACTION_CHARS] or "save"
        with (
            contextlib.suppress(StoreError, FileAccessError, OSError),
            self.folder.open((HISTORY_DIR, robot, name), create=True) as fd,
        ):
            assert fd is not None
            log = self._actions(fd)
            log[revision] = {"action": text, "saved": time.time()}
            keep = {stem.rsplit("-", 1)[1] for stem in _entries(fd)} | {revision}
            log = {k: v for k, v in log.items() if k in keep}
            data = (json.dumps(log, indent=1, sort_keys=True) + "\n").encode()
            atomic_write_at(fd, ACTIONS_FILE, data, f"{HISTORY_DIR}/{robot}/{name}/{ACTIONS_FILE}")

    def entries(self, robot: str, name: str) -> list[HistoryEntry]:
        """Replaced versions of a kick, newest first (regular files only); the last one, the
        oldest kept, is marked ``first``."""
        check_name(robot, "robot")
        check_name(name, "name")
        out = []
        try:
            with self.folder.open((HISTORY_DIR, robot, name), create=False) as fd:
                if fd is None:
                    return []
                log = self._actions(fd)
                stems = _entries(fd)
                for stem in stems:
                    try:
                        st = os.stat(f"{stem}.json", dir_fd=fd, follow_symlinks=False)
                    except OSError:
                        continue
                    if not stat.S_ISREG(st.st_mode):
                        continue
                    stamp, rev = stem.rsplit("-", 1)
                    saved = float(calendar.timegm(time.strptime(stamp[:15], "%Y%m%dT%H%M%S")))
                    saved += float("0" + stamp[15:-1])
                    made = log.get(rev, {})
                    created = made.get("saved")
                    if created is not None and created > saved:  # the note of a later save
                        made, created = {}, None
                    out.append(
                        HistoryEntry(
                            stem,
                            rev,
                            saved,
                            st.st_size,
                            made.get("action"),
                            None if created is None else float(created),
                            first=stem == stems[-1],
                        )
                    )
        except (FileAccessError, OSError):
            return []
        return out

    def read(self, robot: str, name: str, entry: str) -> bytes:
        """The bytes of history entry ``entry`` (an id from :meth:`entries`)."""
        check_name(robot, "robot")
        check_name(name, "name")
        if not isinstance(entry, str) or _HISTORY_RE.fullmatch(entry) is None:
            raise BadNameError(f"history entry {entry!r:.80} is not an entry id")
        missing = NotFoundError(f"no history entry {entry} for {robot}/{name}")
        try:
            with self.folder.open((HISTORY_DIR, robot, name), create=False) as fd:
                if fd is None:
                    raise missing
                return read_regular(
                    f"{entry}.json",
                    limit=MAX_FILE_BYTES,
                    display=f"{HISTORY_DIR}/{robot}/{name}/{entry}.json",
                    dir_fd=fd,
                    follow_symlinks=False,
                ).data
        except FileAccessError as exc:
            if exc.missing:
                raise missing from None
            raise InvalidKickError(f"{exc}: not a readable history entry") from None


def _exists(dir_fd: int, name: str) -> bool:
    try:
        os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
    except FileNotFoundError:
        return False
    return True


def history_to_prune(entries: list[str]) -> list[str]:
    """Of a kick's history entry ids (newest first), those to delete: all but the newest
    :data:`HISTORY_KEEP` and the oldest.

    The oldest is kept for good because it is the kick's original (the version its first
    replacement replaced): a count of newest versions alone lets any burst of saves (a script
    saving in a loop) push it out, and a time window (keep a day's) would either grow without
    bound under such a burst or still lose the original once the window passes. This keeps at
    most ``HISTORY_KEEP + 1`` files per kick whatever the rate of saves, and the original always.
    """
    return entries[HISTORY_KEEP:-1]


def _entries(dir_fd: int) -> list[str]:
    """History entry ids in the folder ``dir_fd``, newest first."""
    stems = [
        n.removesuffix(".json")
        for n in os.listdir(dir_fd)
        if n.endswith(".json") and _HISTORY_RE.fullmatch(n.removesuffix(".json"))
    ]
    return sorted(stems, reverse=True)
