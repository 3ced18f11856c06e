"""Both hexapods' posed shapes (plugins/hexapod/shapes.py): what filmstrips and
explorer pages draw, each from its own simulation."""

import jax
import numpy as np
import pytest

from aurora_core.protocols import Drawable
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
from aurora_studies.show import REPLAY_BATCH


def test_both_hexapods_are_drawable_and_name_their_position():
    for simulator in (BraxHexapod(), MujocoHexapod()):
        assert isinstance(simulator, Drawable)
        assert simulator.extras[simulator.position_extra][-1] == 3


@pytest.mark.slow
@pytest.mark.parametrize("simulator", [BraxHexapod(), MujocoHexapod(threads=1)], ids=["brax", "mujoco"])
def test_the_shapes_are_the_robot_s_geometry_where_its_links_are(simulator):
    # The default robot and controller at the replay batch: the compilation that explorer
    # pages and filmstrips use, shared with their tests in one session.
    controller = MLPController.sized_for(simulator)
    genotypes = jax.random.uniform(jax.random.PRNGKey(3), (REPLAY_BATCH, controller.genotype_size))
    shapes = simulator.episode_shapes(controller, controller.decode(genotypes)).take(slice(0, 2)).every(30)
    assert shapes.capsules.shape == (2, 5, 18, 2, 3) and shapes.spheres.shape == (2, 5, 6, 3)
    assert shapes.boxes.shape == (2, 5, 1, 4, 3) and shapes.frame_dt == pytest.approx(30 * simulator.control_dt)
    # The torso box has the model's half sizes, and its centre is where the path is.
    np.testing.assert_allclose(
        np.linalg.norm(shapes.boxes[..., 0, 1:, :], axis=-1),
        np.broadcast_to([0.114, 0.0905, 0.021], (2, 5, 3)),
        atol=1e-5,
    )
    np.testing.assert_allclose(shapes.boxes[..., 0, 0, :2], shapes.path, atol=2e-3)
    # Each foot sphere sits at an end of a tibia capsule, and every capsule keeps its length.
    ends = shapes.capsules.reshape(2, 5, 36, 3)
    distance = np.linalg.norm(ends[:, :, :, None] - shapes.spheres[:, :, None], axis=-1).min(axis=2)
    assert distance.max() < 1e-4
    lengths = np.linalg.norm(shapes.capsules[..., 1, :] - shapes.capsules[..., 0, :], axis=-1)
    np.testing.assert_allclose(lengths, np.broadcast_to(lengths[0, 0], lengths.shape), atol=1e-4)
    # The rollout of the very simulation drawn comes with it, for tasks to score; the path is its torso's.
    np.testing.assert_allclose(np.asarray(shapes.rollout.extras["torso_position"])[..., ::30, :2], shapes.path)
