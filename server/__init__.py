"""kick-designer web server (FastAPI + viser editor), on top of the :mod:`designer` library.

Packages: :mod:`server.http` (the FastAPI app and its routes), :mod:`server.guard` (who may
reach the viser editor), :mod:`server.editor` (the viser editor). At the top: ``app`` (runs
both), and what they share — ``jobs`` (compute slots), ``store`` (the kick library on disk),
``simulation`` (compute only), ``walk_preview``, ``viser_adapter`` (every use of viser's and
mjviser's internals), ``memory``, ``screenshot``, ``web_bench``.

May import: :mod:`designer` and the modules at this package's top; ``app`` imports the three
packages, ``editor`` may import ``http.downloads``, ``http`` may import ``guard``; no package
imports ``app`` (``tests/test_architecture.py`` fails on any cycle).
"""
