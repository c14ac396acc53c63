"""Schemathesis against the app's own OpenAPI document, in-process: no request gets a 5xx.

Bounded (a few dozen examples per operation) so it runs in seconds; the kick store is a copy.
Besides the generated cases, every operation with a body gets the hostile ones of issue 8:
JSON nested 10 000 deep (and ~1000 deep inside a field), a 5000-digit number, foreign content
types and a foreign ``Host``.
"""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error

from server.http.api import create_app

from ...conftest import KICKS

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)

_TMP = Path(tempfile.mkdtemp(prefix="kick-fuzz-"))
shutil.copytree(KICKS, _TMP / "kicks")
# schemathesis's in-process client sends Host: testserver: the app is told it listens there
APP = create_app(
    _TMP / "kicks",
    editor_url="http://127.0.0.1:1/",
    allowed_hosts=["testserver"],
)
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)
BODY_OPERATIONS = [
    ("/api/validate", "POST"),
    ("/api/generate", "POST"),
    ("/api/simulate", "POST"),
    ("/api/kicks/{robot}/{name}", "PUT"),
]
FRONT_RIGHT = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())


def assert_json_error(response: Any) -> dict[str, Any]:
    content_type = response.headers.get("content-type") or response.headers.get("Content-Type")
    if isinstance(content_type, list):
        content_type = content_type[0]
    assert str(content_type).startswith("application/json"), response.text
    body: dict[str, Any] = response.json()
    assert body["detail"]
    assert str(_TMP) not in response.text
    return body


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
        assert_json_error(response)


def _deep_in_field(depth: int) -> bytes:
    doc = json.dumps(FRONT_RIGHT)
    return (doc[:-1] + ', "description": ' + "[" * depth + "]" * depth + "}").encode()


def _huge_number(digits: int) -> bytes:
    doc = json.loads(json.dumps(FRONT_RIGHT))
    doc["elements"][0]["duration"] = "BIG"
    return json.dumps(doc).replace('"BIG"', "1" * digits).encode()


HOSTILE = {
    "nested 10000 deep": b"[" * 10_000 + b"]" * 10_000,
    "nested 1000 deep in a field": _deep_in_field(1000),
    "5000-digit number": _huge_number(5000),
}


def _case(path: str, method: str, **kwargs: Any) -> schemathesis.Case:
    op = schema[path][method]
    params = {"robot": "darwin_op", "name": "front_right"} if "{robot}" in path else {}
    return op.Case(path_parameters=params, **kwargs)


def _call(path: str, method: str, what: str) -> Any:
    case = _case(path, method, media_type="application/json", body={})
    return case.call(data=HOSTILE[what])


@pytest.mark.parametrize(
    "what",
    [
        "nested 10000 deep",
        "nested 1000 deep in a field",
        "5000-digit number",
    ],
)
@pytest.mark.parametrize(("path", "method"), BODY_OPERATIONS)
def test_hostile_bodies_get_4xx(path: str, method: str, what: str) -> None:
    response = _call(path, method, what)
    assert len(response.content) < 20_000
    if path == "/api/validate" and response.status_code == 200:
        assert response.json()["valid"] is False
        return
    assert 400 <= response.status_code < 500, response.text
    assert_json_error(response)


@pytest.mark.parametrize("what", sorted(HOSTILE))
@pytest.mark.parametrize(("path", "method"), BODY_OPERATIONS)
def test_hostile_bodies_name_the_rule(path: str, method: str, what: str) -> None:
    response = _call(path, method, what)
    if path == "/api/validate":  # validation reports an unreadable file as invalid
        assert response.status_code == 200, response.text
        problems = response.json()["errors"]
    else:
        assert response.status_code == 422, response.text
        problems = assert_json_error(response)["problems"]
    assert problems, response.text
    text = " ".join(p["path"] + " " + p["message"] for p in problems).lower()
    words = ("digit",) if "digit" in what else ("deep", "depth", "nest")
    assert any(w in text for w in words), text


@pytest.mark.parametrize(
    "media_type", ["text/plain", "application/x-www-form-urlencoded", "multipart/form-data"]
)
@pytest.mark.parametrize(("path", "method"), BODY_OPERATIONS)
def test_foreign_content_types_get_415(path: str, method: str, media_type: str) -> None:
    body = {"file": "x"} if media_type != "text/plain" else json.dumps(FRONT_RIGHT)
    response = _case(path, method, media_type=media_type, body=body).call()
    assert response.status_code == 415, response.text
    assert_json_error(response)


@pytest.mark.parametrize(
    ("path", "method"), [*BODY_OPERATIONS, ("/api/kicks", "GET"), ("/api/robots", "GET")]
)
def test_foreign_host_gets_400(path: str, method: str) -> None:
    kwargs: dict[str, Any] = {"headers": {"Host": "attacker.example"}}
    if method != "GET":
        kwargs |= {"media_type": "application/json", "body": FRONT_RIGHT}
    response = _case(path, method, **kwargs).call()
    assert response.status_code == 400, response.text
    assert "attacker.example" in assert_json_error(response)["detail"]
