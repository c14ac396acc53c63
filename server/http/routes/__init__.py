"""The API's routers, one module per tag: robots, kicks, compute, pages (and the offline docs)."""
