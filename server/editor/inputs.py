"""The rules a tab's GUI inputs hold on the server, whatever the page sends, and the precision
its number fields show and keep.

viser's page keeps a number input inside its ``min``/``max`` and a dropdown to its options, but a
websocket client sends what it likes (Trials = 21, −5, ``"high"`` for a number, a value for a
progress bar). :func:`enforce_rules` checks every value update of a tab's GUI before viser
stores it: a value outside its input's rules is refused, the rule named
(``elements[3].right_foot.z: 'high' is not a number``), and the page's field is put back to
the value the server holds (once the field is quiet: :data:`PUT_BACK_AFTER_S`); no panel sees
it. The panels put a value the format refuses back the same way (:meth:`InputRules.put_back`).

viser's number input limits both what it shows and what can be typed to its ``precision``
(derived from ``step``: 3 decimals for a 0.001 step, 1 for 0.5), so a typed 0.2198 became 0.219
and a file's −2.466° was shown as −2.5. :func:`number_input` gives a float field the kick file's
own precision (:data:`designer.kick.io.SAVED_DIGITS`): what is typed is what is saved, and what
is shown, retyped, changes nothing; ``step`` is then only what an arrow key adds.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from typing import Any

import viser
from viser.infra import ClientId

from designer.kick.io import SAVED_DIGITS

from ..viser_adapter import (
    GuiUpdate,
    handle_id,
    held_value,
    hold_value,
    in_callback_thread,
    input_of,
    intercept_gui_updates,
    is_removed,
    send_value,
)
from .common import short

Refused = Callable[[str], None]
"""Told the message of a refused update (``<field>: <value> <rule>; refused``)."""


def number_input(
    gui: viser.GuiApi,
    label: str,
    initial_value: float,
    *,
    min: float | None = None,
    max: float | None = None,
    step: float,
    hint: str | None = None,
) -> viser.GuiNumberHandle[float]:
    """A float number field that shows and keeps :data:`SAVED_DIGITS` decimals (the kick file's
    precision); ``step`` is what ArrowUp / ArrowDown add to the value as it is (no snapping)."""
    handle = gui.add_number(
        label, initial_value=float(initial_value), min=min, max=max, step=step, hint=hint
    )
    handle.precision = SAVED_DIGITS
    return handle


PUT_BACK_AFTER_S = 0.5
"""A refused value is put back on the page once its field has sent nothing newer for this long
(s): the page sends a number field's value at every keystroke, so on the way to 0.45 it sends
0 (refused: a period is over 0.05 s); a put-back sent at once arrives after the next keystrokes
and overwrites them, so the page would show 0.4 while the kick holds 0.45."""


def _number_rule(
    handle: viser.GuiNumberHandle[Any] | viser.GuiSliderHandle[Any], value: Any
) -> str:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return f"{short(repr(value), 60)} is not a number"
    lo, hi, step = handle.min, handle.max, handle.step
    if lo is not None and value < lo:
        return f"{value:g} is below the minimum, {lo:g}"
    if hi is not None and value > hi:
        return f"{value:g} is above the maximum, {hi:g}"
    if isinstance(handle.value, int) and not isinstance(handle.value, bool):
        base = lo if lo is not None else 0
        if (value - base) / step != round((value - base) / step):
            return f"{value:g} is not a whole number of steps of {step:g} from {base:g}"
    return ""


def rule_broken(handle: Any, value: Any) -> str:
    """Why the page may not set ``handle`` (a GUI input) to ``value`` ('' when it may): a number
    outside ``[min, max]`` or, for a whole-number field, off its step; a dropdown value that is
    not an option; a checkbox that is not true/false; text that is not a string; a button press
    that is not ``True``; any value for an input the page does not set (a progress bar)."""
    if isinstance(handle, viser.GuiNumberHandle | viser.GuiSliderHandle):
        return _number_rule(handle, value)
    if isinstance(handle, viser.GuiDropdownHandle | viser.GuiButtonGroupHandle):
        if not isinstance(value, str) or value not in handle.options:
            return f"{short(repr(value), 60)} is not one of {', '.join(map(repr, handle.options))}"
        return ""
    if isinstance(handle, viser.GuiCheckboxHandle):
        return "" if isinstance(value, bool) else f"{short(repr(value), 60)} is not true or false"
    if isinstance(handle, viser.GuiTextHandle):
        return "" if isinstance(value, str) else f"{short(repr(value), 60)} is not text"
    if isinstance(handle, viser.GuiButtonHandle):
        return "" if value is True else f"{short(repr(value), 60)} is not a button press"
    return "is not set by the page"


class InputRules:
    """The rule check installed on one tab's GUI (:func:`enforce_rules`); ``names`` may give an
    input's field name for messages (by handle id, called when a message is made), else its
    label is used."""

    def __init__(self, gui: viser.GuiApi, refused: Refused, closed: threading.Event) -> None:
        self.gui = gui
        self.refused = refused
        self.closed = closed
        """Set when the tab closes: nothing more is sent."""
        self.names: dict[str, Callable[[], str]] = {}
        self.count = 0
        """Updates refused so far."""
        self._sent: dict[str, int] = {}
        """Value updates the page sent, by handle id."""
        self._viser = intercept_gui_updates(gui, self._checked)

    def name(self, handle: Any, fn: Callable[[], str]) -> None:
        """Name ``handle``'s field ``fn()`` in refusals (``elements[3].right_foot.z``)."""
        self.names[handle_id(handle)] = fn

    def forget(self, handle: Any) -> None:
        """Drop ``handle``'s name (it is removed)."""
        self.names.pop(handle_id(handle), None)

    def put_back(self, handle: Any, value: Any) -> None:
        """Hold ``value`` for ``handle`` (the server's value again, at once: a redraw sends it
        nothing) and send it to the page once the field has sent nothing newer for
        :data:`PUT_BACK_AFTER_S` (a newer value, kept or refused, decides instead)."""
        uuid = handle_id(handle)
        hold_value(handle, value)
        seen = self._sent.get(uuid, 0)

        def send() -> None:
            if self._sent.get(uuid, 0) == seen and not (is_removed(handle) or self.closed.is_set()):
                send_value(self.gui, handle)

        timer = threading.Timer(PUT_BACK_AFTER_S, send)
        timer.daemon = True
        timer.start()

    async def _checked(self, client_id: ClientId, message: GuiUpdate) -> None:
        self._sent[message.uuid] = self._sent.get(message.uuid, 0) + 1
        handle = input_of(self.gui, message.uuid)
        if handle is None:
            return
        problem = ""
        if set(message.updates) != {"value"}:
            keys = ", ".join(sorted(map(str, message.updates)))
            problem = f"the page may set only the value, not {short(keys, 60)}"
        else:
            problem = rule_broken(handle, message.updates["value"])
        if not problem:
            await self._viser(client_id, message)
            return
        self.count += 1
        self.put_back(handle, held_value(handle))  # the page shows what it sent
        name_fn = self.names.get(message.uuid)
        name = name_fn() if name_fn is not None else str(getattr(handle, "label", "") or "input")
        text = f"{name}: {problem}; refused"
        in_callback_thread(self.gui, self.refused, text)


def enforce_rules(gui: viser.GuiApi, refused: Refused, closed: threading.Event) -> InputRules:
    """Check every value update ``gui``'s page sends against its input's rules
    (:func:`rule_broken`) before viser stores it: refused ones are put back on the page and
    ``refused(message)`` is called (in viser's callback thread); the rest go to viser as
    before. ``closed``: set when the tab closes."""
    return InputRules(gui, refused, closed)
