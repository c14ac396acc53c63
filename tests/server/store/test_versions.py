"""server.store.versions: the kept versions of each kick and how each was made."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from designer.kick.io import dump_kick, parse_kick
from server.store import (
    HISTORY_KEEP,
    BadNameError,
    KickStore,
    revision_of,
)

from .conftest import longer


def test_history_is_bounded_newest_first(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    rev = base.revision
    durations = [round(0.5 + 0.01 * i, 2) for i in range(HISTORY_KEEP + 5)]
    for d in durations:
        rev, _ = store.put(longer(base.kick, d), rev)
    entries = store.history.entries("darwin_op", "front_right")
    assert len(entries) == HISTORY_KEEP + 1  # the newest HISTORY_KEEP and the first
    newest = parse_kick(store.history.read("darwin_op", "front_right", entries[0].id))
    assert newest.elements[0].duration == durations[-2]  # the version replaced last
    oldest_recent = parse_kick(store.history.read("darwin_op", "front_right", entries[-2].id))
    assert oldest_recent.elements[0].duration == durations[-2 - HISTORY_KEEP + 1]
    assert [e.saved for e in entries] == sorted((e.saved for e in entries), reverse=True)
    assert [e.first for e in entries] == [False] * HISTORY_KEEP + [True]


def test_repeated_saves_keep_the_first_version_restorable(store: KickStore) -> None:
    original = store.get("darwin_op", "front_right")
    rev = original.revision
    for i in range(25):
        rev, _ = store.put(longer(original.kick, round(0.5 + 0.01 * i, 2)), rev)
    entries = store.history.entries("darwin_op", "front_right")
    first = entries[-1]
    assert first.first and first.revision == original.revision
    assert store.history.read("darwin_op", "front_right", first.id) == original.data
    # restoring it is a save of its bytes, which keeps it (and the first) in the history
    restored = parse_kick(store.history.read("darwin_op", "front_right", first.id))
    rev, _ = store.put(restored, rev, "restore")
    assert store.get("darwin_op", "front_right").data == original.data
    assert rev == original.revision
    after = store.history.entries("darwin_op", "front_right")
    assert len(after) == HISTORY_KEEP + 1 and after[-1].id == first.id


def test_bad_history_entry_ids(store: KickStore) -> None:
    for entry in ("../front_right", "x", "20260101T000000.000000Z-../../a"):
        with pytest.raises(BadNameError):
            store.history.read("darwin_op", "front_right", entry)


def test_history_folder_link_is_not_followed(store: KickStore, tmp_path: Path) -> None:
    from server.store import UnsafeFileError

    outside = tmp_path / "outside"
    outside.mkdir()
    (store.root / ".history" / "darwin_op").mkdir(parents=True, exist_ok=True)
    (store.root / ".history" / "darwin_op" / "front_right").symlink_to(outside)
    stored = store.get("darwin_op", "front_right")
    with pytest.raises(UnsafeFileError):
        store.put(longer(stored.kick, 0.9), stored.revision)
    assert list(outside.iterdir()) == []
    assert store.get("darwin_op", "front_right").data == stored.data


def test_history_lists_the_action_that_made_each_version(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    rev, _ = store.put(longer(base.kick, 0.7), base.revision, "save after retarget from nao")
    rev, _ = store.put(longer(base.kick, 0.8), rev, "save")
    newest, oldest = store.history.entries("darwin_op", "front_right")
    # the version saved with the retarget note, replaced by the last save
    assert newest.action == "save after retarget from nao"
    assert newest.created is not None and newest.created <= newest.saved
    assert newest.to_json()["action"] == "save after retarget from nao"
    # the shipped file was never saved through the store: listed, without an action
    assert oldest.revision == base.revision
    assert oldest.action is None and oldest.created is None
    # the log keeps only revisions still stored, and is no history entry itself
    log = store.root / ".history" / "darwin_op" / "front_right" / "actions.json"
    assert set(json.loads(log.read_text())) == {rev, newest.revision}


def test_an_unreadable_action_log_loses_the_notes_never_the_history(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    rev, _ = store.put(longer(base.kick, 0.7), base.revision, "save")
    log = store.root / ".history" / "darwin_op" / "front_right" / "actions.json"
    log.write_text("[not json")
    store.put(longer(base.kick, 0.8), rev, "save as after upload of x.json")
    entries = store.history.entries("darwin_op", "front_right")
    assert len(entries) == 2 and entries[0].action is None  # its note was lost with the log
    assert json.loads(log.read_text())[revision_of(dump_kick(longer(base.kick, 0.8)).encode())]
