"""Safe file access for kick files, platforms, exports and the kick store.

Reading (:func:`read_regular`) opens regular files only: the file is opened with ``O_NONBLOCK``
(a FIFO never blocks the open), ``fstat``-ed before anything is read (a FIFO, device, socket or
folder named ``x.json`` is refused without reading), and its size is checked against a limit
first (a 2 GiB file is refused without reading a byte).

Writing (:func:`atomic_write`, :func:`atomic_write_at`) never follows a symbolic link at the
target: a link is refused, not replaced and not written through. A replaced file keeps its
permission bits; a new one gets the umask's default (``0o666 & ~umask``). Folders inside a tree
(the kick store's) are opened one component at a time with ``O_NOFOLLOW``
(:func:`open_subfolder`), so no link inside the tree redirects a read or a write.

A file named inside a folder by someone else's text (a model's ``<mesh file=...>``, a mesh set's
file names) is judged with :func:`regular_file_inside` before anything opens it: a relative path
that stays inside the folder once links are resolved, naming a regular file (``stat`` only, so a
FIFO is refused without being opened).

Errors are :class:`FileAccessError` (a :class:`~designer.errors.KickDesignerError`) naming the
file as the caller displays it (``display``), never by an absolute path the caller did not give.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import stat
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from .errors import KickDesignerError

_O_CLOEXEC = getattr(os, "O_CLOEXEC", 0)
_O_DIRECTORY = getattr(os, "O_DIRECTORY", 0)
_O_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_O_NONBLOCK = getattr(os, "O_NONBLOCK", 0)


class FileAccessError(KickDesignerError):
    """A file or folder that cannot be read or written as asked.

    ``display`` names it as the caller shows it; ``reason`` says why (``"no such file"``,
    ``"is a FIFO, not a regular file"``, ...); ``missing`` is True when nothing is there.
    """

    def __init__(self, display: str, reason: str, *, missing: bool = False) -> None:
        self.display = display
        self.reason = reason
        self.missing = missing
        super().__init__(f"{display}: {reason}" if display else reason)


class FileTooLargeError(FileAccessError):
    """A regular file larger than the reader's limit (nothing of it was read)."""

    def __init__(self, display: str, size: int, limit: int) -> None:
        self.size = size
        self.limit = limit
        super().__init__(display, f"file is {size} bytes, the limit is {limit} ({_human(limit)})")


@dataclass(frozen=True)
class FileContents:
    """The bytes of a regular file and its modification time (POSIX s)."""

    data: bytes
    modified: float


def _human(n: int) -> str:
    if n % (1024 * 1024) == 0:
        return f"{n // (1024 * 1024)} MiB"
    if n % 1024 == 0:
        return f"{n // 1024} KiB"
    return f"{n} bytes"


_KINDS = (
    (stat.S_ISDIR, "is a folder, not a file"),
    (stat.S_ISFIFO, "is a FIFO (named pipe), not a regular file"),
    (stat.S_ISSOCK, "is a socket, not a regular file"),
    (stat.S_ISCHR, "is a character device, not a regular file"),
    (stat.S_ISBLK, "is a block device, not a regular file"),
    (stat.S_ISLNK, "is a symbolic link"),
)


def kind_problem(mode: int) -> str | None:
    """Why a file of ``st_mode`` ``mode`` is not a regular file, or None if it is one."""
    if stat.S_ISREG(mode):
        return None
    for test, reason in _KINDS:
        if test(mode):
            return reason
    return "is not a regular file"


def _os_reason(exc: OSError, *, nofollow: bool) -> str:
    if exc.errno == errno.ELOOP:
        return (
            "is a symbolic link (links are not followed here)"
            if nofollow
            else "symbolic link loop (too many levels of links)"
        )
    if exc.errno == errno.ENOTDIR:
        return "a folder on its path is a file"
    if exc.errno in (errno.EACCES, errno.EPERM):
        return "permission denied"
    if exc.errno == errno.ENAMETOOLONG:
        return "file name too long"
    return exc.strerror or type(exc).__name__


def read_regular(
    path: str | os.PathLike[str],
    *,
    limit: int,
    display: str | None = None,
    dir_fd: int | None = None,
    follow_symlinks: bool = True,
) -> FileContents:
    """The bytes of the regular file ``path`` (relative to ``dir_fd`` if given), at most
    ``limit`` bytes: :class:`FileTooLargeError` beyond it (checked before reading), and
    :class:`FileAccessError` for a missing file, a folder, a FIFO, a device, a socket, a link
    when ``follow_symlinks`` is False, a link loop, or a file that cannot be read."""
    shown = display if display is not None else os.fspath(path)
    flags = os.O_RDONLY | _O_NONBLOCK | _O_CLOEXEC | (0 if follow_symlinks else _O_NOFOLLOW)
    try:
        fd = os.open(path, flags, dir_fd=dir_fd)
    except FileNotFoundError:
        raise FileAccessError(shown, "no such file", missing=True) from None
    except OSError as exc:
        raise FileAccessError(shown, _os_reason(exc, nofollow=not follow_symlinks)) from None
    try:
        st = os.fstat(fd)
        problem = kind_problem(st.st_mode)
        if problem is not None:
            raise FileAccessError(shown, problem)
        if st.st_size > limit:
            raise FileTooLargeError(shown, st.st_size, limit)
        chunks: list[bytes] = []
        total = 0
        while True:  # read to the end: the file may have grown since fstat
            chunk = os.read(fd, min(limit + 1 - total, 1 << 20) or 1)
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > limit:
                raise FileTooLargeError(shown, total, limit)
        return FileContents(b"".join(chunks), st.st_mtime)
    except OSError as exc:
        raise FileAccessError(shown, _os_reason(exc, nofollow=not follow_symlinks)) from None
    finally:
        os.close(fd)


def regular_file_inside(
    folder: str | os.PathLike[str], relative: str, display: str | None = None
) -> Path:
    """The real path of the regular file ``relative`` (a relative path, ``/``-separated) below
    ``folder``, links resolved; :class:`FileAccessError` naming ``display`` (default
    ``relative``) if ``relative`` is empty or absolute, if it leads out of ``folder`` (by ``..``
    or by a symbolic link anywhere on its way), or if what it names is missing or not a regular
    file (a FIFO, device, socket or folder). Judged with ``stat`` only: nothing is opened, so
    nothing blocks."""
    shown = display if display is not None else relative
    if not relative or "\x00" in relative:
        raise FileAccessError(shown, "is not a file name")
    if PurePosixPath(relative).is_absolute() or os.path.isabs(relative):
        raise FileAccessError(shown, "is an absolute path")
    root = os.path.realpath(folder)
    real = os.path.realpath(os.path.join(root, relative))
    if os.path.commonpath([root, real]) != root or real == root:
        raise FileAccessError(shown, "leads out of its folder (by '..' or a symbolic link)")
    try:
        st = os.stat(real)
    except FileNotFoundError:
        raise FileAccessError(shown, "no such file", missing=True) from None
    except OSError as exc:
        raise FileAccessError(shown, _os_reason(exc, nofollow=False)) from None
    problem = kind_problem(st.st_mode)
    if problem is not None:
        raise FileAccessError(shown, problem)
    return Path(real)


def open_folder(path: str | os.PathLike[str], display: str | None = None) -> int:
    """A file descriptor of the existing folder ``path`` (links in ``path`` followed, as the
    caller named it); :class:`FileAccessError` if it is missing or not a folder."""
    shown = display if display is not None else os.fspath(path)
    try:
        return os.open(path, os.O_RDONLY | _O_DIRECTORY | _O_CLOEXEC)
    except FileNotFoundError:
        raise FileAccessError(shown, "no such folder", missing=True) from None
    except NotADirectoryError:
        raise FileAccessError(shown, "is not a folder") from None
    except OSError as exc:
        raise FileAccessError(shown, _os_reason(exc, nofollow=False)) from None


def open_subfolder(
    dir_fd: int, parts: Sequence[str], *, create: bool, display_prefix: str = ""
) -> int:
    """A file descriptor of ``parts`` joined below the folder ``dir_fd``, each component opened
    without following links (and created, mode ``0o777 & ~umask``, when ``create``).

    :class:`FileAccessError` names the first component that is missing (``missing=True``), a
    link, or not a folder, as ``display_prefix/part/...``. The caller closes the descriptor.
    """
    fd = os.dup(dir_fd)
    shown = display_prefix
    try:
        for part in parts:
            shown = f"{shown}/{part}" if shown else part
            if create:
                try:
                    os.mkdir(part, dir_fd=fd)
                except FileExistsError:
                    pass
                except OSError as exc:
                    raise FileAccessError(shown, _os_reason(exc, nofollow=True)) from None
            try:
                st = os.stat(part, dir_fd=fd, follow_symlinks=False)
            except FileNotFoundError:
                raise FileAccessError(shown, "no such folder", missing=True) from None
            except OSError as exc:
                raise FileAccessError(shown, _os_reason(exc, nofollow=True)) from None
            if stat.S_ISLNK(st.st_mode):
                raise FileAccessError(
                    shown, "is a symbolic link: links to folders are not followed here"
                )
            if not stat.S_ISDIR(st.st_mode):
                raise FileAccessError(shown, "is not a folder")
            try:
                child = os.open(
                    part, os.O_RDONLY | _O_DIRECTORY | _O_NOFOLLOW | _O_CLOEXEC, dir_fd=fd
                )
            except OSError as exc:
                raise FileAccessError(shown, _os_reason(exc, nofollow=True)) from None
            os.close(fd)
            fd = child
    except BaseException:
        os.close(fd)
        raise
    return fd


def target_mode(dir_fd: int, name: str, display: str) -> int | None:
    """The permission bits of the file ``name`` in ``dir_fd`` that a write would replace, or
    None if there is none; :class:`FileAccessError` if it is a link or not a regular file."""
    try:
        st = os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise FileAccessError(display, _os_reason(exc, nofollow=True)) from None
    if stat.S_ISLNK(st.st_mode):
        raise FileAccessError(display, "is a symbolic link: refusing to write through it")
    problem = kind_problem(st.st_mode)
    if problem is not None:
        raise FileAccessError(display, f"{problem}: refusing to replace it")
    return stat.S_IMODE(st.st_mode)


def atomic_write_at(dir_fd: int, name: str, data: bytes, display: str | None = None) -> None:
    """Write ``data`` to the file ``name`` in the folder ``dir_fd`` so that readers see the old
    file or the new one, never a mix.

    A temporary file in the same folder (created with ``O_EXCL | O_NOFOLLOW``) is written,
    flushed and fsynced, given the replaced file's permission bits (else the umask's default),
    then renamed over ``name``; the folder is fsynced so the rename survives a crash. A link or
    a non-regular file at ``name`` is refused (:class:`FileAccessError`), nothing written.
    """
    shown = display if display is not None else name
    mode = target_mode(dir_fd, name, shown)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | _O_NOFOLLOW | _O_CLOEXEC
    for _ in range(100):
        tmp = f".{name[:200]}.{secrets.token_hex(6)}.tmp"
        try:
            fd = os.open(tmp, flags, 0o666, dir_fd=dir_fd)
            break
        except FileExistsError:
            continue
    else:  # pragma: no cover - 100 collisions of 48 random bits
        raise FileAccessError(shown, "could not create a temporary file beside it")
    try:
        try:
            if mode is not None:
                os.fchmod(fd, mode)
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view) :]
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, name, src_dir_fd=dir_fd, dst_dir_fd=dir_fd)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp, dir_fd=dir_fd)
        raise
    os.fsync(dir_fd)


def atomic_write(path: str | os.PathLike[str], data: bytes, display: str | None = None) -> None:
    """:func:`atomic_write_at` for a path: its folder must exist (it is not created,
    :class:`FileAccessError` otherwise) and ``path`` itself must not be a symbolic link."""
    raw = os.fspath(path)
    shown = display if display is not None else raw
    folder, name = os.path.split(raw)
    if not name:
        raise FileAccessError(shown, "is a folder, not a file")
    try:
        dir_fd = open_folder(folder or ".", display=folder or ".")
    except FileAccessError as exc:
        raise FileAccessError(
            shown, f"its folder {folder or '.'} {'does not exist' if exc.missing else exc.reason}"
        ) from None
    try:
        atomic_write_at(dir_fd, name, data, shown)
    finally:
        os.close(dir_fd)
