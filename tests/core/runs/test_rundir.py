"""Writes into a run directory that fail part-way (a full disk) leave nothing half-written."""

import errno
import json
import os

import pytest

from aurora_core.errors import ConfigError
from aurora_core.runs import rundir


def failing_after(limit):
    """os.write that writes ``limit`` bytes in all, then fails as a full disk does."""
    real, written = os.write, [0]

    def write(descriptor, data):
        room = limit - written[0]
        if room <= 0:
            raise OSError(errno.ENOSPC, "No space left on device")
        count = real(descriptor, bytes(data[:room]))
        written[0] += count
        return count

    return write


def test_a_line_that_fails_half_way_is_taken_back_and_the_error_names_the_file(tmp_path, monkeypatch):
    rundir.append_metrics(tmp_path, {"iteration": 0})
    monkeypatch.setattr(os, "write", failing_after(5))
    with pytest.raises(OSError, match=r"No space left on device: '.*metrics.jsonl'") as raised:
        rundir.append_metrics(tmp_path, {"iteration": 5, "archive_size": 123})
    assert raised.value.errno == errno.ENOSPC
    monkeypatch.undo()
    assert (tmp_path / "metrics.jsonl").read_text() == json.dumps({"iteration": 0}) + "\n"
    rundir.append_metrics(tmp_path, {"iteration": 5})
    assert [r["iteration"] for r in rundir.read_metrics(tmp_path)] == [0, 5]


def test_a_file_replaced_atomically_keeps_the_old_one_and_no_partial_file_when_the_write_fails(tmp_path):
    target = tmp_path / "checkpoint.msgpack"
    rundir.replace_atomically(target, lambda handle: handle.write(b"old"))

    def full_disk(handle):
        handle.write(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError, match=r"No space left on device: '.*checkpoint.msgpack'"):
        rundir.replace_atomically(target, full_disk)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.msgpack"]


def test_a_truncated_archive_beside_a_checkpoint_says_the_run_can_be_resumed(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / rundir.ARCHIVE).write_bytes(b"PK\x03\x04 cut short")
    with pytest.raises(ConfigError) as raised:
        rundir.read_archive(run)
    assert "is corrupt or truncated" in str(raised.value) and "--resume" not in str(raised.value)
    (run / rundir.CHECKPOINT).write_bytes(b"a checkpoint")
    with pytest.raises(ConfigError) as raised:
        rundir.read_archive(run)
    assert str(raised.value).endswith(
        f"the run has a checkpoint: `aurora run --resume {str(run)!r}` writes the archive again"
    )


def test_a_folder_that_is_no_run_is_named_as_such_not_by_a_missing_file(tmp_path):
    with pytest.raises(ConfigError, match=r"is not a run directory: it has neither config.json nor archive.npz"):
        rundir.read_config(tmp_path)
    with pytest.raises(ConfigError, match=r"^'.*absent' does not exist$"):
        rundir.read_config(tmp_path / "absent")
    (tmp_path / rundir.ARCHIVE).write_bytes(b"")
    with pytest.raises(ConfigError, match=r"config.json' does not exist$"):
        rundir.read_config(tmp_path)
