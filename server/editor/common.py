"""Small things every panel of the editor uses: labels, message helpers, its markdown blocks
(made and set only here, from :class:`server.editor.markdown.Markdown`), the page's script."""

from __future__ import annotations

import logging
import re
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
import viser

from designer.frames import FloatArray
from designer.kick.model import Pose

from .markdown import EMPTY, Markdown
from .session import EditError

MAX_MESSAGE_CHARS = 400

LOG = logging.getLogger("kick_designer.editor")
"""The editor's log: what a tab's threads could not do (also said in the tab)."""


def add_markdown(
    gui: viser.GuiApi, content: Markdown = EMPTY, visible: bool = True
) -> viser.GuiMarkdownHandle:
    """A markdown block showing ``content`` (built by :mod:`server.editor.markdown`: text from
    elsewhere escaped). The editor makes its markdown blocks only here and through
    :func:`set_markdown`."""
    return gui.add_markdown(content, visible=visible)


HELP_LABEL = "?"
"""The folder a section's help text is folded into (closed until clicked)."""


def add_help(gui: viser.GuiApi, content: Markdown) -> viser.GuiMarkdownHandle:
    """A section's help text, folded away in a closed :data:`HELP_LABEL` folder."""
    with gui.add_folder(HELP_LABEL, expand_by_default=False):
        return add_markdown(gui, content)


def set_markdown(handle: viser.GuiMarkdownHandle, content: Markdown) -> None:
    """Show ``content`` (:class:`~server.editor.markdown.Markdown`) in ``handle``; sent only if it
    changed."""
    if handle.content != content:
        handle.content = content


def assign(handle: Any, **props: str | bool | float) -> None:
    """Set each of ``props`` (plain values: text, flags, numbers) on the viser ``handle`` where
    it differs from what the handle holds: viser casts every assigned value against the prop's
    type hints before it finds it unchanged, which costs far more than the comparison."""
    for name, value in props.items():
        if getattr(handle, name) != value:
            setattr(handle, name, value)


def set_html(handle: viser.GuiHtmlHandle, html: str) -> None:
    """Show ``html`` in an HTML block: the designer's own markup only, no text from elsewhere
    (there is no escaping here; an HTML block is for media the server made)."""
    handle.content = html


def fit_rows(
    gui: viser.GuiApi,
    folder: viser.GuiFolderHandle,
    rows: list[viser.GuiButtonHandle],
    n: int,
    label: str,
    on_click: Callable[[int], Callable[[Any], None]],
) -> None:
    """Make ``rows`` (a table's row buttons in ``folder``) exactly ``n`` long: the last ones
    removed, or new ones added, labelled ``f"{label} {i}"`` until their text is set, each
    calling ``on_click(i)``'s callback."""
    while len(rows) > n:
        rows.pop().remove()
    with folder:
        while len(rows) < n:
            b = gui.add_button(f"{label} {len(rows)}")
            b.on_click(on_click(len(rows)))
            rows.append(b)


TIME_LABEL = "Time (s)"
"""The timeline's slider label (the plots' cursor script finds the slider by it)."""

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
"""Added to viser's page (:class:`server.guard.viser_guard.Policy` ``page_head``): the browser asks
before leaving or reloading a tab with unsaved changes. No script sent to the GUI runs (the
page's Content-Security-Policy runs only the page's own, :mod:`server.guard.viser_guard`), so the
page's own script reads the header."""

TYPING_JS = """const typing = t => t instanceof HTMLElement && (t.isContentEditable ||
    ["TEXTAREA", "SELECT"].includes(t.tagName) || t.getAttribute("role") === "slider" ||
    (t.tagName === "INPUT" &&
     !["checkbox", "radio", "button", "submit", "reset", "file", "range"].includes(t.type)));"""
"""JavaScript: ``typing(target)``, true when a key pressed in ``target`` is the field's (text,
numbers, a slider, a list); a checkbox or a button clicked last keeps no keys (the page's keys
work again after a click on a panel's toggle or button)."""

KEYS_SCRIPT = (
    """<script>(() => {
  """
    + TYPING_JS
    + """
  const click = label => {
    const b = Array.from(document.querySelectorAll("button"))
      .find(b => b.textContent.trim() === label && !b.disabled);
    if (b) b.click();
    return b !== undefined;
  };
  addEventListener("keydown", e => {
    if (typing(e.target) || e.altKey || e.metaKey) return;
    const k = e.key.toLowerCase();
    let done = false;
    if (e.ctrlKey && k === "z") done = click(e.shiftKey ? "Redo" : "Undo");
    else if (e.ctrlKey && k === "y") done = click("Redo");
    else if (e.ctrlKey) return;
    else if (e.code === "Space") done = click("Play") || click("Pause");
    else if (e.key === "ArrowLeft") done = click("◀");
    else if (e.key === "ArrowRight") done = click("▶");
    if (done) { e.preventDefault(); e.stopImmediatePropagation(); }
  }, true);
  addEventListener("keyup", e => {
    if (e.code === "Space" && !typing(e.target)) e.preventDefault();
  }, true);
})();</script>"""
)
"""Added to viser's page: the editor's keys, as desktop editors have them. Ctrl+Z undo,
Ctrl+Shift+Z or Ctrl+Y redo, Space play/pause, ← / → the previous / next element (viser's
own camera keeps W/A/S/D/Q/E and ↑ / ↓). They click the GUI's own buttons (Undo, Redo,
Play/Pause, ◀, ▶), so the server sees the same events as a click; keys typed into a field are
the field's."""

NUMBER_FIELDS_SCRIPT = r"""<script>(() => {
  const numeric = t => t instanceof HTMLInputElement &&
    t.classList.contains("mantine-NumberInput-input");
  const label = t => (t.id && document.querySelector(`label[for="${CSS.escape(t.id)}"]`)
    ?.textContent) || "number";
  const shown = new WeakMap(), typed = new WeakMap();
  const isNumber = v => v.trim() !== "" && Number.isFinite(Number(v));
  addEventListener("focusin", e => {
    if (numeric(e.target)) { shown.set(e.target, e.target.value); typed.delete(e.target); }
  }, true);
  addEventListener("beforeinput", e => {
    const t = e.target;
    if (!numeric(t)) return;
    if (e.data == null || /^[0-9.eE+-]*$/.test(e.data)) {
      typed.delete(t); t.setCustomValidity(""); return;
    }
    e.preventDefault();
    const text = (typed.get(t) || "") + e.data;
    typed.set(t, text);
    t.setCustomValidity(`${label(t)}: '${text}' is not a number`);
    t.reportValidity();
  }, true);
  addEventListener("input", e => {
    if (numeric(e.target) && isNumber(e.target.value)) shown.set(e.target, e.target.value);
  }, true);
  addEventListener("focusout", e => {
    const t = e.target;
    if (!numeric(t)) return;
    t.setCustomValidity("");
    typed.delete(t);
    if (t.value.trim() === "" && shown.get(t)) {
      Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set
        .call(t, shown.get(t));
      t.dispatchEvent(new Event("input", { bubbles: true }));
    }
  }, true);
})();</script>"""
"""Added to viser's page: a number field takes only a number's characters. viser's number input
drops any other character, and one typed over a selection blanked the field with no word; now
the keystroke is refused before it changes the field, which keeps its value and says why
(``z (m): 'high' is not a number``, the characters refused in a row); a field left empty shows
its last number again. A websocket client that sends a non-number is refused by the server
(:mod:`server.editor.inputs`)."""

KICK_PATH_PREFIX = "/kick/"
"""The editor's page at ``/kick/<robot>/<name>`` opens that kick (:func:`kick_from_path`)."""

_NAME = "[a-z0-9][a-z0-9_-]{0,63}"
_KICK_PATH = re.compile(rf"{re.escape(KICK_PATH_PREFIX)}({_NAME})/({_NAME})/?")

URL_SCRIPT = (
    "<script>setInterval(() => {"
    'const shown = Array.from(document.querySelectorAll("strong")).map(e => e.textContent)'
    f".find(t => /^{_NAME} \\/ {_NAME}$/.test(t));"
    "if (!shown) return;"
    f'const path = "{KICK_PATH_PREFIX}" + shown.replace(" / ", "/");'
    "if (location.pathname !== path) "
    'history.replaceState(null, "", path + location.search + location.hash);'
    "}, 250);</script>"
)
"""Added to viser's page: the address bar follows the kick the tab shows (the header's
``robot / name``) as ``/kick/<robot>/<name>``, so a reload, a bookmark or a copied link opens
that kick again, in that tab."""

PAGE_SCRIPT = BEFOREUNLOAD_SCRIPT + KEYS_SCRIPT + NUMBER_FIELDS_SCRIPT + URL_SCRIPT
"""Everything the designer adds to viser's page."""


def kick_from_path(path: str) -> tuple[str, str] | None:
    """``(robot, name)`` of an editor address ``/kick/<robot>/<name>`` (query ignored), else
    None."""
    m = _KICK_PATH.fullmatch(path.partition("?")[0])
    return (m.group(1), m.group(2)) if m else None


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


def element_at(boundaries: FloatArray, t: float) -> int:
    """The element playing at time ``t`` (s) of a kick whose elements start at
    ``boundaries[:-1]`` and end at ``boundaries[1:]``: the one whose interval (start, end]
    holds ``t`` (element 0 at t = 0; the last one after the end). At an element's end the robot
    stands in that element's target poses, so the element is that one, not the next."""
    i = int(np.searchsorted(boundaries, t, side="left")) - 1
    return int(np.clip(i, 0, len(boundaries) - 2))


def pose_of(sample: FloatArray) -> Pose:
    """A kick-file pose (m, degrees) from a trajectory's pose sample (m, rad)."""
    x, y, z = (round(float(v), 5) for v in sample[:3])
    roll, pitch, yaw = (round(float(np.degrees(v)), 3) for v in sample[3:6])
    return Pose(x=x, y=y, z=z, roll=roll, pitch=pitch, yaw=yaw)
