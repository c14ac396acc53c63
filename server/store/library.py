"""The kick library: ``<robot>/<name>.json`` files read, created, replaced and deleted under
a revision check, each replaced version kept (:mod:`server.store.versions`) and the last
figures cached (:mod:`server.store.results`)."""

from __future__ import annotations

import contextlib
import logging
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from designer.errors import KickFileError, Problem
from designer.files import (
    FileAccessError,
    FileContents,
    FileTooLargeError,
    atomic_write_at,
    read_regular,
)
from designer.kick.io import MAX_FILE_BYTES, Kick, dump_kick, parse_kick

from .failures import (
    ConflictError,
    InvalidKickError,
    NotFoundError,
    PreconditionRequiredError,
    StoreError,
)
from .folder import NAME_RE, StoreFolder, check_name, normalize_etag, revision_of
from .results import ResultCache
from .versions import KickHistory

LOG = logging.getLogger("kick_designer.store")


@dataclass(frozen=True)
class StoredKick:
    """One kick as stored: the parsed kick, its exact bytes and revision."""

    robot: str
    name: str
    kick: Kick
    data: bytes
    revision: str
    modified: float  # POSIX time of the file, s


class KickStore:
    """The kick library rooted at ``root``; safe to share between threads and processes
    (every check-then-write holds the folder's lock, so two writers holding the same revision
    cannot both win). ``history`` holds the replaced versions, ``results`` the last figures."""

    def __init__(self, root: str | Path) -> None:
        self.folder = StoreFolder(root)
        self.root = self.folder.root
        self.history = KickHistory(self.folder)
        self.results = ResultCache(self.folder)

    def path(self, robot: str, name: str) -> Path:
        """Where ``<robot>/<name>.json`` lives (names checked; links are not resolved)."""
        check_name(robot, "robot")
        check_name(name, "name")
        return self.root / robot / f"{name}.json"

    def robots(self) -> list[str]:
        """Robot folders (real folders, not links, with names matching the pattern), sorted."""
        with (
            contextlib.suppress(StoreError, FileAccessError, OSError),
            self.folder.open((), create=False) as fd,
        ):
            if fd is None:
                return []
            out = []
            with os.scandir(fd) as entries:
                for e in entries:
                    if NAME_RE.fullmatch(e.name) and e.is_dir(follow_symlinks=False):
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
            self.folder.open((robot,), create=False) as fd,
        ):
            if fd is None:
                return []
            out = []
            for entry in os.listdir(fd):
                stem = entry.removesuffix(".json")
                if entry.endswith(".json") and NAME_RE.fullmatch(stem):
                    out.append(stem)
            return sorted(out)
        return []

    def _read_file(self, robot: str, name: str) -> FileContents | None:
        """The stored file's bytes, None if missing; :class:`InvalidKickError` if it is not a
        readable regular file within the size limit."""
        shown = f"{robot}/{name}.json"
        try:
            with self.folder.open((robot,), create=False) as fd:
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
            self.folder.locked(),
            self.folder.writing(f"saving {shown}"),
            self.folder.open((robot,), create=True) as fd,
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
                self.history.keep(robot, name, old)
            atomic_write_at(fd, f"{name}.json", data, shown)
            self.history.record_action(robot, name, revision_of(data), action)
        return revision_of(data), current is None

    def delete(self, robot: str, name: str, if_match: str | None) -> None:
        """Delete a kick, keeping its last version in the history; revision-checked."""
        check_name(robot, "robot")
        check_name(name, "name")
        expected = normalize_etag(if_match)
        with self.folder.locked(), self.folder.writing(f"deleting {robot}/{name}.json"):
            with self.folder.open((robot,), create=False) as fd:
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
                self.history.keep(robot, name, old)
                os.unlink(f"{name}.json", dir_fd=fd)
            self.results.forget(robot, name)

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
            self.results.save(kick.robot, kick.name, stored[1], result)
        except StoreError as exc:
            LOG.warning("simulation result not cached: %s", exc.message)
            return False
        return True
