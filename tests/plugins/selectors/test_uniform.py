import jax
import jax.numpy as jnp
import numpy as np
from types import SimpleNamespace

from aurora_core.testing import check_container, check_selector
from aurora_plugins.containers.unstructured import UnstructuredContainer
from aurora_plugins.selectors.uniform import UniformSelector


def test_selects_only_stored_individuals_and_all_of_them():
    archive = SimpleNamespace(genotypes=jnp.arange(10.0)[:, None], size=jnp.int32(4))
    parents = UniformSelector().select(jax.random.PRNGKey(0), archive, 400)
    assert set(np.asarray(parents[:, 0]).tolist()) == {0.0, 1.0, 2.0, 3.0}


def test_passes_the_conformance_kit():
    check_selector(UniformSelector(), check_container(UnstructuredContainer(target_size=10)))
