"""Typed errors and the problem records that validation reports."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

Severity = Literal["error", "warning"]


@dataclass(frozen=True)
class Problem:
    """One finding about a kick file.

    ``path`` is the JSON path of the offending value (``elements[3].right_foot.z``, or ``""``
    for the whole file); ``message`` states the bad value and the rule it breaks.
    """

    path: str
    message: str
    severity: Severity = "error"
    element: int | None = None

    def format(self, source: str | None = None) -> str:
        """``file: path: message``, leaving out what is empty."""
        parts = [p for p in (source, self.path) if p]
        return ": ".join([*parts, self.message])

    def to_json(self) -> dict[str, Any]:
        return {
            "path": self.path,
            "message": self.message,
            "severity": self.severity,
            "element": self.element,
        }


class KickDesignerError(Exception):
    """Base class of every error this library raises on purpose (as mink has ``MinkError``).

    ``message`` is the whole message, naming the field or file, the value and the rule; it is
    what ``str(error)`` gives and what a user interface shows.
    """

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as its class, ``args`` and attributes, not by calling ``__init__`` again
        (whose signature differs by class): an error raised in a pool's worker reaches the
        caller as itself, with its message and field."""
        return (_rebuild, (type(self), self.args, self.__dict__))


def _rebuild(
    cls: type[KickDesignerError], args: tuple[Any, ...], state: dict[str, Any]
) -> KickDesignerError:
    """An error of :meth:`KickDesignerError.__reduce__`, unpickled."""
    error = cls.__new__(cls)
    error.args = args
    error.__dict__.update(state)
    return error


class KickFileError(KickDesignerError):
    """A kick file that cannot be read: every problem found is in ``problems``."""

    def __init__(self, problems: list[Problem], source: str | None = None) -> None:
        self.problems = problems
        self.source = source
        super().__init__("\n".join(p.format(source) for p in problems))


class PlatformError(KickDesignerError):
    """A robot platform folder that is missing or malformed."""


class SpecValueError(PlatformError, ValueError):
    """A ``platform.toml`` value, or a ball's or surface's record, against its rule (raised
    inside pydantic's validation, which names the table and field)."""


class UnknownRobotError(PlatformError):
    """A robot id that no platform folder provides."""

    def __init__(self, robot_id: str, known: list[str]) -> None:
        self.robot_id = robot_id
        self.known = known
        super().__init__(
            f"unknown robot {robot_id!r}: known robots are {', '.join(known) or '(none)'}"
        )


class FieldError(KickDesignerError):
    """An error about one named thing: ``field`` names it, ``message`` states the value and
    the rule; :attr:`problems` gives it as one :class:`Problem`."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(message)

    @property
    def problems(self) -> list[Problem]:
        return [Problem(self.field, self.message)]


class WorkLimitError(FieldError):
    """Work that exceeds a bound of :mod:`designer.limits`; ``field`` names what to change."""


class OptionError(FieldError):
    """An option out of its range (a simulation's time step, say); ``field`` names it."""


class NotPlayableError(KickDesignerError):
    """A kick whose type (``walk_kick``, ``preview``) has no controller in this version."""

    @property
    def problems(self) -> list[Problem]:
        return [Problem("type", self.message)]


class CancelledError(KickDesignerError):
    """Work stopped because its requester went away (or pressed Cancel)."""


class ExportFormatError(KickDesignerError, ValueError):
    """An export format that :mod:`designer.tools.export` does not write."""

    def __init__(self, fmt: str, known: tuple[str, ...]) -> None:
        self.format = fmt
        self.known = known
        super().__init__(f"format {fmt!r}: choose one of {', '.join(known)}")


class ControllerStateError(KickDesignerError, RuntimeError):
    """A controller used before it was given what it needs (a plan)."""


class TuneError(KickDesignerError):
    """A kick that :mod:`designer.tools.tune` cannot search (not stationary, no strike element)."""


class TrialWorkerError(KickDesignerError):
    """A worker process of the trial pool died (killed, out of memory) while running trials."""
