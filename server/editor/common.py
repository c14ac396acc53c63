"""Small things every panel of the editor uses: labels, message helpers, the page's script."""

from __future__ import annotations

from typing import TypeVar

from ..session import EditError

MAX_MESSAGE_CHARS = 400

UNSAVED_TEXT = "unsaved changes"
"""The header's words (in bold) while the tab has unsaved changes."""

UNSAVED_CHECK = (
    f'Array.from(document.querySelectorAll("strong")).some(e => e.textContent === "{UNSAVED_TEXT}")'
)
"""JavaScript: true while the page shows unsaved changes."""

BEFOREUNLOAD_SCRIPT = (
    '<script>addEventListener("beforeunload", e => {'
    f"if ({UNSAVED_CHECK}) {{ e.preventDefault(); e.returnValue = ''; }}"
    "});</script>"
)
"""Added to viser's page (:class:`server.viser_guard.Policy` ``page_head``): the browser asks
before leaving or reloading a tab with unsaved changes. viser runs no script sent to the GUI
(``add_html`` content is inserted as inert HTML), so the page's own script reads the header."""

_Choice = TypeVar("_Choice", bound=str)


def pick(value: object, options: tuple[_Choice, ...]) -> _Choice:
    """``value`` as one of ``options`` (a button's label), else :class:`EditError`."""
    for option in options:
        if value == option:
            return option
    raise EditError(f"unknown action {value!r}")


def short(text: str, n: int = 70) -> str:
    """``text`` cut to ``n`` characters (an ellipsis at the cut)."""
    return text if len(text) <= n else text[: n - 1] + "…"


def count(n: int, noun: str) -> str:
    """``1 error``, ``2 errors``."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"
