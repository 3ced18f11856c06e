"""aurora show: a policy's episode as an interactive HTML page that plays offline, and
its errors."""

import base64
import json
import re
import shutil
import subprocess
import zlib
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app
from tests.helpers import CHROMIUM_WEBGL_FLAGS, chromium, found, require_browser, slow_fixture

runner = CliRunner()


@pytest.fixture
def genotype_file(tmp_path):
    path = tmp_path / "genotypes.npy"
    np.save(path, np.random.default_rng(0).uniform(size=(3, 308)).astype(np.float32))
    return path


def mujoco_run(folder):
    """A run directory as a `--sim mujoco` run writes it, as far as `aurora show` reads it."""
    run_dir = folder / "mujoco-run"
    run_dir.mkdir()
    (run_dir / "config.json").write_text(
        json.dumps(
            {
                "components": {"sim": {"name": "mujoco"}, "controller": {"name": "mlp"}, "task": {"name": "nav"}},
                "options": {"sim": {"threads": 1}},
            }
        )
    )
    genotypes = np.random.default_rng(0).uniform(size=(3, 308)).astype(np.float32)
    fitness = np.zeros(3, np.float32)
    arrays: dict[str, Any] = {"genotype": genotypes, "fitness": fitness, "task_fitness/nav": fitness}
    np.savez(run_dir / "archive.npz", **arrays)
    return run_dir


@slow_fixture(scope="module")
def page(tmp_path_factory):
    """One policy of a mujoco run, rendered once for the module with the brax simulator
    (it compiles the brax episode); the mujoco simulator's own options are dropped."""
    folder = tmp_path_factory.mktemp("show")
    out = folder / "policy.html"
    result = runner.invoke(app, ["show", str(mujoco_run(folder)), "--index", "2", "--sim", "brax", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_a_simulator_that_cannot_render_says_to_pick_another(tmp_path):
    result = runner.invoke(app, ["show", str(mujoco_run(tmp_path)), "--out", str(tmp_path / "p.html")])
    assert result.exit_code == 2
    assert "simulator 'mujoco' cannot render episodes" in result.output and "--sim" in result.output
    assert not (tmp_path / "p.html").exists()


def scene_of(page):
    encoded = found(r'atob\("([A-Za-z0-9+/=]+)"\)', page.read_text())
    return json.loads(zlib.decompress(base64.b64decode(encoded)))


@pytest.mark.slow
def test_show_renders_a_run_directory_s_policy_to_html(page):
    scene = scene_of(page)
    assert "front_right_tibia" in scene["link_names"]
    assert len(scene["states"]["x"]) == 150  # one frame per control step


@pytest.mark.slow
def test_show_renders_a_genotype_file_to_the_same_episode(page, genotype_file, tmp_path):
    """The .npy holds the run's genotypes (the same seed), so its policy 2 is the run's."""
    out = tmp_path / "from-npy.html"
    result = runner.invoke(app, ["show", str(genotype_file), "--index", "2", "--sim", "brax", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert scene_of(out)["states"] == scene_of(page)["states"]


@pytest.mark.slow
def test_the_page_loads_nothing_from_the_network(page):
    text = page.read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text)
    import_map = json.loads(found(r'<script type="importmap">(.*?)</script>', text, re.S))
    assert import_map["imports"] and all(url.startswith("data:") for url in import_map["imports"].values())
    assert "default-src 'none'" in text  # and the browser is told to refuse any request


def network_off(command):
    """``command`` in a network namespace of its own, with no interface up: nothing it
    asks for can leave the machine. Where namespaces are not allowed, the browser's
    own resolver and proxy are pointed at nothing instead."""
    if shutil.which("unshare") and subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode == 0:
        return ["unshare", "-n", *command]
    return [*command, "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=http://0.0.0.0:9"]


@pytest.mark.slow
def test_the_page_shows_the_robot_in_a_browser_with_the_network_off(page, tmp_path):
    from matplotlib.image import imread

    require_browser()

    shot = tmp_path / "shot.png"
    command = network_off(
        [
            chromium(),
            "--headless",
            "--disable-gpu",
            *CHROMIUM_WEBGL_FLAGS,
            f"--user-data-dir={tmp_path / 'profile'}",
            "--window-size=800,600",
            "--virtual-time-budget=8000",
            f"--screenshot={shot}",
            page.as_uri(),
        ]
    )
    result = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert shot.exists(), result.stderr[-3000:]
    pixels = imread(shot)[..., :3]
    # The sky, the chequered floor and the controls are grey; the robot is the one
    # coloured thing in the scene. A page whose scripts did not run is all white.
    coloured = (pixels.max(axis=2) - pixels.min(axis=2)) > 0.1
    assert coloured.sum() > 100, f"{coloured.sum()} coloured pixels: the robot is not drawn"
    assert (pixels.std(axis=(0, 1)) > 0.02).all()  # a scene, not a blank page
    # Framed: the robot spans a good part of the view, not the few dozen pixels of Brax's
    # default camera 10 m away.
    columns = np.flatnonzero(coloured.any(axis=0))
    assert columns.max() - columns.min() > 0.15 * pixels.shape[1], (columns.min(), columns.max())


def test_show_rejects_an_index_out_of_range(genotype_file, tmp_path):
    result = runner.invoke(app, ["show", str(genotype_file), "--index", "7", "--out", str(tmp_path / "x.html")])
    assert result.exit_code == 2
    assert "out of range" in result.output and "0-2" in result.output


def test_show_never_overwrites(genotype_file, tmp_path):
    out = tmp_path / "exists.html"
    out.write_text("keep me")
    result = runner.invoke(app, ["show", str(genotype_file), "--out", str(out)])
    assert result.exit_code == 2 and out.read_text() == "keep me"


def test_show_best_needs_a_run_directory(genotype_file, tmp_path):
    result = runner.invoke(app, ["show", str(genotype_file), "--best", "--out", str(tmp_path / "y.html")])
    assert result.exit_code == 2 and "needs a run directory" in result.output


def test_show_rejects_what_is_not_a_run(tmp_path):
    result = runner.invoke(app, ["show", str(tmp_path), "--out", str(tmp_path / "z.html")])
    assert result.exit_code == 2 and "not a run directory" in result.output


def one_error_line(result):
    """The whole output is one line, ``error: ...``, and the exit code 2."""
    assert result.exit_code == 2, result.output
    lines = result.output.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


@pytest.fixture
def sources(tmp_path):
    """A run of 3 policies, a run whose archive is empty, a genotype file of the wrong
    width, and a file that is neither."""
    run = mujoco_run(tmp_path)
    with np.load(run / "archive.npz") as data:
        arrays: dict[str, Any] = dict(data)  # Any: savez would match an array to allow_pickle
    arrays["task_fitness/nav"] = np.array([0.1, 0.3, 0.2], np.float32)
    np.savez(run / "archive.npz", **arrays)
    empty = tmp_path / "empty-run"
    shutil.copytree(run, empty)
    np.savez(empty / "archive.npz", genotype=np.zeros((0, 308), np.float32), fitness=np.zeros(0, np.float32))
    np.save(tmp_path / "wide.npy", np.zeros((2, 10), np.float32))
    (tmp_path / "notes.txt").write_text("not a policy")
    return tmp_path, run, empty


@pytest.mark.parametrize(
    "args, says",
    [
        (["{run}", "--index", "1", "--best"], "error: give either --index or --best, not both"),
        (["{run}", "--best", "--task", "nope"], "error: unknown task 'nope' for --best; tasks in this archive: nav"),
        (["{tmp}/notes.txt"], "is neither a run directory nor a genotype .npy file"),
        (["{empty}"], "holds no policies"),
        (["{tmp}/wide.npy"], "the genotype has shape (10,), but controller 'mlp' takes (308,)"),
    ],
    ids=["index-and-best", "best-unknown-task", "neither-run-nor-npy", "empty-archive", "wrong-width"],
)
def test_a_show_source_it_cannot_play_is_one_line_and_writes_nothing(sources, args, says):
    tmp, run, empty = sources
    out = tmp / "page.html"
    args = [a.format(tmp=tmp, run=run, empty=empty) for a in args]
    line = one_error_line(runner.invoke(app, ["show", *args, "--sim", "brax", "--out", str(out)]))
    assert says in line, line
    assert not out.exists()


def test_show_paths_draws_several_policies_from_the_run_s_own_simulator(tmp_path):
    from matplotlib.image import imread

    run = mujoco_run(tmp_path)
    both, one = tmp_path / "both.png", tmp_path / "one.png"
    for out, indices in ((both, ["0", "2"]), (one, ["0"])):
        arguments = [a for i in indices for a in ("--index", i)]
        result = runner.invoke(app, ["show", str(run), *arguments, "--task", "nav", "--paths", str(out)])
        assert result.exit_code == 0, result.output
    first, second = imread(both)[..., :3], imread(one)[..., :3]
    assert np.abs(first - second).mean() > 0.0005  # the second path is drawn


@pytest.mark.parametrize(
    "args, says",
    [
        ([], "give --out PAGE.html, --png FILM.png or --paths PATHS.png"),
        (["--index", "0", "--index", "1", "--png", "{tmp}/f.png"], "--out and --png show one policy"),
        (["--png", "{tmp}/no/such/dir/f.png"], "does not exist"),
        (["--paths", "{tmp}/taken.png"], "already exists"),
    ],
    ids=["no-output", "several-for-one", "missing-folder", "taken"],
)
def test_show_asks_for_pictures_it_can_write(sources, args, says):
    tmp, run, _ = sources
    (tmp / "taken.png").write_text("keep me")
    line = one_error_line(runner.invoke(app, ["show", str(run), *[a.format(tmp=tmp) for a in args]]))
    assert says in line, line
    assert (tmp / "taken.png").read_text() == "keep me" and not (tmp / "f.png").exists()


def test_show_names_a_source_that_does_not_exist_before_asking_for_an_output(tmp_path):
    line = one_error_line(runner.invoke(app, ["show", str(tmp_path / "absent")]))
    assert line.endswith("absent' does not exist; give a run directory or a genotype .npy file"), line


def test_a_mujoco_runs_filmstrip_is_drawn_by_mujoco_with_the_archives_fitness(tiny_ae_run, tmp_path):
    from matplotlib.image import imread

    png = tmp_path / "film.png"
    result = runner.invoke(app, ["show", str(tiny_ae_run.run_dir), "--index", "3", "--png", str(png)])
    assert result.exit_code == 0, result.output
    archived = float(np.load(tiny_ae_run.run_dir / "archive.npz")["task_fitness/roll"][3])
    assert f"roll fitness of the episode drawn: {archived!r}, the archive's, bit for bit" in result.output
    pixels = imread(png)[..., :3]
    coloured = (pixels.max(axis=2) - pixels.min(axis=2)) > 0.1
    assert coloured.mean() > 0.01, "the robot is not drawn"
