"""The FastAPI side of the server: :mod:`.api` (the app: routers, handlers, middleware),
:mod:`.routes` (one router per tag), :mod:`.middleware` (Host, token, Origin and Content-Type
checks), :mod:`.body_limit` (the request body limit), :mod:`.http_errors` (error bodies and
handlers), :mod:`.serialize` (kicks and robots as JSON), :mod:`.downloads` (export downloads),
:mod:`.state` (what the routers share: the store, the robots, the job limiter) and
:mod:`.http_protocol` (uvicorn's header deadline).

May import ``designer``, the server's top modules (:mod:`server.jobs`, :mod:`server.store`,
:mod:`server.simulation`) and :mod:`server.guard` (the token check); never
:mod:`server.editor` or :mod:`server.app`.
"""
