"""What a panel of the editor may use of its tab: :class:`TabApi`, the one narrow contract.

A panel (each module of :mod:`server.editor.panels`, the :class:`~server.editor.player.Player`
and the :class:`~server.editor.live.LivePanel`) is handed an object of this protocol and uses
nothing else of the tab: the session, the scene, the context all tabs share, the lock, a
refresh, a message, and the few events between panels (:meth:`TabApi.select`,
:meth:`TabApi.validated`, :meth:`TabApi.time_moved`, :meth:`TabApi.save`,
:meth:`TabApi.simulated`, the simulation shown).
The tab (:class:`server.editor.tab.EditorTab`) passes each event on to the panels it concerns,
so no panel module imports or reaches another (``tests/test_architecture.py`` checks the
imports).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, Protocol

import viser

from designer.validate.report import Report

from ..simulation import SimOutcome
from .compared import Compared
from .context import EditorContext
from .inputs import InputRules
from .scene import RobotView
from .session import EditorSession


class TabApi(Protocol):
    """One browser tab as its panels see it (see the module docstring)."""

    client: viser.ClientHandle
    """The tab's viser client: its GUI (``client.gui``), scene, downloads and notifications."""
    ctx: EditorContext
    """What all tabs share: the store, the robots folder, the compute slots."""
    lock: threading.RLock
    """Taken by every callback, the playback thread and the background workers."""
    closed: threading.Event
    """Set once the tab has closed: threads stop, queued callbacks do nothing."""
    session: EditorSession
    """The kick being edited (replaced by Open / New: read it each time)."""
    view: RobotView
    """The tab's 3D scene: the robot, its markers, the simulated robot and ball."""
    rules: InputRules
    """The inputs' rules the server enforces (:mod:`server.editor.inputs`)."""

    @property
    def time(self) -> float:
        """The timeline's time, s (0 at the kick command)."""
        ...

    @time.setter
    def time(self, t: float) -> None: ...

    @property
    def sim_outcome(self) -> SimOutcome | None:
        """The last simulation of the kick (None before one, and after another kick is open)."""
        ...

    @property
    def compared(self) -> Compared | None:
        """The kick compared with the edited one (*Compare with*), None when none is."""
        ...

    def guard(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """``fn`` as a GUI callback: under the lock, user-visible errors said."""
        ...

    def on_input(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """``fn(value)`` as an input's callback on the user's changes, then a refresh."""
        ...

    def say(self, text: str, error: bool = False) -> None:
        """Show a message in the header (and as a notification for errors)."""
        ...

    def refresh(self, validate: bool = True, validation_follows: bool = False) -> None:
        """Regenerate the preview and redraw every panel (then validate, unless told not to;
        ``validation_follows``: the caller validates next)."""
        ...

    def refresh_validation(self) -> None:
        """Validate the kick and show the report in every panel that shows it."""
        ...

    def validated(self, report: Report) -> None:
        """The Check panel's event: ``report`` judged the kick; the panels that mark problems
        (the header, the element table, the element's fields, the plots) show it."""
        ...

    def time_moved(self) -> None:
        """The player's event: the time moved (scrub or playback); the table marks the element
        playing."""
        ...

    def select(self, i: int) -> None:
        """Select element ``i`` and move the timeline to its end."""
        ...

    def save(self) -> None:
        """Save the kick (the header's Save: the File panel does it)."""
        ...

    def simulated(self, outcome: SimOutcome) -> None:
        """The Simulate panel's event: a simulation finished with ``outcome``; *Compare with*
        offers it once another follows."""
        ...

    def sim_visible(self) -> bool:
        """True when the simulated robot is shown: asked for, and simulated on this kick."""
        ...

    def show_time(self, t: float) -> None:
        """Show time ``t`` (s): the robot, the simulated robot and ball, the "now" line."""
        ...

    def timeline_end(self) -> float:
        """The timeline's end, s."""
        ...

    def replace_session(self, session: EditorSession) -> None:
        """Edit ``session`` from now on (Open, New)."""
        ...

    def robot_changed(self) -> None:
        """Rebuild what depends on the robot (the session's robot changed)."""
        ...
