"""server.store.library: revisions, If-Match checks, strict names, links refused."""

from __future__ import annotations

import os
import stat
import threading
from pathlib import Path

import pytest

from designer.kick.io import dump_kick, parse_kick
from server.store import (
    BadNameError,
    ConflictError,
    KickStore,
    NotFoundError,
    PreconditionRequiredError,
    revision_of,
)

from ...conftest import KICKS
from .conftest import longer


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
    (entry,) = store.history.entries("darwin_op", "new_one")
    assert parse_kick(store.history.read("darwin_op", "new_one", entry.id)) == kick
    # recreating after a delete with the old revision is a conflict (someone deleted it)
    with pytest.raises(ConflictError):
        store.put(kick, rev)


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
    assert len(store.history.entries("darwin_op", "front_right")) == 1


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
