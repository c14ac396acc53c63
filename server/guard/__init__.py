"""What stands before the viser editor: :mod:`.viser_guard` (viser's page with a nonce, the
WebSocket Origin and token checks, the per-tab limits) and :mod:`.addresses` (the addresses
and token the server is reached at).

May import ``designer``, the standard library, viser and :mod:`server.viser_adapter` (every use
of viser's internals); never :mod:`server.http`, :mod:`server.editor` or :mod:`server.app`.
"""
