"""Schemathesis against the app's own OpenAPI document, in-process: no request gets a 5xx.

Bounded (a few dozen examples per operation) so it runs in seconds; the kick store is a copy.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error

from server.api import create_app

from .conftest import KICKS

_TMP = Path(tempfile.mkdtemp(prefix="kick-fuzz-"))
shutil.copytree(KICKS, _TMP / "kicks")
APP = create_app(_TMP / "kicks", editor_url="http://127.0.0.1:1/", open_in_editor=lambda r, n: None)
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)


@schema.parametrize()
@settings(
    max_examples=25,
    deadline=None,
    derandomize=True,
    suppress_health_check=list(HealthCheck),
    database=None,
)
def test_no_server_errors(case: schemathesis.Case) -> None:
    response = case.call()
    case.validate_response(response, checks=[not_a_server_error])
    assert response.status_code < 500, f"{case.method} {case.formatted_path}: {response.text}"
    if response.status_code >= 400:
        content_type: Any = response.headers.get("content-type") or response.headers.get(
            "Content-Type"
        )
        if isinstance(content_type, list):
            content_type = content_type[0]
        assert str(content_type).startswith("application/json"), response.text
        assert response.json()["detail"]
