"""The kick store: the ``kicks/`` folder, one ``<robot>/<name>.json`` file per kick.

Every stored version has a revision, the first 16 hex digits of the SHA-256 of its bytes (the
HTTP ``ETag``). Replacing or deleting a kick needs the revision it was read at (``If-Match``): a
stale one is refused with :class:`ConflictError` and nothing is written. Saves are atomic
(:func:`designer.kickfile.atomic_write`); each replaced or deleted version is kept under
``kicks/.history/<robot>/<name>/`` (newest :data:`HISTORY_KEEP` per kick). The last simulated
figures of a kick are kept under ``kicks/.results/<robot>/<name>.json`` with the revision they
belong to.

Robot ids and kick names must match :data:`designer.kickfile.NAME_PATTERN` (lower-case ASCII
letters, digits, ``_`` and ``-``): no ``..``, slash, absolute path or odd Unicode reaches the
file system.
"""

from __future__ import annotations

import calendar
import contextlib
import fcntl
import hashlib
import json
import re
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from designer.errors import KickFileError, Problem
from designer.kickfile import NAME_PATTERN, Kick, atomic_write, dump_kick, parse_kick

HISTORY_KEEP = 20
HISTORY_DIR = ".history"
RESULTS_DIR = ".results"
_NAME_RE = re.compile(NAME_PATTERN.removeprefix("^").removesuffix("$"))
_HISTORY_RE = re.compile(r"[0-9]{8}T[0-9]{6}\.[0-9]{6}Z-[0-9a-f]{16}")


class StoreError(Exception):
    """Base class of the store's refusals; ``status`` is the HTTP status it maps to."""

    status = 400

    def __init__(self, message: str, problems: list[Problem] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.problems = problems or []


class BadNameError(StoreError):
    """A robot id or kick name that breaks the name pattern."""

    status = 422


class NotFoundError(StoreError):
    status = 404


class ConflictError(StoreError):
    """The stored revision is not the one the writer read: nothing was written."""

    status = 409

    def __init__(self, message: str, current: str | None) -> None:
        super().__init__(message)
        self.current = current


class PreconditionRequiredError(StoreError):
    """Replacing or deleting without saying which revision is replaced."""

    status = 428


class InvalidKickError(StoreError):
    status = 422


def _stamp(now: float) -> str:
    """UTC time stamp with microseconds, sortable as text: ``20260101T120000.000001Z``."""
    micros = round(now * 1e6)
    return time.strftime("%Y%m%dT%H%M%S", time.gmtime(micros // 1_000_000)) + (
        f".{micros % 1_000_000:06d}Z"
    )


def revision_of(data: bytes) -> str:
    """The revision (ETag) of stored bytes: 16 hex digits of their SHA-256."""
    return hashlib.sha256(data).hexdigest()[:16]


def check_name(value: str, what: str) -> str:
    """``value`` if it matches the name pattern, else :class:`BadNameError` naming ``what``."""
    if not isinstance(value, str) or _NAME_RE.fullmatch(value) is None:
        raise BadNameError(
            f"{what} {value!r} is not allowed: use 1-64 lower-case ASCII letters, digits, "
            f"'_' or '-', starting with a letter or digit",
            [Problem(what, f"{value!r} does not match {NAME_PATTERN}")],
        )
    return value


def normalize_etag(value: str | None) -> str | None:
    """An ``If-Match``/``ETag`` header value without quotes or weak prefix (``*`` kept)."""
    if value is None:
        return None
    value = value.strip()
    if value.startswith("W/"):
        value = value[2:]
    return value.strip('"') or None


@dataclass(frozen=True)
class StoredKick:
    """One kick as stored: the parsed kick, its exact bytes and revision."""

    robot: str
    name: str
    kick: Kick
    data: bytes
    revision: str
    modified: float  # POSIX time of the file, s


@dataclass(frozen=True)
class HistoryEntry:
    """One replaced version: ``id`` names it, ``saved`` is when it was replaced (POSIX s)."""

    id: str
    revision: str
    saved: float
    size: int

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "revision": self.revision, "saved": self.saved, "size": self.size}


class KickStore:
    """The kick library rooted at ``root``; safe to share between threads and processes.

    A process-wide lock plus an ``fcntl`` lock file (``.history/.lock``) make every
    check-then-write atomic, so two writers holding the same revision cannot both win.
    """

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root).resolve()
        self._lock = threading.RLock()

    # ------------------------------------------------------------------ paths

    def _inside(self, path: Path) -> Path:
        resolved = path.resolve()
        if not resolved.is_relative_to(self.root):
            raise BadNameError(f"{path} is outside the store")
        return resolved

    def path(self, robot: str, name: str) -> Path:
        check_name(robot, "robot")
        check_name(name, "name")
        return self._inside(self.root / robot / f"{name}.json")

    def _history_dir(self, robot: str, name: str) -> Path:
        return self._inside(self.root / HISTORY_DIR / robot / name)

    def _results_path(self, robot: str, name: str) -> Path:
        return self._inside(self.root / RESULTS_DIR / robot / f"{name}.json")

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        with self._lock:
            lock_dir = self.root / HISTORY_DIR
            lock_dir.mkdir(parents=True, exist_ok=True)
            with open(lock_dir / ".lock", "a+b") as f:
                fcntl.flock(f.fileno(), fcntl.LOCK_EX)
                try:
                    yield
                finally:
                    fcntl.flock(f.fileno(), fcntl.LOCK_UN)

    # ------------------------------------------------------------------ reading

    def robots(self) -> list[str]:
        """Robot folders that hold kicks (names matching the pattern), sorted."""
        if not self.root.is_dir():
            return []
        return sorted(
            p.name for p in self.root.iterdir() if p.is_dir() and _NAME_RE.fullmatch(p.name)
        )

    def names(self, robot: str) -> list[str]:
        """Kick names stored for ``robot``, sorted."""
        check_name(robot, "robot")
        folder = self._inside(self.root / robot)
        if not folder.is_dir():
            return []
        return sorted(
            p.stem
            for p in folder.glob("*.json")
            if p.is_file() and _NAME_RE.fullmatch(p.stem) is not None
        )

    def read(self, robot: str, name: str) -> tuple[bytes, str] | None:
        """The stored bytes and revision, or None if there is no such kick."""
        try:
            data = self.path(robot, name).read_bytes()
        except FileNotFoundError:
            return None
        return data, revision_of(data)

    def get(self, robot: str, name: str) -> StoredKick:
        """The stored kick; :class:`NotFoundError`, or :class:`InvalidKickError` if the file on
        disk is not a valid kick file (edited by hand, say)."""
        path = self.path(robot, name)
        try:
            data = path.read_bytes()
            modified = path.stat().st_mtime
        except FileNotFoundError:
            raise NotFoundError(f"no kick {robot}/{name} in the store") from None
        try:
            kick = parse_kick(data, f"{robot}/{name}.json")
        except KickFileError as exc:
            raise InvalidKickError(
                f"{robot}/{name}.json is not a valid kick file", exc.problems
            ) from None
        return StoredKick(robot, name, kick, data, revision_of(data), modified)

    # ------------------------------------------------------------------ writing

    def put(self, kick: Kick, if_match: str | None) -> tuple[str, bool]:
        """Store ``kick`` as ``<kick.robot>/<kick.name>.json``; return (revision, created).

        ``if_match`` is the revision being replaced (``*``: whatever is there). Creating a new
        kick needs none; replacing needs one, and it must be current (else
        :class:`ConflictError`, nothing written).
        """
        data = dump_kick(kick).encode("utf-8")
        path = self.path(kick.robot, kick.name)
        expected = normalize_etag(if_match)
        with self._locked():
            current = self.read(kick.robot, kick.name)
            if current is None:
                if expected not in (None, "*"):
                    raise ConflictError(
                        f"{kick.robot}/{kick.name} was deleted since revision {expected} was "
                        f"read: nothing was written",
                        None,
                    )
            else:
                old, rev = current
                if expected is None:
                    raise PreconditionRequiredError(
                        f"{kick.robot}/{kick.name} exists (revision {rev}): replacing it needs "
                        f"If-Match with the revision you read"
                    )
                if expected not in ("*", rev):
                    raise ConflictError(
                        f"{kick.robot}/{kick.name} changed since revision {expected} was read "
                        f"(now {rev}): nothing was written",
                        rev,
                    )
                if old == data:
                    return rev, False
                self._keep(kick.robot, kick.name, old)
            atomic_write(path, data)
        return revision_of(data), current is None

    def delete(self, robot: str, name: str, if_match: str | None) -> None:
        """Delete a kick, keeping its last version in the history; revision-checked."""
        path = self.path(robot, name)
        expected = normalize_etag(if_match)
        with self._locked():
            current = self.read(robot, name)
            if current is None:
                raise NotFoundError(f"no kick {robot}/{name} in the store")
            old, rev = current
            if expected is None:
                raise PreconditionRequiredError(
                    f"deleting {robot}/{name} needs If-Match with its revision ({rev})"
                )
            if expected not in ("*", rev):
                raise ConflictError(
                    f"{robot}/{name} changed since revision {expected} was read (now {rev}): "
                    f"nothing was deleted",
                    rev,
                )
            self._keep(robot, name, old)
            path.unlink()
            self._results_path(robot, name).unlink(missing_ok=True)

    # ------------------------------------------------------------------ history

    def _keep(self, robot: str, name: str, data: bytes) -> None:
        folder = self._history_dir(robot, name)
        folder.mkdir(parents=True, exist_ok=True)
        now = time.time()
        entry = folder / f"{_stamp(now)}-{revision_of(data)}.json"
        while entry.exists():  # two saves within a microsecond
            now += 1e-6
            entry = folder / f"{_stamp(now)}-{revision_of(data)}.json"
        atomic_write(entry, data)
        for old in self._entries(folder)[HISTORY_KEEP:]:
            old.unlink(missing_ok=True)

    @staticmethod
    def _entries(folder: Path) -> list[Path]:
        if not folder.is_dir():
            return []
        files = [p for p in folder.glob("*.json") if _HISTORY_RE.fullmatch(p.stem)]
        return sorted(files, key=lambda p: p.stem, reverse=True)

    def history(self, robot: str, name: str) -> list[HistoryEntry]:
        """Replaced versions of a kick, newest first."""
        check_name(robot, "robot")
        check_name(name, "name")
        out = []
        for p in self._entries(self._history_dir(robot, name)):
            stamp, rev = p.stem.rsplit("-", 1)
            saved = calendar.timegm(time.strptime(stamp[:15], "%Y%m%dT%H%M%S"))
            saved += float("0" + stamp[15:-1])
            out.append(HistoryEntry(p.stem, rev, saved, p.stat().st_size))
        return out

    def read_history(self, robot: str, name: str, entry: str) -> bytes:
        """The bytes of history entry ``entry`` (an id from :meth:`history`)."""
        check_name(robot, "robot")
        check_name(name, "name")
        if not isinstance(entry, str) or _HISTORY_RE.fullmatch(entry) is None:
            raise BadNameError(f"history entry {entry!r} is not an entry id")
        path = self._inside(self._history_dir(robot, name) / f"{entry}.json")
        try:
            return path.read_bytes()
        except FileNotFoundError:
            raise NotFoundError(f"no history entry {entry} for {robot}/{name}") from None

    # ------------------------------------------------------------------ results

    def save_result(self, robot: str, name: str, revision: str, result: dict[str, Any]) -> None:
        """Remember the simulated figures of revision ``revision`` of a kick."""
        doc = {"revision": revision, "saved": time.time(), "result": result}
        atomic_write(
            self._results_path(check_name(robot, "robot"), check_name(name, "name")),
            (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode(),
        )

    def save_result_if_unchanged(self, kick: Kick, result: dict[str, Any]) -> bool:
        """Remember ``result`` as the figures of the stored ``<robot>/<name>`` when the stored
        bytes are exactly ``kick``'s (so figures never attach to another version); True if
        saved."""
        stored = self.read(kick.robot, kick.name)
        if stored is None or stored[0] != dump_kick(kick).encode("utf-8"):
            return False
        self.save_result(kick.robot, kick.name, stored[1], result)
        return True

    def last_result(self, robot: str, name: str) -> dict[str, Any] | None:
        """``{"revision", "saved", "result"}`` of the last simulation, or None."""
        try:
            doc = json.loads(self._results_path(robot, name).read_text())
        except (FileNotFoundError, ValueError):
            return None
        return doc if isinstance(doc, dict) else None
