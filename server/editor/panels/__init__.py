"""The editor's panels, one module each; every panel's GUI handles sit in one frozen dataclass
made in the panel's ``__init__``.

``header`` (status line, message, Undo/Redo/Save), ``kick_table`` (kick fields, element table
and element operations), ``element`` (the selected element's fields), ``plots``, ``check``
(validation), ``simulate`` (simulation, trials, robustness; its markdown of the results is
:mod:`server.editor.sim_markdown`) and ``files`` (open, save, upload,
mirror, retarget, history). The Live tab (a robot walking in MuJoCo, issue 10) is its own
module beside the package, :mod:`server.editor.live`.

May import: :mod:`designer`, the server's top modules, ``server.editor``'s own modules
(``contract``, ``common``, ``inputs``, ``markdown``, ``sim_markdown``, ``history``, ``background``,
``session``, ``scene``) — never :mod:`server.editor.tab` nor another panel: a panel talks to its
tab through :class:`server.editor.contract.TabApi` only (``tests/test_architecture.py``).
"""
