"""Robots from their own files on Brax's mjx pipeline (``--sim brax -o sim.model=PATH``)."""

import json
import warnings

import jax
import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app
from aurora_core.errors import ConfigError
from aurora_core.runs.results import load_run
from aurora_plugins.brax_hexapod.factory import brax
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.factory import mujoco
from aurora_tasks.nav import NavigationTask

STEPS = 10  # 0.2 s: the ant is still falling to the floor, where the two solvers agree
runner = CliRunner()


def test_a_model_mjx_cannot_step_is_refused_naming_what_and_the_engine_that_can(quadruped_xml):
    with pytest.raises(ConfigError) as refused:
        brax(model=quadruped_xml)
    message = str(refused.value)
    assert quadruped_xml in message and "CYLINDER" in message and "`sim` mujoco" in message
    assert "\n" not in message


def test_the_other_robots_options_are_refused_on_brax_too(ant_xml):
    with pytest.raises(ConfigError, match=r"sim.pipeline applies to the pexod hexapod"):
        brax(model=ant_xml, pipeline="generalized")
    with pytest.raises(ConfigError, match=r"sim.root applies to a robot from its own file"):
        brax(root="torso")


def test_a_planar_robot_s_rollout_on_mjx_declares_what_it_records(walker_xml):
    """dm_control's walker: its root is carried by two slides and a hinge, so its pose is
    the root body's link transform, not a free joint's. Traced, not compiled."""
    simulator = brax(model=walker_xml, episode_steps=STEPS)
    controller = MLPController.sized_for(simulator)
    genotypes = jax.ShapeDtypeStruct((3, controller.genotype_size), np.float32)
    rollout = jax.eval_shape(lambda g: simulator.rollout(controller, controller.decode(g)), genotypes)
    assert {name: leaf.shape for name, leaf in rollout.extras.items()} == {
        name: (3, *shape) for name, shape in simulator.extras.items()
    }
    assert rollout.observation.shape == (3, *simulator.observation_shape)


@pytest.mark.slow
def test_aurora_runs_the_ant_on_brax_replays_it_exactly_and_its_episodes_follow_mujoco_s(ant_xml, tmp_path):
    out = tmp_path / "ant"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # brax's own deprecations stay inside the plugin
        ran = runner.invoke(
            app,
            [
                *("run", "--sim", "brax", "-o", f"sim.model={ant_xml}", "-o", f"sim.episode_steps={STEPS}"),
                *("--descriptor", "ae", "--task", "nav", "--iterations", "3", "--batch-size", "8"),
                *("-o", "encoder.max_epochs=2", "--out", str(out)),
            ],
        )
    assert ran.exit_code == 0, ran.output
    assert json.loads((out / "config.json").read_text())["components"]["sim"]["name"] == "brax"
    reevaluated = runner.invoke(app, ["reevaluate", str(out), "--limit", "6"])
    assert reevaluated.exit_code == 0, reevaluated.output
    assert "nav: fitness 6 of 6 identical" in reevaluated.output
    # The same policies on MuJoCo's C library: the final ground positions (nav's BD)
    # agree to float rounding while the ant falls (59 of 80 values within 1e-4 m here);
    # a policy whose feet reach the floor sooner parts by millimetres, as the two
    # solvers' contacts differ (2.5 mm at most here).
    result = load_run(out)
    on_mujoco = mujoco(model=ant_xml, episode_steps=STEPS, threads=1)
    controller = MLPController.sized_for(on_mujoco)
    rollout = jax.jit(on_mujoco.rollout, static_argnums=0)(
        controller, controller.decode(jax.numpy.asarray(result.arrays["genotype"]))
    )
    _, final = NavigationTask().evaluate(rollout)
    assert len(final) > 8
    difference = np.abs(result.arrays["task_bd/nav"] - np.asarray(final))
    assert difference.max() < 5e-3 and (difference < 1e-6).mean() >= 0.5, difference
