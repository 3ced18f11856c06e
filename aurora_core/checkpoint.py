"""Checkpoints: the whole run state in one file, written atomically, with a checksum.

The file is ``checkpoint.msgpack`` in the run directory. It holds the SHA-256 of the
payload (32 bytes), then the payload. The payload is flax's msgpack serialization of
a state dict with these parts:
- ``state``: the RunState pytree (the container, l inside it, the encoder's
  parameters and standardisation statistics, the PRNG key, the iteration and the
  evaluation count);
- ``pending``: the add and invalid counts since the last record;
- ``config``: the run's resolved configuration.

The encoder schedule's position follows from the iteration. The loggers' positions
are the iteration too: a resumed run drops every metrics line past it, and tells
TensorBoard to purge the steps past it.

flax serialization is already a dependency, keeps every array's dtype and shape
exactly, and reads back without pickle, so a checkpoint from an untrusted source
cannot run code. A template of the right structure is rebuilt from the
configuration to restore into.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from aurora_core import rundir
from aurora_core.errors import ConfigError

CHECKPOINT = "checkpoint.msgpack"
FORMAT = 1
_DIGEST = 32


def checkpoint_path(run_dir: Path) -> Path:
    return Path(run_dir) / CHECKPOINT


def save(run_dir: Path, state: Any, pending: dict[str, int], config: dict[str, Any]) -> None:
    """Write the checkpoint atomically: a kill mid-write leaves the previous one intact."""
    from flax import serialization

    payload = serialization.msgpack_serialize({
        "format": FORMAT,
        "state": serialization.to_state_dict(state),
        "pending": dict(pending),
        "config": config,
    })
    digest = hashlib.sha256(payload).digest()
    rundir.replace_atomically(checkpoint_path(run_dir), lambda handle: handle.write(digest + payload))


def load(run_dir: Path) -> dict[str, Any]:
    """The checkpoint's parts, state as a state dict; ConfigError naming the file if it is
    missing, truncated or corrupt."""
    from flax import serialization

    path = checkpoint_path(run_dir)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(
            f"{str(Path(run_dir))!r} has no {CHECKPOINT}, so it cannot be resumed (a run writes one "
            "every --checkpoint-every iterations, at the end and when stopped)"
        ) from None
    digest, payload = data[:_DIGEST], data[_DIGEST:]
    if len(data) <= _DIGEST or hashlib.sha256(payload).digest() != digest:
        raise ConfigError(
            f"checkpoint {str(path)!r} is corrupt or truncated (its checksum does not match); "
            "it cannot be resumed from"
        )
    try:
        content = serialization.msgpack_restore(payload)
    except Exception as error:
        raise ConfigError(f"checkpoint {str(path)!r} cannot be read: {error}") from None
    if not isinstance(content, dict) or content.get("format") != FORMAT:
        raise ConfigError(f"checkpoint {str(path)!r} has an unknown format; expected format {FORMAT}")
    return content


def restore_state(template: Any, state_dict: dict[str, Any], path: Path) -> Any:
    """``state_dict`` restored into the structure of ``template``."""
    from flax import serialization

    try:
        return serialization.from_state_dict(template, state_dict)
    except Exception as error:
        raise ConfigError(
            f"checkpoint {str(path)!r} does not fit this run's components: {error}"
        ) from None
