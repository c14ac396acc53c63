"""server/web_bench.py: the validation endpoint's throughput beside its one-client baseline."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from server import web_bench
from server.app import start

from ..conftest import KICKS


def test_the_throughput_is_given_over_one_client_of_the_same_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(web_bench, "LOAD_S", 0.5)
    shutil.copytree(KICKS, tmp_path / "kicks")
    d = start(port=0, viser_port=0, kicks_dir=tmp_path / "kicks", full_lighting=False)
    try:
        body = (tmp_path / "kicks" / "darwin_op" / "front_right.json").read_bytes()
        out = web_bench._validate_figures(d.url, body)
    finally:
        d.stop()
    assert out["validate_clients"] == web_bench.CLIENTS and out["validate_errors"] == 0
    assert out["validate_rps"] > 0 and out["validate_rps_one_client"] > 0
    ratio = out["validate_rps"] / out["validate_rps_one_client"]
    assert out["validate_rps_over_one_client"] == pytest.approx(ratio)
