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

import dataclasses
import hashlib
import json
from pathlib import Path
from typing import Any

from aurora_core.errors import ConfigError, setting
from aurora_core.runs import rundir

FORMAT = 1
_DIGEST = 32


def checkpoint_path(run_dir: Path) -> Path:
    return Path(run_dir) / rundir.CHECKPOINT


def save(run_dir: Path, state: Any, pending: dict[str, int], config: dict[str, Any]) -> None:
    """Write the checkpoint atomically: a kill mid-write leaves the previous one intact."""
    from flax import serialization

    payload = serialization.msgpack_serialize(
        {
            "format": FORMAT,
            "state": serialization.to_state_dict(state),
            "pending": dict(pending),
            "config": json.loads(json.dumps(config)),  # tuples as lists: msgpack takes no tuples
        }
    )
    digest = hashlib.sha256(payload).digest()
    rundir.replace_atomically(checkpoint_path(run_dir), lambda handle: handle.write(digest + payload))


@dataclasses.dataclass(frozen=True)
class Checkpoint:
    """A run's checkpoint as read: its state as a state dict (``restore`` puts it into
    a run's structure), the counts pending since the last record, the resolved
    configuration as stored, and the file it was read from."""

    state: dict[str, Any]
    pending: dict[str, int]
    config: dict[str, Any]
    path: Path

    @property
    def iteration(self) -> int:
        """The iterations the checkpointed run had completed."""
        return int(self.state["iteration"])

    def restore(self, template: Any) -> Any:
        """The state restored into ``template``'s structure (``restore_state``)."""
        return restore_state(template, self.state, self.path)


def load(run_dir: Path) -> Checkpoint:
    """The run directory's checkpoint; ConfigError naming the file if it is missing,
    truncated or corrupt."""
    from flax import serialization

    path = checkpoint_path(run_dir)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(
            f"{str(Path(run_dir))!r} has no {rundir.CHECKPOINT}, so it cannot be resumed (a run writes one "
            f"every {setting('checkpoint_every')} iterations, at the end and when stopped)"
        ) from None
    digest, payload = data[:_DIGEST], data[_DIGEST:]
    if len(data) <= _DIGEST or hashlib.sha256(payload).digest() != digest:
        raise ConfigError(
            f"checkpoint {str(path)!r} is corrupt or truncated (its checksum does not match); it cannot be resumed from"
        )
    try:
        content = serialization.msgpack_restore(payload)
    except Exception as error:
        raise ConfigError(f"checkpoint {str(path)!r} cannot be read: {error}") from None
    if not isinstance(content, dict) or content.get("format") != FORMAT:
        raise ConfigError(f"checkpoint {str(path)!r} has an unknown format; expected format {FORMAT}")
    pending = {name: int(count) for name, count in dict(content.get("pending") or {}).items()}
    return Checkpoint(content["state"], pending, content["config"], path)


def restore_state(template: Any, state_dict: dict[str, Any], path: Path) -> Any:
    """``state_dict`` restored into the structure of ``template``: the same tree, and
    each array of the template's dtype and trailing shape (a container's capacity, the
    leading axis, may have grown)."""
    import jax
    import numpy as np
    from flax import serialization

    def misfit(reason: str) -> ConfigError:
        return ConfigError(f"checkpoint {str(path)!r} does not fit this run's components: {reason}")

    try:
        restored = serialization.from_state_dict(template, state_dict)
    except Exception as error:
        raise misfit(str(error)) from None
    if jax.tree.structure(restored) != jax.tree.structure(template):
        raise misfit("its state has another structure")

    def fitted(expected, value):
        value = stored = np.asarray(value)
        if value.ndim == len(expected.shape) and 0 in expected.shape[1:]:
            # An axis this run keeps empty that an older one filled: the members'
            # observations, which aurora 0.2 stored for descriptors that never read them.
            value = value[(slice(None), *(slice(0, 0) if n == 0 else slice(None) for n in expected.shape[1:]))]
        if (
            value.dtype != np.dtype(expected.dtype)
            or value.shape[1:] != tuple(expected.shape[1:])
            or value.ndim != len(expected.shape)
        ):
            raise misfit(
                f"an array of {stored.dtype}{list(stored.shape)} where this run has "
                f"{np.dtype(expected.dtype)}{list(expected.shape)}"
            )
        return jax.numpy.asarray(value)

    # The structures are equal (checked above), so the leaves pair up one to one.
    return jax.tree.map(fitted, template, restored)
