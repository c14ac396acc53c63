"""The store's folder: its root, opened one component at a time without following links
(:func:`designer.files.open_subfolder`), its lock, and the names and revisions of what it
holds."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import os
import re
import threading
from collections.abc import Iterator
from pathlib import Path

from designer.errors import Problem
from designer.files import FileAccessError, kind_problem, open_folder, open_subfolder
from designer.kick.model import NAME_PATTERN

from .failures import BadNameError, StoreIOError, UnsafeFileError

HISTORY_DIR = ".history"
RESULTS_DIR = ".results"
NAME_RE = re.compile(NAME_PATTERN.removeprefix("^").removesuffix("$"))


def revision_of(data: bytes) -> str:
    """The revision (ETag) of stored bytes: 16 hex digits of their SHA-256."""
    return hashlib.sha256(data).hexdigest()[:16]


def check_name(value: str, what: str) -> str:
    """``value`` if it matches the name pattern, else :class:`BadNameError` naming ``what``."""
    if not isinstance(value, str) or NAME_RE.fullmatch(value) is None:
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


class StoreFolder:
    """The folder ``root`` of a kick library: descriptors of its sub-folders, the lock that
    makes a check-then-write atomic, and the translation of file-system refusals.

    A process-wide lock plus an ``fcntl`` lock file (``.history/.lock``, opened without
    following links) serialise writers across threads and processes."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root).resolve()
        self._lock = threading.RLock()

    @contextlib.contextmanager
    def open(self, parts: tuple[str, ...], *, create: bool) -> Iterator[int | None]:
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
    def writing(self, what: str) -> Iterator[None]:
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
    def locked(self) -> Iterator[None]:
        with self._lock:
            with (
                self.writing("taking the store's lock"),
                self.open((HISTORY_DIR,), create=True) as hist,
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
