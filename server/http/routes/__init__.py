"""The API's routers, one module per tag: robots, kicks, compute, pages (and the offline docs).

May import: :mod:`designer`, the server's top modules and ``server.http``'s own (``state``,
``http_errors``, ``serialize``, ``downloads``, ``body_limit``); not ``server.editor``.
"""
