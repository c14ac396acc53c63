"""Exports over HTTP: the stored-kick link and ``POST /api/export``, plain downloads of the same
bytes the CLI writes, in model or robot units, as csv, json, npz or ROS 2 YAML."""

from __future__ import annotations

import io
import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml
from fastapi.testclient import TestClient

from designer import generate, load_kick, load_robot
from designer.tools.export import export_bytes
from server.http.api import create_app

from ...conftest import KICKS
from .test_api import BAD_KICKS, BASE, JSON, assert_error, front_right_bytes

URL = "/api/kicks/darwin_op/front_right/export"


@pytest.fixture
def client(tmp_path: Path) -> Iterator[TestClient]:
    kicks_dir = tmp_path / "kicks"
    shutil.copytree(KICKS, kicks_dir)
    app = create_app(kicks_dir, editor_url="http://127.0.0.1:9999/")
    with TestClient(app, base_url=BASE, headers=JSON) as c:
        yield c


def _expected(fmt: str, units: str, rate: float = 100.0) -> bytes:
    kick = load_kick(KICKS / "darwin_op" / "front_right.json")
    robot = load_robot("darwin_op")
    return export_bytes(kick, generate(kick, robot, rate), fmt, units, robot.joint_map)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("fmt", "units", "media", "filename"),
    [
        ("csv", "robot", "text/csv", "darwin_op_front_right_robot.csv"),
        ("ros2", "robot", "application/yaml", "darwin_op_front_right_robot.yaml"),
        ("ros2", "model", "application/yaml", "darwin_op_front_right.yaml"),
        ("npz", "robot", "application/zip", "darwin_op_front_right_robot.npz"),
    ],
)
def test_post_export_is_a_download_of_the_cli_bytes(
    client: TestClient, fmt: str, units: str, media: str, filename: str
) -> None:
    r = client.post(
        "/api/export", content=front_right_bytes(), params={"format": fmt, "units": units}
    )
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith(media)
    assert r.headers["content-disposition"] == f'attachment; filename="{filename}"'
    assert r.content == _expected(fmt, units)


def test_stored_kick_export_link_in_robot_units(client: TestClient) -> None:
    r = client.get(URL, params={"format": "ros2", "units": "robot", "rate": 50})
    assert r.status_code == 200, r.text
    assert 'filename="darwin_op_front_right_robot.yaml"' in r.headers["content-disposition"]
    assert r.headers["etag"]
    msg = yaml.safe_load(r.text)
    assert msg["joint_names"][:2] == ["HEAD_PAN", "HEAD_TILT"]
    assert r.content == _expected("ros2", "robot", 50.0)
    j = client.get(URL, params={"format": "json", "units": "robot"}).json()
    assert j["joint_units"] == "robot" and j["units"]["q"] == "ticks"
    assert all(isinstance(v, int) for v in j["q_robot"][0])
    # model units stay as they were
    z = client.get(URL, params={"format": "npz"})
    with np.load(io.BytesIO(z.content)) as npz:
        assert "q_rad" in npz.files and "q_robot" not in npz.files


def test_export_refusals_are_clear_json_errors(client: TestClient) -> None:
    body = assert_error(client.post("/api/export", content=b"{}", params={"format": "csv"}), 422)
    assert body["problems"]
    bad = json.loads((BAD_KICKS / "com_outside.json").read_bytes())
    if bad.get("robot") == "darwin_op":
        body = assert_error(client.post("/api/export", content=json.dumps(bad)), 422)
        assert "nothing exported" in body["detail"] and body["problems"]
    r = client.post("/api/export", content=front_right_bytes(), params={"units": "ticks"})
    assert_error(r, 422)
    r = client.post("/api/export", content=front_right_bytes(), params={"format": "xls"})
    assert_error(r, 422)
    r = client.post("/api/export", content=front_right_bytes(), params={"rate": 1e6})
    assert_error(r, 422)
