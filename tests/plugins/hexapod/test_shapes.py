"""Both hexapods' posed shapes (plugins/hexapod/shapes.py): what filmstrips and
explorer pages draw, each from its own simulation."""

# mujoco's compiled bindings ship without complete type stubs.
# pyright: reportAttributeAccessIssue=false

from typing import Any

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


SOLIDS = """
<mujoco>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.2 0 0  0 0.1 0  0 0 0.05"/>
  </asset>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body name="torso" pos="0 0 0.3" euler="0 0 30">
      <freejoint/>
      <geom type="cylinder" size="0.04 0.1" pos="0.1 0 0" euler="0 90 0"/>
      <geom type="ellipsoid" size="0.08 0.05 0.03" pos="-0.2 0 0"/>
      <geom type="mesh" mesh="wedge" pos="0 0.2 0"/>
    </body>
  </worldbody>
</mujoco>
"""


def test_cylinders_and_ellipsoids_are_posed_as_themselves_and_a_mesh_as_its_flagged_box():
    import types

    import mujoco

    from aurora_plugins.hexapod.shapes import posed_shapes

    model = mujoco.MjModel.from_xml_string(SOLIDS)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    positions, rotations = data.xpos[None, None, 1:], data.xquat[None, None, 1:]
    # posed_shapes reads only the path from the rollout.
    rollout: Any = types.SimpleNamespace(extras={"torso_position": positions[:, :, :1, :].reshape(1, 1, 3)})
    shapes = posed_shapes(model, positions, rotations, 0.02, rollout)
    cylinder, ellipsoid, mesh = (int(np.flatnonzero(model.geom_type == kind)[0]) for kind in (5, 4, 7))
    # MuJoCo's own world frames of each geom (geom_xpos, geom_xmat) after forward kinematics,
    # to the float32 rounding of the links' rotation matrices.
    frame = data.geom_xmat.reshape(-1, 3, 3)
    ends = shapes.cylinders[0, 0, 0]
    np.testing.assert_allclose(ends.mean(axis=0), data.geom_xpos[cylinder], atol=1e-6)
    np.testing.assert_allclose(ends[1] - ends[0], 2 * 0.1 * frame[cylinder][:, 2], atol=1e-6)
    assert shapes.cylinder_radius.tolist() == [0.04]
    semi_axes = shapes.ellipsoids[0, 0, 0]
    np.testing.assert_allclose(semi_axes[0], data.geom_xpos[ellipsoid], atol=1e-6)
    np.testing.assert_allclose(semi_axes[1:], (frame[ellipsoid] * [0.08, 0.05, 0.03]).T, atol=1e-6)
    assert shapes.boxes.shape[2] == 1 and shapes.mesh_boxes.tolist() == [True]
    np.testing.assert_allclose(np.linalg.norm(shapes.boxes[0, 0, 0, 1:], axis=-1), model.geom_aabb[mesh, 3:])
