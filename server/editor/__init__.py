"""The viser editor: one :class:`~.tab.EditorTab` per browser tab, built in ``on_client_connect``
(:func:`.tab.install`).

The package holds one module per part of a tab: :mod:`.tab` (the wiring: session, scene, lock,
refresh, the events between panels, and ``PAGE_SCRIPT``), :mod:`.contract`
(:class:`~.contract.TabApi`, all a panel may use of its tab: no panel imports the tab or another
panel), :mod:`.session` (a tab's copy of the kick, undo/redo), :mod:`.scene` (the robot, markers
and field in viser), :mod:`.meshes` (the robots' mesh sets and the view model),
:mod:`.mesh_prepare` (building a set: ``kick-designer meshes prepare``), :mod:`.markdown` (text
from elsewhere shown literally), :mod:`.player` (the timeline and playback), :mod:`.background`
(a panel's worker thread), :mod:`.context` (what all tabs share), :mod:`.common` (labels, the
page's script), :mod:`.history` (the File tab's History text) and one module per panel in
:mod:`.panels` (``header``, ``kick_table``, ``element``, ``walk_steps``, ``plots``, ``figure6``,
``check``, ``simulate``, ``robustness``, ``compare``, ``files``, ``export``), each with its GUI
handles in a frozen dataclass.

May import ``designer``, viser and mjviser, the server's top modules (:mod:`server.store`,
:mod:`server.jobs`, :mod:`server.simulation`, :mod:`server.memory`,
:mod:`server.viser_adapter`, :mod:`server.walk_preview`: a walk-kick file's play from standing,
compute only, below the session) and :mod:`server.http.downloads` (the Export panel downloads
what the API does); never :mod:`server.app`. This ``__init__`` imports nothing, so that
``kick-designer meshes`` loads :mod:`.meshes` without viser.
"""
