"""The store's tests' fixture: a store on a copy of the shipped kicks."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from designer.kick.io import Kick
from server.store import KickStore

from ...conftest import KICKS


@pytest.fixture
def store(tmp_path: Path) -> KickStore:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return KickStore(tmp_path / "kicks")


def longer(kick: Kick, seconds: float) -> Kick:
    first = kick.elements[0].model_copy(update={"duration": seconds})
    return kick.model_copy(update={"elements": [first, *kick.elements[1:]]})
