"""server.store.results: the last figures of a kick, kept with their revision."""

from __future__ import annotations

from server.store import (
    KickStore,
)


def test_results_are_kept_with_their_revision(store: KickStore) -> None:
    rev = store.get("darwin_op", "front_right").revision
    store.results.save("darwin_op", "front_right", rev, {"distance_m": 1.5})
    doc = store.results.last("darwin_op", "front_right")
    assert doc is not None
    assert doc["revision"] == rev
    assert doc["result"] == {"distance_m": 1.5}
    assert store.results.last("darwin_op", "front_left") is None


# ---------------------------------------------------------------------------- hostile files
