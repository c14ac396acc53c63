"""The kick store: the ``kicks/`` folder, one ``<robot>/<name>.json`` file per kick.

Every stored version has a revision, the first 16 hex digits of the SHA-256 of its bytes (the
HTTP ``ETag``). Replacing or deleting a kick needs the revision it was read at (``If-Match``): a
stale one is refused with :class:`ConflictError` and nothing is written. Saves are atomic
(:func:`designer.kick.io.atomic_write`); each replaced or deleted version is kept under
``kicks/.history/<robot>/<name>/``: the oldest (the kick's first stored version) for good, plus
the newest :data:`HISTORY_KEEP` (:func:`history_to_prune`). The last simulated
figures of a kick are kept under ``kicks/.results/<robot>/<name>.json`` with the revision they
belong to.

Robot ids and kick names must match :data:`designer.kick.model.NAME_PATTERN` (lower-case ASCII
letters, digits, ``_`` and ``-``): no ``..``, slash, absolute path or odd Unicode reaches the
file system.

The store holds regular files and folders only, and never follows a symbolic link inside its
root: every folder below the root is opened component by component with ``O_NOFOLLOW``
(:func:`designer.files.open_subfolder`), files are read with :func:`designer.files.read_regular`
(regular files only, size checked before reading) and written with
:func:`designer.files.atomic_write_at` (a link at the target is refused). A link, FIFO, folder
named ``x.json`` or oversized file in the store is listed as an invalid kick
(:class:`InvalidKickError`), and a write onto one is refused (:class:`UnsafeFileError`). Messages
name files relative to the store's root (``darwin_op/front_right.json``), never by their
absolute path.
"""

from __future__ import annotations

import calendar
import contextlib
import errno
import fcntl
import hashlib
import json
import logging
import os
import re
import stat
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from designer.errors import KickDesignerError, KickFileError, Problem
from designer.files import (
    FileAccessError,
    FileContents,
    FileTooLargeError,
    atomic_write_at,
    kind_problem,
    open_folder,
    open_subfolder,
    read_regular,
)
from designer.kick.io import MAX_FILE_BYTES, Kick, dump_kick, parse_json, parse_kick
from designer.kick.model import NAME_PATTERN

HISTORY_KEEP = 20
"""Replaced versions kept per kick besides the first one (newest first)."""
HISTORY_DIR = ".history"
ACTIONS_FILE = "actions.json"
"""In each kick's history folder: how each stored revision was made, ``{revision: {"action",
"saved"}}`` (the author's action as the saver named it, and when, POSIX s), for the revisions
still stored. History entries saved before it was written list without an action."""
MAX_ACTION_CHARS = 120
RESULTS_DIR = ".results"
LOG = logging.getLogger("kick_designer.store")
_NAME_RE = re.compile(NAME_PATTERN.removeprefix("^").removesuffix("$"))
_HISTORY_RE = re.compile(r"[0-9]{8}T[0-9]{6}\.[0-9]{6}Z-[0-9a-f]{16}")


class StoreError(KickDesignerError):
    """Base class of the store's refusals; ``status`` is the HTTP status it maps to and
    ``title`` the one-line ``error`` of the API's body."""

    status = 400
    title = "refused"

    def __init__(self, message: str, problems: list[Problem] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.problems = problems or []


class BadNameError(StoreError):
    """A robot id or kick name that breaks the name pattern."""

    status = 422
    title = "bad name"


class NotFoundError(StoreError):
    status = 404
    title = "not found"


class ConflictError(StoreError):
    """The stored revision is not the one the writer read: nothing was written."""

    status = 409
    title = "conflict"

    def __init__(self, message: str, current: str | None) -> None:
        super().__init__(message)
        self.current = current


class PreconditionRequiredError(StoreError):
    """Replacing or deleting without saying which revision is replaced."""

    status = 428
    title = "If-Match required"


class InvalidKickError(StoreError):
    """A file in the store that is not a valid kick file (or not a readable regular file)."""

    status = 422
    title = "invalid stored kick"


class UnsafeFileError(StoreError):
    """A write refused because the target (or a folder on its way) is a symbolic link or not a
    regular file/folder: the store never writes through a link."""

    status = 409
    title = "unsafe file"


class StoreIOError(StoreError):
    """The file system refused a read or write (disk full, permissions): nothing was changed
    beyond what the message says."""

    status = 503
    title = "storage unavailable"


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


class KickStore:
    """The kick library rooted at ``root``; safe to share between threads and processes.

    A process-wide lock plus an ``fcntl`` lock file (``.history/.lock``, opened without
    following links) make every check-then-write atomic, so two writers holding the same
    revision cannot both win.
    """

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root).resolve()
        self._lock = threading.RLock()

    # ------------------------------------------------------------------ paths and folders

    def path(self, robot: str, name: str) -> Path:
        """Where ``<robot>/<name>.json`` lives (names checked; links are not resolved)."""
        check_name(robot, "robot")
        check_name(name, "name")
        return self.root / robot / f"{name}.json"

    @contextlib.contextmanager
    def _folder(self, parts: tuple[str, ...], *, create: bool) -> Iterator[int | None]:
        """A descriptor of ``root/parts...`` (no link followed below the root), or None when it
        is missing and not created; :class:`FileAccessError` if a component is a link or not a
        folder."""
        if create:
            try:
                self.root.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise StoreIOError(
                    f"the kick store folder cannot be created: {exc.strerror}"
                ) from None
        try:
            root_fd = open_folder(self.root, display="the kick store's folder")
        except FileAccessError as exc:
            if exc.missing:
                yield None
                return
            raise StoreIOError(str(exc)) from None
        try:
            try:
                fd = open_subfolder(root_fd, parts, create=create)
            except FileAccessError as exc:
                if exc.missing and not create:
                    yield None
                    return
                raise
            try:
                yield fd
            finally:
                os.close(fd)
        finally:
            os.close(root_fd)

    @contextlib.contextmanager
    def _writing(self, what: str) -> Iterator[None]:
        """Turn file-system refusals during a write into :class:`StoreError`."""
        try:
            yield
        except FileAccessError as exc:
            raise UnsafeFileError(
                f"{exc}: nothing was written ({what})", [Problem("", str(exc))]
            ) from None
        except OSError as exc:
            raise StoreIOError(
                f"{what} failed: {exc.strerror or type(exc).__name__}; the stored kick is unchanged"
            ) from None

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        with self._lock:
            with (
                self._writing("taking the store's lock"),
                self._folder((HISTORY_DIR,), create=True) as hist,
            ):
                assert hist is not None
                flags = os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC
                try:
                    fd = os.open(".lock", flags, 0o666, dir_fd=hist)
                except OSError as exc:
                    if exc.errno == errno.ELOOP:
                        raise FileAccessError(
                            f"{HISTORY_DIR}/.lock",
                            "is a symbolic link: the lock file must be a regular file",
                        ) from None
                    raise
            try:
                problem = kind_problem(os.fstat(fd).st_mode)
                if problem is not None:
                    raise UnsafeFileError(f"{HISTORY_DIR}/.lock {problem}: nothing was written")
                fcntl.flock(fd, fcntl.LOCK_EX)
                try:
                    yield
                finally:
                    fcntl.flock(fd, fcntl.LOCK_UN)
            finally:
                os.close(fd)

    # ------------------------------------------------------------------ reading

    def robots(self) -> list[str]:
        """Robot folders (real folders, not links, with names matching the pattern), sorted."""
        with (
            contextlib.suppress(StoreError, FileAccessError, OSError),
            self._folder((), create=False) as fd,
        ):
            if fd is None:
                return []
            out = []
            with os.scandir(fd) as entries:
                for e in entries:
                    if _NAME_RE.fullmatch(e.name) and e.is_dir(follow_symlinks=False):
                        out.append(e.name)
            return sorted(out)
        return []

    def names(self, robot: str) -> list[str]:
        """Kick names stored for ``robot``, sorted: every ``<name>.json`` entry with a valid name,
        whatever it is (a link, folder or FIFO named so is listed, and :meth:`get` says what is
        wrong with it). A robot folder that is missing, a link or a file holds no kicks."""
        check_name(robot, "robot")
        with (
            contextlib.suppress(StoreError, FileAccessError, OSError),
            self._folder((robot,), create=False) as fd,
        ):
            if fd is None:
                return []
            out = []
            for entry in os.listdir(fd):
                stem = entry.removesuffix(".json")
                if entry.endswith(".json") and _NAME_RE.fullmatch(stem):
                    out.append(stem)
            return sorted(out)
        return []

    def _read_file(self, robot: str, name: str) -> FileContents | None:
        """The stored file's bytes, None if missing; :class:`InvalidKickError` if it is not a
        readable regular file within the size limit."""
        shown = f"{robot}/{name}.json"
        try:
            with self._folder((robot,), create=False) as fd:
                if fd is None:
                    return None
                return read_regular(
                    f"{name}.json",
                    limit=MAX_FILE_BYTES,
                    display=shown,
                    dir_fd=fd,
                    follow_symlinks=False,
                )
        except FileTooLargeError as exc:
            raise InvalidKickError(
                f"{shown} is not a valid kick file", [Problem("", exc.reason)]
            ) from None
        except FileAccessError as exc:
            if exc.missing:
                return None
            raise InvalidKickError(
                f"{exc}: not a readable kick file", [Problem("", f"{exc.display}: {exc.reason}")]
            ) from None

    def read(self, robot: str, name: str) -> tuple[bytes, str] | None:
        """The stored bytes and revision, or None if there is no such kick
        (:class:`InvalidKickError` if the entry is a link, folder, FIFO or oversized file)."""
        check_name(robot, "robot")
        check_name(name, "name")
        contents = self._read_file(robot, name)
        if contents is None:
            return None
        return contents.data, revision_of(contents.data)

    def get(self, robot: str, name: str) -> StoredKick:
        """The stored kick; :class:`NotFoundError`, or :class:`InvalidKickError` if the file on
        disk is not a valid kick file (edited by hand, say) or not a regular file."""
        check_name(robot, "robot")
        check_name(name, "name")
        contents = self._read_file(robot, name)
        if contents is None:
            raise NotFoundError(f"no kick {robot}/{name} in the store")
        data = contents.data
        try:
            kick = parse_kick(data, f"{robot}/{name}.json")
        except KickFileError as exc:
            raise InvalidKickError(
                f"{robot}/{name}.json is not a valid kick file", exc.problems
            ) from None
        return StoredKick(robot, name, kick, data, revision_of(data), contents.modified)

    def _current_for_write(self, fd: int, robot: str, name: str) -> tuple[bytes, str] | None:
        """The bytes and revision a write to ``<robot>/<name>.json`` would replace (in the
        robot folder ``fd``), or None; :class:`FileAccessError` for a link or a non-regular
        file there, which the store never replaces."""
        shown = f"{robot}/{name}.json"
        try:
            st = os.stat(f"{name}.json", dir_fd=fd, follow_symlinks=False)
        except FileNotFoundError:
            return None
        if stat.S_ISLNK(st.st_mode):
            raise FileAccessError(
                shown,
                "is a symbolic link: the store does not write through links (replace it "
                "by a regular file or remove it on disk)",
            )
        try:
            data = read_regular(
                f"{name}.json",
                limit=MAX_FILE_BYTES,
                display=shown,
                dir_fd=fd,
                follow_symlinks=False,
            ).data
        except FileAccessError as exc:
            if exc.missing:
                return None
            raise FileAccessError(shown, f"{exc.reason}: the store will not replace it") from None
        return data, revision_of(data)

    # ------------------------------------------------------------------ writing

    def put(self, kick: Kick, if_match: str | None, action: str = "save") -> tuple[str, bool]:
        """Store ``kick`` as ``<kick.robot>/<kick.name>.json``; return (revision, created).
        ``action`` (the author's: ``save``, ``save as after upload``, ...; cut to
        :data:`MAX_ACTION_CHARS`) is recorded for the new revision (:data:`ACTIONS_FILE`).

        ``if_match`` is the revision being replaced (``*``: whatever is there). Creating a new
        kick needs none; replacing needs one, and it must be current (else
        :class:`ConflictError`, nothing written). A link or non-regular file at the name, or a
        robot folder that is a link or a file, is refused (:class:`UnsafeFileError`).
        """
        robot, name = check_name(kick.robot, "robot"), check_name(kick.name, "name")
        data = dump_kick(kick).encode("utf-8")
        expected = normalize_etag(if_match)
        shown = f"{robot}/{name}.json"
        with (
            self._locked(),
            self._writing(f"saving {shown}"),
            self._folder((robot,), create=True) as fd,
        ):
            assert fd is not None
            current = self._current_for_write(fd, robot, name)
            if current is None:
                if expected not in (None, "*"):
                    raise ConflictError(
                        f"{robot}/{name} was deleted since revision {expected} was "
                        f"read: nothing was written",
                        None,
                    )
            else:
                old, rev = current
                if expected is None:
                    raise PreconditionRequiredError(
                        f"{robot}/{name} exists (revision {rev}): replacing it needs "
                        f"If-Match with the revision you read"
                    )
                if expected not in ("*", rev):
                    raise ConflictError(
                        f"{robot}/{name} changed since revision {expected} was read "
                        f"(now {rev}): nothing was written",
                        rev,
                    )
                if old == data:
                    return rev, False
                self._keep(robot, name, old)
            atomic_write_at(fd, f"{name}.json", data, shown)
            self._record_action(robot, name, revision_of(data), action)
        return revision_of(data), current is None

    def delete(self, robot: str, name: str, if_match: str | None) -> None:
        """Delete a kick, keeping its last version in the history; revision-checked."""
        check_name(robot, "robot")
        check_name(name, "name")
        expected = normalize_etag(if_match)
        with self._locked(), self._writing(f"deleting {robot}/{name}.json"):
            with self._folder((robot,), create=False) as fd:
                current = None if fd is None else self._current_for_write(fd, robot, name)
                if fd is None or current is None:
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
                os.unlink(f"{name}.json", dir_fd=fd)
            with self._folder((RESULTS_DIR, robot), create=False) as rfd:
                if rfd is not None:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(f"{name}.json", dir_fd=rfd)

    # ------------------------------------------------------------------ history

    def _keep(self, robot: str, name: str, data: bytes) -> None:
        with self._folder((HISTORY_DIR, robot, name), create=True) as fd:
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

    def _record_action(self, robot: str, name: str, revision: str, action: str) -> None:
        """Remember how ``revision`` was made (under the store lock), keeping the log to the
        revisions still stored. A failure to write it loses the note, never the save."""
        text = " ".join(str(action).split())[:MAX_ACTION_CHARS] or "save"
        with (
            contextlib.suppress(StoreError, FileAccessError, OSError),
            self._folder((HISTORY_DIR, robot, name), create=True) as fd,
        ):
            assert fd is not None
            log = self._actions(fd)
            log[revision] = {"action": text, "saved": time.time()}
            keep = {stem.rsplit("-", 1)[1] for stem in _entries(fd)} | {revision}
            log = {k: v for k, v in log.items() if k in keep}
            data = (json.dumps(log, indent=1, sort_keys=True) + "\n").encode()
            atomic_write_at(fd, ACTIONS_FILE, data, f"{HISTORY_DIR}/{robot}/{name}/{ACTIONS_FILE}")

    def history(self, robot: str, name: str) -> list[HistoryEntry]:
        """Replaced versions of a kick, newest first (regular files only); the last one, the
        oldest kept, is marked ``first``."""
        check_name(robot, "robot")
        check_name(name, "name")
        out = []
        try:
            with self._folder((HISTORY_DIR, robot, name), create=False) as fd:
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

    def read_history(self, robot: str, name: str, entry: str) -> bytes:
        """The bytes of history entry ``entry`` (an id from :meth:`history`)."""
        check_name(robot, "robot")
        check_name(name, "name")
        if not isinstance(entry, str) or _HISTORY_RE.fullmatch(entry) is None:
            raise BadNameError(f"history entry {entry!r:.80} is not an entry id")
        missing = NotFoundError(f"no history entry {entry} for {robot}/{name}")
        try:
            with self._folder((HISTORY_DIR, robot, name), create=False) as fd:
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

    # ------------------------------------------------------------------ results

    def save_result(self, robot: str, name: str, revision: str, result: dict[str, Any]) -> None:
        """Remember the simulated figures of revision ``revision`` of a kick."""
        check_name(robot, "robot")
        check_name(name, "name")
        doc = {"revision": revision, "saved": time.time(), "result": result}
        data = (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode()
        shown = f"{RESULTS_DIR}/{robot}/{name}.json"
        with (
            self._writing(f"saving {shown}"),
            self._folder((RESULTS_DIR, robot), create=True) as fd,
        ):
            assert fd is not None
            atomic_write_at(fd, f"{name}.json", data, shown)

    def save_result_if_unchanged(self, kick: Kick, result: dict[str, Any]) -> bool:
        """Remember ``result`` as the figures of the stored ``<robot>/<name>`` when the stored
        bytes are exactly ``kick``'s (so figures never attach to another version); True if
        saved. Best effort: a cache that cannot be written (a read-only or blocked
        ``.results``) is logged as a warning and gives False, never an error."""
        try:
            stored = self.read(kick.robot, kick.name)
        except StoreError:
            return False
        if stored is None or stored[0] != dump_kick(kick).encode("utf-8"):
            return False
        try:
            self.save_result(kick.robot, kick.name, stored[1], result)
        except StoreError as exc:
            LOG.warning("simulation result not cached: %s", exc.message)
            return False
        return True

    def last_result(self, robot: str, name: str) -> dict[str, Any] | None:
        """``{"revision", "saved", "result"}`` of the last simulation, or None (also when the
        file is unreadable or not what this store writes)."""
        check_name(robot, "robot")
        check_name(name, "name")
        try:
            with self._folder((RESULTS_DIR, robot), create=False) as fd:
                if fd is None:
                    return None
                data = read_regular(
                    f"{name}.json", limit=MAX_FILE_BYTES, dir_fd=fd, follow_symlinks=False
                ).data
            doc = parse_json(data)
            json.dumps(doc, allow_nan=False)  # only what this store writes: plain JSON
        except (StoreError, KickFileError, FileAccessError, OSError, TypeError, ValueError):
            return None
        return dict(doc) if isinstance(doc, dict) else None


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
