"""The kick store: revisions, If-Match checks, history, strict names."""

from __future__ import annotations

import json
import os
import shutil
import stat
import threading
from pathlib import Path

import pytest

from designer.kick.io import Kick, dump_kick, parse_kick
from server.store import (
    HISTORY_KEEP,
    BadNameError,
    ConflictError,
    KickStore,
    NotFoundError,
    PreconditionRequiredError,
    revision_of,
)

from ..conftest import KICKS


@pytest.fixture
def store(tmp_path: Path) -> KickStore:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return KickStore(tmp_path / "kicks")


def longer(kick: Kick, seconds: float) -> Kick:
    first = kick.elements[0].model_copy(update={"duration": seconds})
    return kick.model_copy(update={"elements": [first, *kick.elements[1:]]})


def test_get_gives_bytes_and_content_hash(store: KickStore) -> None:
    stored = store.get("darwin_op", "front_right")
    assert stored.revision == revision_of(stored.data)
    assert stored.kick.name == "front_right"
    assert stored.data == (KICKS / "darwin_op" / "front_right.json").read_bytes()
    assert "front_right" in store.names("darwin_op")
    assert "darwin_op" in store.robots()


def test_replace_needs_current_revision(store: KickStore) -> None:
    stored = store.get("darwin_op", "front_right")
    edited = longer(stored.kick, 0.9)
    with pytest.raises(PreconditionRequiredError):
        store.put(edited, None)
    with pytest.raises(ConflictError):
        store.put(edited, "0000000000000000")
    assert store.get("darwin_op", "front_right").data == stored.data  # nothing written
    rev, created = store.put(edited, stored.revision)
    assert not created
    now = store.get("darwin_op", "front_right")
    assert now.revision == rev != stored.revision
    assert now.kick.elements[0].duration == 0.9
    assert now.data == dump_kick(edited).encode()
    # the old revision is now stale
    with pytest.raises(ConflictError) as err:
        store.put(longer(stored.kick, 0.8), stored.revision)
    assert err.value.current == rev


def test_create_and_delete(store: KickStore) -> None:
    kick = store.get("darwin_op", "front_right").kick.model_copy(update={"name": "new_one"})
    rev, created = store.put(kick, None)
    assert created
    assert store.get("darwin_op", "new_one").revision == rev
    with pytest.raises(PreconditionRequiredError):
        store.delete("darwin_op", "new_one", None)
    with pytest.raises(ConflictError):
        store.delete("darwin_op", "new_one", "ffffffffffffffff")
    store.delete("darwin_op", "new_one", f'"{rev}"')
    with pytest.raises(NotFoundError):
        store.get("darwin_op", "new_one")
    # the deleted version is kept
    (entry,) = store.history("darwin_op", "new_one")
    assert parse_kick(store.read_history("darwin_op", "new_one", entry.id)) == kick
    # recreating after a delete with the old revision is a conflict (someone deleted it)
    with pytest.raises(ConflictError):
        store.put(kick, rev)


def test_history_is_bounded_newest_first(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    rev = base.revision
    durations = [round(0.5 + 0.01 * i, 2) for i in range(HISTORY_KEEP + 5)]
    for d in durations:
        rev, _ = store.put(longer(base.kick, d), rev)
    entries = store.history("darwin_op", "front_right")
    assert len(entries) == HISTORY_KEEP + 1  # the newest HISTORY_KEEP and the first
    newest = parse_kick(store.read_history("darwin_op", "front_right", entries[0].id))
    assert newest.elements[0].duration == durations[-2]  # the version replaced last
    oldest_recent = parse_kick(store.read_history("darwin_op", "front_right", entries[-2].id))
    assert oldest_recent.elements[0].duration == durations[-2 - HISTORY_KEEP + 1]
    assert [e.saved for e in entries] == sorted((e.saved for e in entries), reverse=True)
    assert [e.first for e in entries] == [False] * HISTORY_KEEP + [True]


def test_repeated_saves_keep_the_first_version_restorable(store: KickStore) -> None:
    original = store.get("darwin_op", "front_right")
    rev = original.revision
    for i in range(25):
        rev, _ = store.put(longer(original.kick, round(0.5 + 0.01 * i, 2)), rev)
    entries = store.history("darwin_op", "front_right")
    first = entries[-1]
    assert first.first and first.revision == original.revision
    assert store.read_history("darwin_op", "front_right", first.id) == original.data
    # restoring it is a save of its bytes, which keeps it (and the first) in the history
    restored = parse_kick(store.read_history("darwin_op", "front_right", first.id))
    rev, _ = store.put(restored, rev, "restore")
    assert store.get("darwin_op", "front_right").data == original.data
    assert rev == original.revision
    after = store.history("darwin_op", "front_right")
    assert len(after) == HISTORY_KEEP + 1 and after[-1].id == first.id


@pytest.mark.parametrize(
    "robot,name",
    [
        ("..", "front_right"),
        ("darwin_op", ".."),
        ("darwin_op", "../../etc/passwd"),
        ("/etc", "passwd"),
        ("darwin_op", "a/b"),
        ("darwin_op", "Front"),
        ("darwin_op", "fr\u00f6nt"),
        ("darwin_op", "front\n"),
        ("darwin_op", ""),
        ("darwin_op", "a" * 65),
        ("darwin_op", ".history"),
        ("darwin_op", "front right"),
    ],
)
def test_bad_names_never_reach_the_disk(store: KickStore, robot: str, name: str) -> None:
    with pytest.raises(BadNameError):
        store.get(robot, name)
    with pytest.raises(BadNameError):
        store.delete(robot, name, "*")


def test_bad_history_entry_ids(store: KickStore) -> None:
    for entry in ("../front_right", "x", "20260101T000000.000000Z-../../a"):
        with pytest.raises(BadNameError):
            store.read_history("darwin_op", "front_right", entry)


def test_concurrent_writers_with_same_revision_one_wins(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    results: list[str] = []

    def writer(d: float) -> None:
        try:
            store.put(longer(base.kick, d), base.revision)
            results.append("ok")
        except ConflictError:
            results.append("conflict")

    threads = [threading.Thread(target=writer, args=(0.5 + i / 100,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(results) == ["conflict"] * 7 + ["ok"]
    assert len(store.history("darwin_op", "front_right")) == 1


def test_results_are_kept_with_their_revision(store: KickStore) -> None:
    rev = store.get("darwin_op", "front_right").revision
    store.save_result("darwin_op", "front_right", rev, {"distance_m": 1.5})
    doc = store.last_result("darwin_op", "front_right")
    assert doc is not None
    assert doc["revision"] == rev
    assert doc["result"] == {"distance_m": 1.5}
    assert store.last_result("darwin_op", "front_left") is None


# ---------------------------------------------------------------------------- hostile files


def test_store_error_is_a_kick_designer_error() -> None:
    from designer.errors import KickDesignerError
    from server.store import StoreError

    assert issubclass(StoreError, KickDesignerError)


def test_listing_survives_hand_made_trouble(store: KickStore, tmp_path: Path) -> None:
    """A folder named x.json, a FIFO, a 2 GiB sparse file, a link loop, a robot 'folder' that
    is a file: none raises anything but StoreError, each is refused with a relative path."""
    from server.store import InvalidKickError, StoreError

    folder = store.root / "darwin_op"
    (folder / "dir_kick.json").mkdir()
    os.mkfifo(folder / "fifo_kick.json")
    with open(folder / "huge.json", "wb") as f:
        f.truncate(2 * 1024**3)
    (folder / "loop.json").symlink_to("loop.json")
    (folder / "alias.json").symlink_to("front_right.json")
    (store.root / "filebot").write_text("not a folder")
    names = store.names("darwin_op")
    for bad in ("dir_kick", "fifo_kick", "huge", "loop", "alias"):
        assert bad in names
        with pytest.raises(InvalidKickError) as info:
            store.get("darwin_op", bad)
        text = info.value.message + " ".join(p.message for p in info.value.problems)
        assert str(tmp_path) not in text and f"darwin_op/{bad}.json" in text
    with pytest.raises(StoreError) as huge:
        store.get("darwin_op", "huge")
    assert "2147483648 bytes" in str(huge.value.problems)
    assert "filebot" not in store.robots()
    assert store.names("filebot") == []
    with pytest.raises(StoreError):
        store.get("filebot", "front_right")
    assert store.get("darwin_op", "front_right").kick.name == "front_right"


def test_put_through_a_link_is_refused(store: KickStore) -> None:
    from server.store import UnsafeFileError

    folder = store.root / "darwin_op"
    before = (folder / "front_right.json").read_bytes()
    (folder / "alias.json").symlink_to("front_right.json")
    kick = store.get("darwin_op", "front_right").kick.model_copy(
        update={"name": "alias", "description": "overwritten?"}
    )
    with pytest.raises(UnsafeFileError, match="symbolic link"):
        store.put(kick, "*")
    assert (folder / "front_right.json").read_bytes() == before
    assert (folder / "alias.json").is_symlink()
    with pytest.raises(UnsafeFileError):
        store.delete("darwin_op", "alias", "*")


def test_robot_folder_link_and_file_are_refused_for_writes(
    store: KickStore, tmp_path: Path
) -> None:
    from server.store import UnsafeFileError

    outside = tmp_path / "outside"
    outside.mkdir()
    (store.root / "linkbot").symlink_to(outside)
    (store.root / "filebot").write_text("x")
    kick = store.get("darwin_op", "front_right").kick
    for robot in ("linkbot", "filebot"):
        with pytest.raises(UnsafeFileError) as info:
            store.put(kick.model_copy(update={"robot": robot}), None)
        assert str(tmp_path) not in info.value.message
    assert list(outside.iterdir()) == []


def test_lock_file_link_is_refused(store: KickStore, tmp_path: Path) -> None:
    from server.store import UnsafeFileError

    hist = store.root / ".history"
    hist.mkdir(exist_ok=True)
    (hist / ".lock").unlink(missing_ok=True)
    target = tmp_path / "created_outside"
    (hist / ".lock").symlink_to(target)
    stored = store.get("darwin_op", "front_right")
    with pytest.raises(UnsafeFileError, match="lock"):
        store.put(longer(stored.kick, 0.9), stored.revision)
    assert not target.exists()
    assert store.get("darwin_op", "front_right").data == stored.data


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


def test_save_keeps_the_mode_of_the_replaced_file(store: KickStore) -> None:
    path = store.root / "darwin_op" / "front_right.json"
    path.chmod(0o644)
    stored = store.get("darwin_op", "front_right")
    store.put(longer(stored.kick, 0.9), stored.revision)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    old = os.umask(0o022)
    try:
        store.put(stored.kick.model_copy(update={"name": "brand_new"}), None)
    finally:
        os.umask(old)
    assert stat.S_IMODE((store.root / "darwin_op" / "brand_new.json").stat().st_mode) == 0o644


def test_history_lists_the_action_that_made_each_version(store: KickStore) -> None:
    base = store.get("darwin_op", "front_right")
    rev, _ = store.put(longer(base.kick, 0.7), base.revision, "save after retarget from nao")
    rev, _ = store.put(longer(base.kick, 0.8), rev, "save")
    newest, oldest = store.history("darwin_op", "front_right")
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
    entries = store.history("darwin_op", "front_right")
    assert len(entries) == 2 and entries[0].action is None  # its note was lost with the log
    assert json.loads(log.read_text())[revision_of(dump_kick(longer(base.kick, 0.8)).encode())]
