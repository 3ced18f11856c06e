from typing import cast

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.records import Evaluation, Population
from aurora_core.testing import check_container, check_selector
from aurora_plugins.containers.unstructured import UnstructuredContainer
from aurora_plugins.selectors.uniform import UniformSelector


def population(occupied):
    occupied = jnp.asarray(occupied)
    count = occupied.shape[0]
    return Population(
        genotypes=jnp.arange(float(count))[:, None],
        descriptors=jnp.zeros((count, 2)),
        fitness=jnp.zeros(count),
        evaluation=cast(Evaluation, None),  # a selector reads only which slots are occupied
        occupied=occupied,
    )


def test_selects_only_stored_individuals_and_all_of_them():
    parents = UniformSelector().select(jax.random.PRNGKey(0), population(jnp.arange(10) < 4), 400)
    assert set(np.asarray(parents[:, 0]).tolist()) == {0.0, 1.0, 2.0, 3.0}


def test_members_need_not_be_the_first_slots():
    occupied = jnp.array([False, True, False, True, True, False])
    parents = UniformSelector().select(jax.random.PRNGKey(0), population(occupied), 400)
    assert set(np.asarray(parents[:, 0]).tolist()) == {1.0, 3.0, 4.0}


def test_passes_the_conformance_kit():
    container = UnstructuredContainer(target_size=10)
    check_selector(UniformSelector(), container.population(check_container(container)))
