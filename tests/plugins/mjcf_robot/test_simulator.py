"""Rollouts of robots from their own files, and tiny runs of aurora on them end to end."""

# mujoco's compiled bindings ship without complete type stubs; forw's legs are its own.
# pyright: reportAttributeAccessIssue=false

import json

import jax
import numpy as np
import pytest
from typer.testing import CliRunner

import aurora_core as aurora
from aurora_cli.app import app
from aurora_core.runs import rundir
from aurora_core.runs.results import load_run
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.factory import mujoco as mujoco_simulator
from tests.helpers import runs_on_one_and_two_devices

STEPS = 10
runner = CliRunner()


def rolled_out(simulator, batch=4):
    controller = MLPController.sized_for(simulator)
    genotypes = jax.random.uniform(jax.random.PRNGKey(3), (batch, controller.genotype_size))
    return jax.jit(simulator.rollout, static_argnums=0)(controller, controller.decode(genotypes))


@pytest.fixture(scope="module")
def ant_rollout(ant_xml):
    simulator = mujoco_simulator(model=ant_xml, episode_steps=STEPS, threads=1)
    return simulator, rolled_out(simulator)


def test_a_rollout_records_every_extra_it_declares(ant_rollout):
    simulator, rollout = ant_rollout
    for name, shape in simulator.extras.items():
        assert rollout.extras[name].shape == (4, *shape), name
    assert rollout.observation.shape == (4, *simulator.observation_shape)
    assert bool(rollout.valid.all())


def stepped_by_hand(simulator, controller, params, episode=0):
    """One episode stepped with mujoco.mj_step on the file's own model, the controller
    called in Python: the root's world pose [T, 7] and the joint positions [T, n] after
    each control step."""
    import mujoco

    robot = simulator.robot
    model = mujoco.MjModel.from_xml_path(simulator.model)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    params = jax.tree.map(lambda leaf: leaf[episode], params)
    low, high = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    poses, joints = [], []
    for step in range(simulator.episode_steps):
        inputs = np.concatenate([data.qpos[list(robot.joint_qpos)], data.qvel[list(robot.joint_qvel)]])
        action = np.asarray(controller.act(params, np.float32(inputs), step * simulator.control_dt), np.float64)
        data.ctrl[:] = np.clip((low + high) / 2 + action, low, high)
        for _ in range(simulator.substeps):
            mujoco.mj_step(model, data)
        mujoco.mj_kinematics(model, data)  # xpos after mj_step is the pose before it
        poses.append(np.concatenate([data.xpos[robot.root_body], data.xquat[robot.root_body]]))
        joints.append(data.qpos[list(robot.joint_qpos)].copy())
    return np.array(poses), np.array(joints)


@pytest.mark.parametrize("model", ["ant_xml", "walker_xml"], ids=["free root", "slide and hinge root"])
def test_a_rollout_is_the_model_stepped_by_hand(model, request):
    # Independent of the pool, the threads and the record: mj_step, one episode. The
    # solver's warm start differs (each rollout call starts it from zero), so the two
    # agree to a tolerance, not bit for bit.
    simulator = mujoco_simulator(model=request.getfixturevalue(model), episode_steps=STEPS, threads=1)
    controller = MLPController.sized_for(simulator)
    params = controller.decode(jax.random.uniform(jax.random.PRNGKey(3), (2, controller.genotype_size)))
    rollout = jax.jit(simulator.rollout, static_argnums=0)(controller, params)
    poses, joints = stepped_by_hand(simulator, controller, params)
    np.testing.assert_allclose(rollout.extras["torso_position"][0], poses[:, :3], atol=2e-4)
    quaternion = np.asarray(rollout.extras["torso_quaternion"][0])
    sign = np.sign((quaternion * poses[:, 3:]).sum(-1, keepdims=True))
    np.testing.assert_allclose(quaternion, sign * poses[:, 3:], atol=2e-4)
    np.testing.assert_allclose(rollout.extras["joint_angles"][0], joints, atol=2e-3)


def test_the_observation_is_the_joints_then_the_root_pose(ant_rollout):
    simulator, rollout = ant_rollout
    sampled = slice(simulator.observation_every - 1, None, simulator.observation_every)
    joints = simulator.joint_count
    np.testing.assert_array_equal(rollout.observation[:, :, :joints], rollout.extras["joint_angles"][:, sampled])
    columns = slice(*simulator.position_observation_columns)
    np.testing.assert_array_equal(
        rollout.observation[:, :, columns.start : columns.stop + 1], rollout.extras["torso_position"][:, sampled, :2]
    )


def test_noise_on_the_start_pose_moves_only_the_episodes_it_is_given_to(ant_rollout):
    from aurora_core.protocols import Perturbable

    simulator, rollout = ant_rollout
    assert isinstance(simulator, Perturbable)
    joints = len(simulator.robot.joint_qpos)
    assert simulator.initial_state_noise == {"initial_joint_angles": (joints,)}
    controller = MLPController.sized_for(simulator)
    genotypes = jax.random.uniform(jax.random.PRNGKey(3), (4, controller.genotype_size))
    noise = np.zeros((4, joints), np.float32)
    noise[1, 0] = 1e-2  # episode 1's first joint starts 0.01 rad off
    perturbed = jax.jit(simulator.perturbed_rollout, static_argnums=0)(
        controller, controller.decode(genotypes), {"initial_joint_angles": noise}
    )
    same, moved = np.asarray(rollout.observation), np.asarray(perturbed.observation)
    np.testing.assert_array_equal(moved[[0, 2, 3]], same[[0, 2, 3]])  # zero noise: the very same episode
    assert not np.array_equal(moved[1], same[1])


def test_a_planar_robot_never_leaves_its_plane(walker_xml):
    rollout = rolled_out(mujoco_simulator(model=walker_xml, episode_steps=STEPS, threads=1))
    assert bool(rollout.valid.all())
    np.testing.assert_allclose(rollout.extras["torso_position"][..., 1], 0.0, atol=1e-9)


@pytest.mark.slow
def test_two_devices_give_the_same_archive_for_a_robot_from_its_own_file(walker_xml, tmp_path):
    """docs/resume.md: the mujoco simulator's archives are bit-identical on 1 and 2
    devices. The walker's root is not a free joint, so its pose is read from the shared
    MjData of each device's physics callback (plugins/mjcf_robot/rollout_pool.py)."""
    runs = runs_on_one_and_two_devices("mujoco", "mes", 150, tmp_path, model=walker_xml)
    one, two = rundir.read_archive(runs[1]), rundir.read_archive(runs[2])
    assert one.keys() == two.keys()
    assert {"genotype", "fitness", "descriptor", "observation", "task_bd/nav"} <= one.keys()
    assert len(one["fitness"]) > 8  # both iterations' members, not the first batch alone
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)


@pytest.mark.slow
def test_forw_takes_one_duty_factor_per_foot_of_the_robot(quadruped_xml):
    components = aurora.build_components(
        sim="mujoco",
        task="forw",
        descriptor="hc",
        batch_size=4,
        options={"sim": {"model": quadruped_xml, "episode_steps": STEPS}},
    )
    assert components.task.legs == 4 and components.task.grid_shape == (5,) * 4
    result = aurora.evolve(components, iterations=2, batch_size=4, seed=0)
    assert result.arrays["task_bd/forw"].shape[1] == 4
    assert result.grids["forw"].shape == (5,) * 4


@pytest.mark.slow
def test_aurora_on_the_ant_runs_replays_and_reports_as_on_the_hexapod(tmp_path, ant_xml):
    out = tmp_path / "ant"
    common = ["--sim", "mujoco", "-o", f"sim.model={ant_xml}", "-o", f"sim.episode_steps={STEPS}"]
    ran = runner.invoke(
        app,
        [
            "run",
            *common,
            "--descriptor",
            "ae",
            "--task",
            "nav",
            "--iterations",
            "3",
            "--batch-size",
            "8",
            "-o",
            "encoder.max_epochs=2",
            "--out",
            str(out),
        ],
    )
    assert ran.exit_code == 0, ran.output
    config = json.loads((out / "config.json").read_text())
    assert config["task_fits"] == {"forw": {"legs": 4}}
    result = load_run(out)
    assert result.grids["forw"].shape == (5,) * 4
    reevaluated = runner.invoke(app, ["reevaluate", str(out), "--limit", "6"])
    assert reevaluated.exit_code == 0, reevaluated.output
    assert "nav: fitness 6 of 6 identical" in reevaluated.output
    shown = runner.invoke(app, ["show", str(out), "--png", str(tmp_path / "ant.png")])
    assert shown.exit_code == 0 and "the archive's, bit for bit" in shown.output, shown.output
    page = tmp_path / "ant.html"
    explored = runner.invoke(app, ["explore", str(out), "--out", str(page)])
    assert explored.exit_code == 0, explored.output
    replay = json.loads(page.read_text().split('"replay":', 1)[1].split("}", 1)[0] + "}")
    assert replay["identical"] == replay["scored"] > 0


def test_a_bad_model_on_the_command_line_exits_2_in_one_line(tmp_path):
    missing = tmp_path / "robot.xml"
    result = runner.invoke(app, ["run", "--sim", "mujoco", "-o", f"sim.model={missing}", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert len(result.output.strip().splitlines()) == 1 and str(missing) in result.output
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
@pytest.mark.parametrize("task", ["nav", "roll"])
def test_a_model_nobody_named_runs_by_its_path_alone(humanoid_xml, task, tmp_path):
    out = tmp_path / task
    ran = runner.invoke(
        app,
        [
            *("run", "--sim", "mujoco", "-o", f"sim.model={humanoid_xml}", "-o", f"sim.episode_steps={STEPS}"),
            *("--task", task, "--iterations", "2", "--batch-size", "8", "-o", "encoder.max_epochs=2"),
            *("--out", str(out)),
        ],
    )
    assert ran.exit_code == 0, ran.output
    result = load_run(out)
    assert {"task_bd/nav", "task_bd/roll", "task_bd/forw"} <= set(result.arrays)
    assert (
        result.arrays["genotype"].shape[1]
        == MLPController.sized_for(mujoco_simulator(model=humanoid_xml)).genotype_size
    )
    assert json.loads((out / "config.json").read_text())["task_fits"] == {"forw": {"legs": 2}}
