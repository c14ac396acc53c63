"""What the kick store refuses and fails with: one :class:`StoreError` subclass per HTTP
status the API answers with."""

from __future__ import annotations

from designer.errors import KickDesignerError, Problem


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
