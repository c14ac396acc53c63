"""The kick store: the ``kicks/`` folder, one ``<robot>/<name>.json`` file per kick.

Its modules, each importing only those listed before it: :mod:`.failures` (the refusals),
:mod:`.folder` (the root, its lock, names and revisions), :mod:`.versions` (the history),
:mod:`.results` (the figures cache) and :mod:`.library` (:class:`KickStore`).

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

from .failures import (
    BadNameError,
    ConflictError,
    InvalidKickError,
    NotFoundError,
    PreconditionRequiredError,
    StoreError,
    StoreIOError,
    UnsafeFileError,
)
from .folder import check_name, normalize_etag, revision_of
from .library import KickStore, StoredKick
from .versions import HISTORY_KEEP, HistoryEntry, history_to_prune

__all__ = [
    "HISTORY_KEEP",
    "BadNameError",
    "ConflictError",
    "HistoryEntry",
    "InvalidKickError",
    "KickStore",
    "NotFoundError",
    "PreconditionRequiredError",
    "StoreError",
    "StoreIOError",
    "StoredKick",
    "UnsafeFileError",
    "check_name",
    "history_to_prune",
    "normalize_etag",
    "revision_of",
]
