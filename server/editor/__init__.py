"""The viser editor: one :class:`EditorTab` per browser tab, built in ``on_client_connect``.

The package holds one module per part of a tab: :mod:`.tab` (the wiring: session, scene, lock,
refresh, and the events between panels), :mod:`.contract` (:class:`~.contract.TabApi`, all a
panel may use of its tab: no panel imports the tab or another panel), :mod:`.player` (the
timeline and playback), :mod:`.background` (a panel's worker thread), :mod:`.context` (what all
tabs share), :mod:`.common` (labels, the page's script), :mod:`.history` (the File tab's History
text) and one module per panel in :mod:`.panels` (``header``, ``kick_table``, ``element``,
``walk_steps``, ``plots``, ``figure6``, ``check``, ``simulate``, ``robustness``, ``compare``,
``files``, ``export``), each with its GUI handles in a frozen dataclass. A walk-kick file's play
from standing is :mod:`server.walk_preview` (compute only, below the session).
"""

from .common import (
    BEFOREUNLOAD_SCRIPT,
    KICK_PATH_PREFIX,
    UNSAVED_CHECK,
    UNSAVED_TEXT,
    kick_from_path,
)
from .common import PAGE_SCRIPT as EDITOR_SCRIPT
from .context import EditorContext
from .live import LIVE_KEYS_SCRIPT
from .panels.plots import PLOT_CURSOR_SCRIPT
from .tab import EditorTab, install

PAGE_SCRIPT = EDITOR_SCRIPT + LIVE_KEYS_SCRIPT + PLOT_CURSOR_SCRIPT
"""Everything the designer adds to viser's page: the editor's scripts, the Live tab's keys and
the plots' time cursor."""

__all__ = [
    "BEFOREUNLOAD_SCRIPT",
    "KICK_PATH_PREFIX",
    "PAGE_SCRIPT",
    "UNSAVED_CHECK",
    "UNSAVED_TEXT",
    "EditorContext",
    "EditorTab",
    "install",
    "kick_from_path",
]
