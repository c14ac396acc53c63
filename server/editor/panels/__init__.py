"""The editor's panels, one module each; every panel's GUI handles sit in one frozen dataclass
made in the panel's ``__init__``.

``header`` (status line, message, Undo/Redo/Save), ``kick_table`` (kick fields, element table
and element operations), ``element`` (the selected element's fields), ``plots``, ``check``
(validation), ``simulate`` (simulation, trials, robustness; its markdown of the results is
:mod:`server.editor.sim_markdown`) and ``files`` (open, save, upload,
mirror, retarget, history). The Live tab (a robot walking in MuJoCo, issue 10) is its own
module beside the package, :mod:`server.editor.live`.
"""
