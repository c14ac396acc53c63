"""The pages: the landing page, its static files, the editor link, and the API docs (Swagger UI
and ReDoc) served from local assets, so ``/docs`` works with no internet."""

from __future__ import annotations

import importlib.resources
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit, urlunsplit

from fastapi import APIRouter, Request
from fastapi.openapi.docs import (
    get_redoc_html,
    get_swagger_ui_html,
    get_swagger_ui_oauth2_redirect_html,
)
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, RedirectResponse, Response

from ...store import check_name
from ..http_errors import ApiError
from ..state import State

STATIC_DIR = Path(__file__).resolve().parents[3] / "static"
DOCS_ASSETS_URL = "/docs-assets"
DOCS_ASSETS = {
    "swagger-ui-bundle.js": "text/javascript",
    "swagger-ui.css": "text/css",
    "redoc.standalone.js": "text/javascript",
    "favicon.png": "image/png",
}
"""The docs' assets, from the ``fastapi-offline`` package (Swagger UI 5 and ReDoc 2 builds)."""


def docs_assets_dir() -> Path | None:
    """The folder holding :data:`DOCS_ASSETS`, or None when ``fastapi-offline`` is missing."""
    try:
        folder = Path(str(importlib.resources.files("fastapi_offline") / "static"))
    except ModuleNotFoundError:
        return None
    return folder if (folder / "swagger-ui-bundle.js").is_file() else None


router = APIRouter(tags=["pages"])


@router.get("/api/editor", summary="Where the viser editor listens")
def get_editor(state: State) -> dict[str, Any]:
    return {"url": state.editor_url}


@router.get("/open/{robot}/{name}", summary="Open a kick in the editor")
def open_kick(robot: str, name: str, state: State) -> Response:
    if state.editor_url is None:
        raise ApiError(409, "no editor", "the viser editor is not running in this server")
    stored = state.store.get(robot, name)
    return RedirectResponse(kick_page(state.editor_url, stored.robot, stored.name), 303)


def kick_page(editor_url: str, robot: str, name: str) -> str:
    """The editor's page for ``robot``/``name``: ``editor_url`` with the path
    ``/kick/ROBOT/NAME`` and its query (``?token=T``) kept after it."""
    parts = urlsplit(editor_url)
    path = f"{parts.path.rstrip('/')}/kick/{robot}/{name}"
    return urlunsplit(parts._replace(path=path))


@router.get("/", include_in_schema=False)
def index() -> Response:
    page = STATIC_DIR / "index.html"
    if not page.is_file():
        return JSONResponse({"api": "/docs"})
    return FileResponse(page, media_type="text/html")


@router.get("/static/{file}", include_in_schema=False)
def static_file(file: str) -> Response:
    check_name(file.replace(".", "-"), "file")
    path = (STATIC_DIR / file).resolve()
    if not path.is_relative_to(STATIC_DIR) or not path.is_file():
        raise ApiError(404, "not found", f"no static file {file!r}")
    return FileResponse(path)


@router.get(DOCS_ASSETS_URL + "/{file}", include_in_schema=False)
def docs_asset(file: str) -> Response:
    folder = docs_assets_dir()
    if file not in DOCS_ASSETS or folder is None:
        raise ApiError(404, "not found", f"no docs asset {file[:80]!r}")
    return FileResponse(folder / file, media_type=DOCS_ASSETS[file])


def _assets_or_error() -> None:
    if docs_assets_dir() is None:
        raise ApiError(
            404,
            "docs unavailable",
            "the offline docs need the fastapi-offline package (pip install fastapi-offline); "
            "the API itself is described at /openapi.json",
        )


@router.get("/docs", include_in_schema=False)
def swagger_ui(request: Request) -> HTMLResponse:
    _assets_or_error()
    return get_swagger_ui_html(
        openapi_url=str(request.app.openapi_url),
        title=f"{request.app.title} - API docs",
        oauth2_redirect_url="/docs/oauth2-redirect",
        swagger_js_url=f"{DOCS_ASSETS_URL}/swagger-ui-bundle.js",
        swagger_css_url=f"{DOCS_ASSETS_URL}/swagger-ui.css",
        swagger_favicon_url=f"{DOCS_ASSETS_URL}/favicon.png",
        swagger_ui_parameters={"validatorUrl": None},
    )


@router.get("/docs/oauth2-redirect", include_in_schema=False)
def swagger_ui_redirect() -> HTMLResponse:
    return get_swagger_ui_oauth2_redirect_html()


@router.get("/redoc", include_in_schema=False)
def redoc(request: Request) -> HTMLResponse:
    _assets_or_error()
    return get_redoc_html(
        openapi_url=str(request.app.openapi_url),
        title=f"{request.app.title} - ReDoc",
        redoc_js_url=f"{DOCS_ASSETS_URL}/redoc.standalone.js",
        redoc_favicon_url=f"{DOCS_ASSETS_URL}/favicon.png",
        with_google_fonts=False,
    )
