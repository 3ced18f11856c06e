"""The add rule on hand-made cases, size control, rebuild and growth."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.records import ADDED, REJECTED, REPLACED
from aurora_core.testing import check_container
from aurora_plugins.containers.unstructured import SEARCH_BLOCK, UnstructuredContainer, nearest_two
from tests.helpers import evaluations


def archive_with(points, fitness, threshold=1.0, k=2, capacity=16):
    container = UnstructuredContainer(target_size=10, k=k)
    state = container.init(1, 2, evaluations(1), capacity).replace(threshold=jnp.float32(threshold))
    points = jnp.asarray(points, jnp.float32)
    state, _ = container.add(
        state,
        jnp.arange(len(points), dtype=jnp.float32)[:, None],
        points,
        jnp.asarray(fitness, jnp.float32),
        evaluations(len(points)),
    )
    return container, state


def add(container, state, point, fitness, genotype=99.0, valid=True):
    return add_with_status(container, state, point, fitness, genotype, valid)[0]


def add_with_status(container, state, point, fitness, genotype=99.0, valid=True):
    state, info = container.add(
        state,
        jnp.array([[genotype]]),
        jnp.array([point], jnp.float32),
        jnp.array([fitness], jnp.float32),
        evaluations(1, valid),
    )
    return state, int(info.status[0])


def test_far_points_are_novel_and_all_enter():
    _, state = archive_with([[0, 0], [2, 0], [0, 2]], [0, 0, 0])
    assert int(state.size) == 3


def test_candidate_farther_than_l_is_added():
    container, state = archive_with([[0, 0], [5, 0]], [1, 1])
    state, status = add_with_status(container, state, [0, 1.5], 0.0)
    assert int(state.size) == 3 and status == ADDED


def test_second_neighbour_closer_than_threshold_rejects():
    container, state = archive_with([[0, 0], [1.5, 0]], [1, 1])
    # nearest 0.75 < l, second nearest 0.75 < (1 - eps) l: crowded, rejected even if fitter
    state = add(container, state, [0.75, 0], 100.0)
    assert int(state.size) == 2
    assert np.asarray(state.genotypes[:2, 0]).tolist() == [0.0, 1.0]


def ring_archive():
    """(0, 0) inside a ring of 15 points at radius 3; k = 15, l = 1."""
    angles = jnp.linspace(0, 2 * jnp.pi, 15, endpoint=False)
    ring = 3 * jnp.stack([jnp.cos(angles), jnp.sin(angles)], 1)
    return archive_with(jnp.vstack([jnp.zeros((1, 2)), ring]), jnp.ones(16), k=15, capacity=32)


def test_fitter_candidate_replaces_its_nearest_neighbour():
    # Nearest (0, 0) at 0.5 < l; second nearest 2.5 away: not crowded. Its novelty
    # (2.82) is within eps of the neighbour's (3.0), and the fitness gain outweighs it.
    container, state = ring_archive()
    state, status = add_with_status(container, state, [-0.5, 0], 2.0)
    assert int(state.size) == 16 and status == REPLACED
    assert float(state.genotypes[0, 0]) == 99.0
    assert float(state.fitness[0]) == 2.0


def test_less_fit_candidate_does_not_replace():
    container, state = ring_archive()
    state = add(container, state, [-0.5, 0], 0.5)
    assert float(state.genotypes[0, 0]) == 0.0


def test_small_fitness_gain_does_not_pay_for_lost_novelty():
    # (f - f_nn) |nov_nn| = 0.05 * 3 is below -(nov - nov_nn) |f_nn| = 0.18: no replacement.
    container, state = ring_archive()
    state = add(container, state, [-0.5, 0], 1.05)
    assert float(state.genotypes[0, 0]) == 0.0


def test_invalid_candidates_never_enter():
    container, state = archive_with([[0, 0]], [0])
    state, first = add_with_status(container, state, [9, 9], 5.0, valid=False)
    state, second = add_with_status(container, state, [jnp.nan, 9], 5.0)
    assert int(state.size) == 1 and first == second == REJECTED


def test_rebuild_reinserts_with_new_descriptors_and_keeps_l():
    container, state = archive_with([[0, 0], [2, 0], [4, 0]], [0, 1, 2])
    collapsed = jnp.zeros_like(state.descriptors).at[:3].set(jnp.array([[0, 0], [0.1, 0], [5, 0]]))
    rebuilt = container.rebuild(state, collapsed, state.evaluation)
    assert int(rebuilt.size) == 2
    assert float(rebuilt.threshold) == float(state.threshold)


def test_grow_keeps_every_individual():
    container, state = archive_with([[0, 0], [2, 0]], [0, 1], capacity=4)
    grown = container.grow(state, 10)
    assert grown.capacity == 10 and int(grown.size) == 2
    np.testing.assert_array_equal(np.asarray(grown.descriptors[:2]), np.asarray(state.descriptors[:2]))


def test_calibrate_follows_principal_extents():
    container = UnstructuredContainer(target_size=100)
    state = container.init(1, 2, evaluations(1), 200)
    points = jax.random.uniform(jax.random.PRNGKey(0), (500, 2)) * jnp.array([4.0, 1.0])
    state = container.calibrate(state, points, jnp.ones(500, bool))
    assert float(state.threshold) == pytest.approx(0.5 * (4.0 / 100) ** 0.5, rel=0.1)


@pytest.mark.parametrize("start_threshold", [0.001, 0.5])
def test_size_control_drives_the_container_to_the_target(start_threshold):
    container = UnstructuredContainer(target_size=200)
    state = container.init(1, 2, evaluations(1), 4000).replace(threshold=jnp.float32(start_threshold))

    def iteration(carry, key):
        state, step = carry
        points = jax.random.uniform(key, (32, 2))
        state, _ = container.add(state, jnp.zeros((32, 1)), points, jnp.zeros(32), evaluations(32))
        state = container.control_size(state)
        step = step + 1
        state = jax.lax.cond(
            step % 10 == 0, lambda s: container.rebuild(s, s.descriptors, s.evaluation), lambda s: s, state
        )
        return (state, step), state.size

    keys = jax.random.split(jax.random.PRNGKey(1), 500)
    (state, _), sizes = jax.jit(lambda s: jax.lax.scan(iteration, (s, 0), keys))(state)
    final = np.asarray(sizes[-100:]).mean()
    assert 160 <= final <= 240, f"container settled at {final}, target 200 (start l {start_threshold})"


def test_capacity_must_exceed_target():
    with pytest.raises(ConfigError, match="capacity"):
        UnstructuredContainer(target_size=100, capacity=100)


def test_passes_the_conformance_kit():
    check_container(UnstructuredContainer(target_size=10))


def test_blockwise_nearest_search_is_argmin_over_the_stored_slots():
    """Sizes on both sides of the block edges, and equal distances within and across
    blocks: the first index wins, and the tie is the second distance."""
    capacity = 3 * SEARCH_BLOCK + 17
    descriptors = jax.random.normal(jax.random.PRNGKey(0), (capacity, 3))
    twin = SEARCH_BLOCK + 400  # the same point as slot 5, in the next block
    descriptors = descriptors.at[twin].set(descriptors[5]).at[7].set(descriptors[5])
    search = jax.jit(nearest_two)
    for size in (0, 1, 2, 8, SEARCH_BLOCK - 1, SEARCH_BLOCK, SEARCH_BLOCK + 1, twin + 1, capacity - 1, capacity):
        for point in (descriptors[5] + 1e-3, jax.random.normal(jax.random.PRNGKey(size), (3,))):
            distances = np.where(
                np.arange(capacity) < size, np.linalg.norm(np.asarray(descriptors - point), axis=1), np.inf
            )
            index, nearest, second = (np.asarray(x) for x in search(descriptors, jnp.int32(size), point))
            expected = int(np.argmin(distances)) if size else 0
            assert int(index) == expected, size
            assert nearest == pytest.approx(distances[expected], rel=1e-6) or nearest == distances[expected] == np.inf
            rest = np.sort(distances)[1] if size >= 2 else np.inf
            assert second == pytest.approx(rest, rel=1e-6) or second == rest == np.inf, size
