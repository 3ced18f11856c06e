"""The import contracts of pyproject.toml hold on the real tree, and each of the layout's
contracts fails on a tree with one planted violation: a contract that cannot fail
checks nothing."""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")
# Every module a contract names, as an empty package of a stand-in tree.
PACKAGES = (
    "aurora_core",
    "aurora_core.algorithm",
    "aurora_core.host",
    "aurora_core.assembly",
    "aurora_core.runs",
    "aurora_core.testing",
    "aurora_core.api",
    "aurora_core.protocols",
    "aurora_core.records",
    "aurora_core.errors",
    "aurora_core.grids",
    "aurora_core.archive",
    "aurora_core.deprecation",
    "aurora_core.moved_modules",
    "aurora_core.plugin_api",
    "aurora_plugins",
    "aurora_plugins.reporters",
    "aurora_tasks",
    "aurora_studies",
    *(
        f"aurora_studies.{name}"
        for name in (
            "report",
            "explore",
            "tables",
            "figures",
            "show",
            "claims",
            "model",
            "statistics",
            "sweep",
            "pictures",
            "compact",
        )
    ),
    "aurora_cli",
)


def contracts_config():
    """pyproject.toml's [tool.importlinter], as the stand-alone .importlinter file lint-imports reads."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]

    def value(item):
        return "\n    " + "\n    ".join(item) if isinstance(item, list) else str(item)

    lines = ["[importlinter]", *(f"{key} = {value(item)}" for key, item in config.items() if key != "contracts")]
    for index, contract in enumerate(config["contracts"]):
        lines += ["", f"[importlinter:contract:{index}]", *(f"{key} = {value(item)}" for key, item in contract.items())]
    return "\n".join(lines) + "\n"


def lint(tree: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(tree / ".importlinter"), "--no-cache"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tree,
        env={"PYTHONPATH": str(tree)},
    )


def stand_in_tree(tmp_path: Path, planted: tuple[str, str] | None) -> Path:
    for package in PACKAGES:
        folder = tmp_path.joinpath(*package.split("."))
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "__init__.py").write_text("")
    # The one import a contract lets through must exist, or lint-imports reports it as stale.
    (tmp_path / "aurora_core" / "runs" / "rundir.py").write_text("")
    (tmp_path / "aurora_plugins" / "reporters" / "run_directory.py").write_text("import aurora_core.runs.rundir\n")
    if planted is not None:
        module, imported = planted
        tmp_path.joinpath(*module.split(".")).with_suffix(".py").write_text(f"import {imported}\n")
    (tmp_path / ".importlinter").write_text(contracts_config())
    return tmp_path


def test_the_real_tree_keeps_every_contract():
    result = subprocess.run([str(LINT_IMPORTS), "--no-cache"], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert result.returncode == 0, result.stdout[-3000:]
    assert "0 broken" in result.stdout


def test_the_stand_in_tree_keeps_every_contract(tmp_path):
    result = lint(stand_in_tree(tmp_path, None))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


@pytest.mark.parametrize(
    ("module", "imported", "contract"),
    [
        ("aurora_core.runs.planted", "aurora_studies", "The core imports no plugin, task, study or command line"),
        ("aurora_plugins.planted", "aurora_studies", "Plugins and tasks import no study and no command line"),
        ("aurora_tasks.planted", "aurora_cli", "Plugins and tasks import no study and no command line"),
        ("aurora_studies.planted", "aurora_plugins", "The studies import no plugin, task or command line"),
        (
            "aurora_core.algorithm.planted",
            "aurora_core.runs",
            "Runs above assembly above the plugin host and the algorithm",
        ),
        (
            "aurora_plugins.planted",
            "aurora_core.records",
            "Plugins and tasks import the core only through its plugin API",
        ),
        ("aurora_tasks.planted", "aurora_core.runs", "Plugins and tasks import the core only through its plugin API"),
        ("aurora_core.grids.planted", "aurora_core.algorithm", "The plugin API's types sit below the algorithm"),
        (
            "aurora_studies.model.planted",
            "aurora_studies.report",
            "The studies in layers: the commands above the readings above the data model",
        ),
    ],
)
def test_a_planted_violation_breaks_its_contract(tmp_path, module, imported, contract):
    result = lint(stand_in_tree(tmp_path, (module, imported)))
    assert result.returncode != 0, result.stdout[-3000:]
    assert " ".join(f"{contract} BROKEN".split()) in " ".join(result.stdout.split()), result.stdout[-3000:]


def test_a_plugin_may_reach_the_core_through_the_plugin_api(tmp_path):
    tree = stand_in_tree(tmp_path, ("aurora_core.plugin_api.names", "aurora_core.records"))
    (tree / "aurora_plugins" / "uses_the_api.py").write_text("import aurora_core.plugin_api.names\n")
    result = lint(tree)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
