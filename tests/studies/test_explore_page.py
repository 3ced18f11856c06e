"""aurora explore: a run's containers in every task's grid, the episode behind a cell,
in a real browser (the system's Chromium through Playwright) with the network off."""

import base64
import json
import re
import shutil
import zlib
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from aurora_cli.app import app
from aurora_core.algorithm import metrics
from aurora_core.runs import rundir
from aurora_studies import model
from tests.helpers import CHROMIUM_WEBGL_FLAGS, chromium, found, require_browser, slow_fixture

runner = CliRunner()


def opened_page(playwright, out):
    """Chromium, offline, on the explorer page ``out`` once it is ready; and the list
    that collects the page's errors."""
    browser = playwright.chromium.launch(executable_path=chromium(), args=["--no-sandbox", "--no-first-run"])
    page = browser.new_context(offline=True, viewport={"width": 1400, "height": 1100}).new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(out.as_uri())
    page.wait_for_function("window.explorer && window.explorer.ready", timeout=30_000)
    return browser, page, errors


def page_data(path):
    text = path.read_text()
    return json.loads(found(r'<script type="application/json" id="explorer-data">(.*?)</script>', text, re.S))


@slow_fixture(scope="module")
def explorer_page(tiny_ae_run, tmp_path_factory, registry):
    """The page of a tiny mujoco run, its episodes simulated again with brax, which can draw the hexapod."""
    out = tmp_path_factory.mktemp("explore") / "page.html"
    result = runner.invoke(app, ["explore", str(tiny_ae_run.run_dir), "--sim", "brax", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out, tiny_ae_run.run_dir


def test_the_page_holds_every_policy_of_a_small_run_in_every_grid(explorer_page, registry):
    out, run_dir = explorer_page
    data, archive = page_data(out), rundir.read_archive(run_dir)
    container = data["containers"][0]
    size = len(archive["genotype"])
    assert container["size"] == size and container["kept"] == f"all {size:,} policies"
    assert container["episode"] == list(range(size)) and len(container["episodes"]) == size
    grids = model.task_grids(model.find_runs(run_dir, registry))
    for task, grid in grids.items():
        cells = np.asarray(container["cells"][task])
        assert len(set(cells[cells >= 0].tolist())) == metrics.coverage(
            archive[f"task_bd/{task}"], archive[f"task_fitness/{task}"], grid.low, grid.high, grid.shape
        )
        np.testing.assert_array_equal(
            np.asarray(container["fitness"][task], np.float32), archive[f"task_fitness/{task}"]
        )
    assert data["layout"]["kind"] == "shapes" and data["replay"]["scored"] == size


def decoded(payload, columns):
    return np.frombuffer(zlib.decompress(base64.b64decode(payload)), np.float16).astype(float).reshape(-1, columns)


def test_the_page_keeps_the_path_the_run_recorded_beside_each_replay(explorer_page):
    out, run_dir = explorer_page
    container, archive = page_data(out)["containers"][0], rundir.read_archive(run_dir)
    observation = archive["observation"]  # AURORA keeps its members' observations
    assert container["recorded_points"] == observation.shape[1] > 0
    for member, episode in enumerate(container["episode"]):
        recorded = decoded(container["recorded"][episode], 2)
        # The hexapod's observation: the 12 controlled joints, then the torso's x and y.
        np.testing.assert_allclose(recorded, observation[member, :, 12:14], atol=1e-3, rtol=1e-3)
    # The episodes are replayed with brax, the run was mujoco: they part, but by a measured amount.
    apart = np.asarray(container["apart"], float)
    assert len(apart) == len(container["episodes"]) and np.isfinite(apart).all() and (apart >= 0).all()


def test_the_page_asks_the_network_for_nothing(explorer_page):
    text = explorer_page[0].read_text()
    assert "default-src 'none'" in text
    assert not re.search(r"""(src|href)=["']?(https?:)?//""", text)


def test_explore_refuses_an_existing_page_and_a_bad_limit(explorer_page, tmp_path):
    out, run_dir = explorer_page
    before = out.read_bytes()
    result = runner.invoke(app, ["explore", str(run_dir), "--out", str(out)])
    assert result.exit_code == 2 and "already exists" in result.output and out.read_bytes() == before
    result = runner.invoke(app, ["explore", str(run_dir), "--out", str(tmp_path / "p.html"), "--limit", "0"])
    assert result.exit_code == 2 and "--limit must be at least 1, not 0" in result.output
    assert not (tmp_path / "p.html").exists()
    result = runner.invoke(app, ["explore", str(tmp_path), "--out", str(tmp_path / "p.html")])
    assert result.exit_code == 2 and "holds no finished run directories" in result.output


def test_a_click_plays_the_cell_s_policy_and_the_slider_hides_cells(explorer_page, tmp_path, registry):
    require_browser(playwright=True)
    from matplotlib.image import imread
    from playwright.sync_api import sync_playwright

    out, run_dir = explorer_page
    archive = rundir.read_archive(run_dir)
    grids = model.task_grids(model.find_runs(run_dir, registry))
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=chromium(),
            args=list(CHROMIUM_WEBGL_FLAGS),
        )
        context = browser.new_context(offline=True, viewport={"width": 1400, "height": 1100})
        requests = []
        context.on("request", lambda request: requests.append(request.url))
        page = context.new_page()
        errors = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.goto(out.as_uri())
        page.wait_for_function("window.explorer && window.explorer.ready", timeout=30_000)
        task = page.evaluate("explorer.state.task")
        fitness, cells = archive[f"task_fitness/{task}"], page.evaluate(f"explorer.data.containers[0].cells.{task}")
        width = page.evaluate(f"explorer.data.tasks.{task}.width")

        # Click the cell of the fittest policy: the panel names it and the viewer draws the robot.
        member = int(np.nanargmax(np.where(np.asarray(cells) >= 0, fitness, -np.inf)))
        x, y = page.evaluate(f"explorer.cellCentre('left', {cells[member] % width}, {cells[member] // width})")
        page.mouse.click(x, y)
        page.wait_for_function("window.explorer.framesDrawn > 3", timeout=30_000)
        assert page.evaluate("explorer.selected.member") == member
        panel = page.inner_text("#policy")
        assert f"policy {member} of {len(fitness)}" in panel
        assert f"aurora show {run_dir} --index {member}" in panel
        assert "the run's own path (dashed) ends" in panel
        recorded = page.evaluate("explorer.selected.recorded")
        np.testing.assert_allclose(recorded, archive["observation"][member, :, 12:14], atol=1e-3, rtol=1e-3)
        shot = tmp_path / "viewer.png"
        page.locator("#viewer").screenshot(path=str(shot))
        pixels = imread(shot)[..., :3]
        # The sky and the floor are grey; the robot is the one coloured thing in the view.
        coloured = (pixels.max(axis=2) - pixels.min(axis=2)) > 0.1
        assert coloured.mean() > 0.02, f"{coloured.sum()} coloured pixels: the robot is not drawn (or is tiny)"

        # Move the slider: the cells left are those whose best fitness is above the minimum.
        counts = []
        for position in (0, 400, 800):
            page.evaluate(f"""(() => {{ const s = document.getElementById('min-fitness'); s.value = {position};
                              s.dispatchEvent(new Event('input')); }})()""")
            minimum = page.evaluate("explorer.threshold()")
            shown = page.evaluate("explorer.shownCells('left')")
            grid = grids[task]
            expected = metrics.coverage(
                archive[f"task_bd/{task}"],
                fitness,
                grid.low,
                grid.high,
                grid.shape,
                -np.inf if minimum is None else minimum,
            )
            assert shown == expected, (position, minimum)
            counts.append(shown)
        assert counts[0] > counts[2], counts
        browser.close()
    assert not errors, errors
    assert all(url.startswith(("file:", "data:", "blob:")) for url in requests), requests


def test_a_mujoco_run_is_drawn_by_mujoco_and_every_replay_is_its_own_bit_for_bit(tiny_ae_run, tmp_path):
    """No --sim: the run's own simulator draws it (the mujoco hexapod is Drawable), every
    kept episode's run-task fitness is the archive's to the last bit, and each replay
    ends where the run recorded."""
    out = tmp_path / "own.html"
    result = runner.invoke(app, ["explore", str(tiny_ae_run.run_dir), "--out", str(out)])
    assert result.exit_code == 0, result.output
    data = page_data(out)
    size = len(rundir.read_archive(tiny_ae_run.run_dir)["genotype"])
    assert data["layout"]["kind"] == "shapes"
    assert data["replay"] == {
        "identical": size,
        "agreeing": size,
        "scored": size,
        "tolerance": 0.01,
        "own_simulator": True,
    }
    apart = np.asarray(data["containers"][0]["apart"], float)
    assert len(apart) == size and apart.max() < 1e-6, apart.max()


def test_a_cross_simulator_replay_is_labelled_as_one(explorer_page):
    out, _ = explorer_page
    assert page_data(out)["replay"]["own_simulator"] is False
    assert "a cross-simulator replay: not the runs' own simulation" in out.read_text()


def test_a_run_re_evaluated_under_noise_colours_cells_by_stay_and_shows_the_spread(tiny_ae_run, tmp_path):
    run_dir = tmp_path / "noisy"
    shutil.copytree(tiny_ae_run.run_dir, run_dir)
    reevaluated = runner.invoke(
        app, ["reevaluate", str(run_dir), "--samples", "2", "--noise", "genotype=1e-3", "--limit", "6"]
    )
    assert reevaluated.exit_code == 0, reevaluated.output
    out = tmp_path / "page.html"
    result = runner.invoke(app, ["explore", str(run_dir), "--out", str(out)])
    assert result.exit_code == 0, result.output
    container = page_data(out)["containers"][0]
    label = "genotype=0.001-k2-b8"
    spread = container["spread"][label]
    members = np.load(run_dir / "reevaluations" / f"{label}.npz")
    assert spread["samples"] == 2 and spread["members"] == 6
    for task, stay in spread["stay"].items():
        np.testing.assert_allclose(stay[:6], members[f"stay/{task}"], atol=5e-3)
        assert stay[6:] == [None] * (container["size"] - 6)
        np.testing.assert_allclose(spread["fitness_median"][task][:6], members[f"fitness_median/{task}"], rtol=1e-2)

    require_browser(playwright=True)
    from playwright.sync_api import sync_playwright

    task = "nav"
    cells, fitness = container["cells"][task], container["fitness"][task]
    best: dict[int, int] = {}
    for member, (cell, value) in enumerate(zip(cells, fitness, strict=True)):
        if cell >= 0 and value is not None and (cell not in best or value > fitness[best[cell]]):
            best[cell] = member
    reevaluated_member = min(m for m in best.values() if m < 6)
    other = max(best.values())
    assert other >= 6
    with sync_playwright() as playwright:
        browser, page, errors = opened_page(playwright, out)
        page.select_option("#task", task)
        page.select_option("#colour", label)
        width = page.evaluate(f"explorer.data.tasks.{task}.width")

        def pixel(member):
            x, y = page.evaluate(f"explorer.cellCentre('left', {cells[member] % width}, {cells[member] // width})")
            box = page.evaluate(
                "(() => { const b = document.getElementById('grid-left').getBoundingClientRect(); "
                "return [b.left, b.top]; })()"
            )
            colour = page.evaluate(
                f"Array.from(document.getElementById('grid-left').getContext('2d')"
                f".getImageData({int(x - box[0])}, {int(y - box[1])}, 1, 1).data)"
            )
            return (x, y), colour[:3]

        _, grey = pixel(other)
        assert grey == [204, 204, 204]  # not re-evaluated
        centre, coloured = pixel(reevaluated_member)
        assert coloured != [204, 204, 204]
        page.mouse.click(*centre)
        panel = page.inner_text("#policy")
        assert f"under {label} (2 samples)" in panel
        browser.close()
    assert not errors, errors


SOLIDS_ROBOT = Path(__file__).parents[1] / "data" / "solids_robot.xml"


def test_a_robot_s_cylinders_ellipsoids_and_mesh_are_drawn_as_themselves_in_the_browser(tmp_path):
    require_browser(playwright=True)
    from matplotlib.image import imread
    from playwright.sync_api import sync_playwright

    run_dir, out = tmp_path / "solids", tmp_path / "solids.html"
    common = ["--sim", "mujoco", "-o", f"sim.model={SOLIDS_ROBOT}", "-o", "sim.episode_steps=10"]
    ran = runner.invoke(
        app,
        ["run", *common, "--descriptor", "hc", "--task", "nav", "--iterations", "2", "--batch-size", "8"]
        + ["--out", str(run_dir)],
    )
    assert ran.exit_code == 0, ran.output
    explored = runner.invoke(app, ["explore", str(run_dir), "--out", str(out)])
    assert explored.exit_code == 0, explored.output
    layout = page_data(out)["layout"]
    assert (layout["cylinders"], layout["ellipsoids"], layout["boxes"], layout["meshes"]) == (2, 1, 1, 1)
    with sync_playwright() as playwright:
        browser, page, errors = opened_page(playwright, out)
        x, y = page.evaluate(
            "explorer.cellCentre('left', ...(() => { const t = explorer.state.task, "
            "c = explorer.data.containers[0].cells[t].find((v) => v >= 0), "
            "w = explorer.data.tasks[t].width; return [c % w, Math.floor(c / w)]; })())"
        )
        page.mouse.click(x, y)
        page.wait_for_function("window.explorer.framesDrawn > 3", timeout=30_000)
        shot = tmp_path / "viewer.png"
        page.locator("#viewer").screenshot(path=str(shot))
        browser.close()
    assert not errors, errors
    pixels = imread(shot)[..., :3] * 255
    # Each kind in its own colour: a cylinder's near end face unshaded, the ellipsoid at 0.85.
    for name, colour in (("cylinder", (107, 133, 158)), ("ellipsoid", (0.85 * 128, 0.85 * 158, 0.85 * 102))):
        assert (np.abs(pixels - np.array(colour)).max(axis=2) < 4).sum() > 10, f"no {name} drawn"
