"""Checkpoint files: an exact round trip, and a clear error for every kind of damage."""

import jax
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.runs import checkpoint


@pytest.fixture(scope="module")
def saved(tmp_path_factory, tiny_ae_run):
    """The tiny AE run's own checkpoint, written at its end."""
    return tiny_ae_run


def test_a_run_ends_with_a_checkpoint_of_its_exact_state(saved):
    content = checkpoint.load(saved.run_dir)
    restored = content.restore(saved.engine.state_template())
    assert jax.tree.structure(restored) == jax.tree.structure(saved.state)
    for a, b in zip(jax.tree.leaves(restored), jax.tree.leaves(saved.state), strict=False):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
        assert np.asarray(a).dtype == np.asarray(b).dtype
    assert content.config["seed"] == 0 and content.pending == {"added": 0, "replaced": 0, "invalid": 0}
    assert content.iteration == saved.config.iterations and content.path == checkpoint.checkpoint_path(saved.run_dir)


def damaged_copy(saved, tmp_path, damage):
    data = checkpoint.checkpoint_path(saved.run_dir).read_bytes()
    (tmp_path / "checkpoint.msgpack").write_bytes(damage(data))
    return tmp_path


@pytest.mark.parametrize(
    "damage",
    [
        lambda data: data[: len(data) // 2],
        lambda data: data[:10],
        lambda data: data[:100] + bytes([data[100] ^ 0xFF]) + data[101:],
        lambda data: b"",
    ],
    ids=["half", "ten-bytes", "one-flipped-byte", "empty"],
)
def test_a_damaged_checkpoint_is_refused_naming_the_file(saved, tmp_path, damage):
    run_dir = damaged_copy(saved, tmp_path, damage)
    with pytest.raises(ConfigError, match=r"checkpoint.msgpack' is corrupt or truncated"):
        checkpoint.load(run_dir)


def test_a_missing_checkpoint_says_the_directory_cannot_be_resumed(tmp_path):
    with pytest.raises(ConfigError, match="has no checkpoint.msgpack, so it cannot be resumed"):
        checkpoint.load(tmp_path)


def test_a_checkpoint_of_other_components_does_not_fit(saved, registry):
    from aurora_core.algorithm.engine import Engine
    from aurora_core.assembly.building import assemble
    from aurora_core.assembly.config import resolve_config
    from tests.helpers import TINY

    content = checkpoint.load(saved.run_dir)
    other = resolve_config(None, TINY, {"components": {"descriptor": "hc"}})
    engine = Engine(assemble(other, registry).components, other.batch_size, 5)
    with pytest.raises(ConfigError, match="does not fit this run's components"):
        content.restore(engine.state_template())


def test_observations_an_older_checkpoint_stored_are_dropped_where_this_run_keeps_none(tmp_path):
    import jax.numpy as jnp
    import numpy as np

    from aurora_core.records import Evaluation

    def evaluation(samples):
        return Evaluation(
            jnp.ones((4, samples, 3)), {"t": jnp.arange(4.0)}, {"t": jnp.zeros((4, 2))}, jnp.ones(4, bool)
        )

    from flax import serialization

    restored = checkpoint.restore_state(evaluation(0), serialization.to_state_dict(evaluation(5)), tmp_path / "c")
    assert restored.observation.shape == (4, 0, 3)
    assert np.asarray(restored.task_fitness["t"]).tolist() == [0, 1, 2, 3]
    with pytest.raises(ConfigError, match=r"float32\[4, 5, 4\] where this run has float32\[4, 0, 3\]"):
        wrong_streams = evaluation(5).replace(observation=jnp.ones((4, 5, 4)))
        checkpoint.restore_state(evaluation(0), serialization.to_state_dict(wrong_streams), tmp_path / "c")
