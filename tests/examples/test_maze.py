"""The maze example, installed as a real package: a second simulator that shares
nothing with the hexapod runs AURORA end to end through the same core."""

import json
import subprocess
import sys

import pytest

from aurora_core.runs import rundir
from tests.helpers import WARNINGS_AS_ERRORS, aurora

from .conftest import ROOT, private_sites

TINY = [
    "--iterations",
    "12",
    "--batch-size",
    "8",
    "--target-size",
    "30",
    "-o",
    "sim.steps=200",
    "-o",
    "sim.sample_every=10",
    "-o",
    "encoder.max_epochs=3",
]


@pytest.fixture(scope="module")
def maze_installed(tmp_path_factory):
    with private_sites(tmp_path_factory.mktemp("maze")) as sites:
        sites.install(ROOT / "examples" / "aurora-maze", "aurora-maze")
        yield


def python_output(script):
    """The stdout of ``script`` run by this environment's python, which must succeed."""
    result = subprocess.run(
        [sys.executable, *WARNINGS_AS_ERRORS, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout


@pytest.fixture(scope="module")
def maze_run(maze_installed, tmp_path_factory):
    """One tiny AURORA run on the maze, under -W error, that the tests below read."""
    out = tmp_path_factory.mktemp("maze") / "maze-run"
    result = aurora(
        "run",
        "--sim",
        "maze",
        "--task",
        "maze",
        "--descriptor",
        "ae",
        *TINY,
        "--out",
        str(out),
        warnings_as_errors=True,
    )
    return out, result


@pytest.mark.slow
def test_aurora_runs_on_the_maze_and_evaluates_no_hexapod_task(maze_run):
    out, result = maze_run
    assert result.returncode == 0, result.stderr[-3000:]
    assert "not evaluated" not in result.stderr  # the hexapod tasks are left out quietly
    config = rundir.read_config(out)
    assert config["components"]["sim"]["distribution"] == "aurora-maze"
    assert config["skipped"] == []
    records = rundir.read_metrics(out)
    assert [k for k in records[-1] if k.startswith("coverage/")] == ["coverage/maze"]
    assert any("encoder_loss" in r for r in records)
    archive = rundir.read_archive(out)
    assert archive["genotype"].shape[1] == (5 + 1) * 8 + (8 + 1) * 2  # the MLP sized for 5 inputs, 2 wheels
    assert archive["observation"].shape[1:] == (20, 3)
    assert archive["descriptor"].shape[1] == 10
    assert sorted(k for k in archive if k.startswith("task_bd/")) == ["task_bd/maze"]
    final = archive["task_bd/maze"]
    assert ((final >= 0) & (final <= 200)).all()


@pytest.mark.slow
def test_the_explorer_draws_a_maze_run_s_paths_without_a_3d_view(maze_run, tmp_path):
    (out, run), page = maze_run, tmp_path / "maze.html"
    assert run.returncode == 0, run.stderr[-3000:]
    result = aurora("explore", str(out), "--out", str(page), warnings_as_errors=True)
    assert result.returncode == 0, result.stderr[-3000:]
    text = page.read_text()
    data = json.loads(text.split('id="explorer-data">', 1)[1].split("</script>", 1)[0])
    container, size = data["containers"][0], len(rundir.read_archive(out)["genotype"])
    assert data["layout"] == {"kind": "path", "frames": 200}  # the simulator's position extra, every step
    assert len(container["episodes"]) == size and list(data["tasks"]) == ["maze"]
    # Every replay is scored; simulated outside the run's compiled step, some diverge (docs/explore.md).
    assert data["replay"]["scored"] == size and 0 < data["replay"]["agreeing"] <= size
    assert "No 3-D view" in text


@pytest.mark.slow
def test_the_maze_components_pass_the_conformance_kit(maze_installed):
    script = (
        "import jax\n"
        "from aurora_core.testing import check_simulator, check_task\n"
        "from aurora_maze.simulator import MazeSimulator\n"
        "from aurora_maze.task import MazeTask\n"
        "from aurora_plugins.mlp.controller import MLPController\n"
        "simulator = MazeSimulator(steps=200, sample_every=10)\n"
        "controller = MLPController.sized_for(simulator)\n"
        "genotypes = jax.random.uniform(jax.random.PRNGKey(0), (16, controller.genotype_size))\n"
        "rollout = check_simulator(simulator, controller, genotypes)\n"
        "check_task(MazeTask(), rollout, 'maze')\n"
        "print('moved', float(abs(rollout.extras['position'][:, -1] - rollout.extras['position'][:, 0]).max()))\n"
    )
    assert float(python_output(script).split()[-1]) > 1.0  # the robots go somewhere


@pytest.mark.slow
def test_a_hexapod_task_on_the_maze_is_refused_naming_the_missing_extras(maze_installed):
    result = aurora("run", "--sim", "maze", "--task", "roll", *TINY, warnings_as_errors=True)
    assert result.returncode == 2
    assert "needs the rollout extras torso_quaternion" in result.stderr
    assert "records: position, heading, wheel_speeds" in result.stderr
    listing = json.loads(aurora("plugins", "list", "--json", warnings_as_errors=True).stdout)
    assert ("simulator", "maze", "aurora-maze") in {
        (c["kind"], c["name"], c["distribution"]) for c in listing["components"]
    }


@pytest.mark.slow
def test_a_robot_driving_straight_stops_one_radius_short_of_the_wall(maze_installed):
    script = (
        "import jax.numpy as jnp\n"
        "from aurora_maze.simulator import MazeSimulator\n"
        "class Straight:\n"
        "    def act(self, params, inputs, time):\n"
        "        return jnp.array([5.0, 5.0]) * params\n"
        "simulator = MazeSimulator(steps=200, sample_every=10)\n"
        "rollout = simulator.rollout(Straight(), jnp.ones((1, 1)))\n"
        "x, y = rollout.extras['position'][0, -1]\n"
        "print(float(x), float(y), float(rollout.extras['heading'][0, -1]))\n"
    )
    x, y, heading = map(float, python_output(script).split())
    # From (20, 20) facing +x at 5 units a step: the east wall (x = 200) stops the centre
    # one radius (6) short of it, and nothing turned it.
    assert 189.0 <= x < 194.0 and y == 20.0 and heading == 0.0
