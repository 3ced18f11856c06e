import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.testing import check_controller
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController


def test_the_paper_mlp_has_308_parameters():
    assert MLPController.sized_for(HexapodEpisode()).genotype_size == (24 + 1) * 8 + (8 + 1) * 12 == 308


def test_genotype_maps_linearly_onto_the_weight_range():
    controller = MLPController.sized_for(HexapodEpisode(), weight_min=-2.0, weight_max=3.0)
    params = controller.decode(jnp.zeros((4, 308)))
    assert params["w1"].shape == (4, 24, 8) and params["b2"].shape == (4, 12)
    assert float(params["w1"].min()) == -2.0
    assert float(controller.decode(jnp.ones(308))["w2"].max()) == 3.0


def test_outputs_stay_within_the_joint_range():
    controller = MLPController.sized_for(HexapodEpisode())
    genotype = jax.random.uniform(jax.random.PRNGKey(1), (308,))
    action = controller.act(controller.decode(genotype), 10 * jnp.ones(24), jnp.asarray(0.0))
    assert action.shape == (12,)
    assert np.all(np.abs(np.asarray(action)) <= controller.output_scale)


def test_empty_weight_range_is_rejected():
    with pytest.raises(ConfigError, match="weight_min"):
        MLPController.sized_for(HexapodEpisode(), weight_min=1.0, weight_max=1.0)


def test_passes_the_conformance_kit():
    check_controller(MLPController.sized_for(HexapodEpisode()))
