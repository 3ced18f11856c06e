"""Each mistake a plugin author makes, installed as a real package: the run that uses
the flawed component exits 2 with one line naming it, its plugin and its
distribution, and no traceback; runs that do not use it keep working."""

import json

import pytest

from aurora_core.algorithm.engine import EVALUATED_ROWS as ROWS
from aurora_core.runs import rundir
from tests.helpers import aurora

from .conftest import ROOT, private_sites

DISTRIBUTION = "aurora-flawed-plugins"
TINY = [
    "--sim",
    "mujoco",
    "--iterations",
    "4",
    "--batch-size",
    "8",
    "--target-size",
    "20",
    "-o",
    "sim.episode_steps=10",
]


@pytest.fixture(scope="module")
def flawed_plugins(tmp_path_factory):
    with private_sites(tmp_path_factory.mktemp("flawed")) as sites:
        sites.install(ROOT / "tests" / "data" / "flawed-plugins", DISTRIBUTION)
        yield


def error_line(result):
    """The one line of the error; asserts exit code 2 and no traceback."""
    assert result.returncode == 2, result.stderr[-3000:]
    assert "Traceback" not in result.stderr + result.stdout
    errors = [line for line in result.stderr.splitlines() if "error" in line.lower()]
    assert len(errors) == 1, result.stderr
    return errors[0]


def names_culprit(line, name, plugin):
    return f"'{name}'" in line and f"plugin '{plugin}'" in line and DISTRIBUTION in line


@pytest.mark.slow
@pytest.mark.parametrize(
    "args, name, plugin, says",
    [
        (["--task", "wide", "--descriptor", "mes"], "wide", "wide-task", f"shape ({ROWS}, 3), expected ({ROWS}, 2)"),
        (["--task", "hollow", "--descriptor", "mes"], "hollow", "hollow-task", "lacks name, needs, descriptor_low"),
        (["--task", "misnamed", "--descriptor", "mes"], "misnamed", "misnamed-task", "Task.name is 'other'"),
        (["--task", "nav", "--encoder", "narrow"], "narrow", "narrow-encoder", "latent_dim = 10"),
    ],
    ids=["bd-wider-than-bounds", "no-attributes", "name-mismatch", "encoder-width"],
)
def test_a_run_using_a_flawed_component_names_it(flawed_plugins, args, name, plugin, says, tmp_path):
    out = tmp_path / "run"
    line = error_line(aurora("run", *TINY, *args, "--out", str(out)))
    assert names_culprit(line, name, plugin), line
    assert says in line, line
    assert not out.exists()


@pytest.mark.slow
def test_a_contested_name_fails_only_the_run_that_uses_it(flawed_plugins):
    line = error_line(aurora("run", *TINY, "--task", "roll"))
    assert "plugin 'tasks' (aurora-qd" in line and "plugin 'second-roll' (aurora-flawed-plugins" in line
    assert "second-roll:roll or tasks:roll" in line  # by plugin name, whatever the install order
    listing = aurora("plugins", "list", "--json")
    assert listing.returncode == 0, listing.stderr
    rolls = [c for c in json.loads(listing.stdout)["components"] if (c["kind"], c["name"]) == ("task", "roll")]
    assert {(c["plugin"], tuple(c["conflict_with"])) for c in rolls} == {
        ("tasks", ("second-roll",)),
        ("second-roll", ("tasks",)),
    }
    table = aurora("plugins", "list")
    assert table.returncode == 0 and "conflict" in table.stdout


@pytest.mark.slow
def test_an_unknown_name_mentions_the_plugin_that_failed_to_load(flawed_plugins):
    line = error_line(aurora("run", *TINY, "--task", "typo-task"))
    assert "unknown task 'typo-task'" in line
    assert names_culprit(line, "typo-task", "misspelled-hook") or (
        "plugin 'misspelled-hook'" in line and "register_tasks" in line
    ), line


@pytest.mark.slow
def test_installed_but_unused_flawed_tasks_are_skipped_and_the_run_works(flawed_plugins, tmp_path):
    out = tmp_path / "run"
    result = aurora("run", *TINY, "--task", "tasks:roll", "--descriptor", "mes", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning: not evaluated")]
    for name in ("wide", "hollow", "misnamed"):
        assert sum(f"task '{name}'" in line for line in warnings) == 1, result.stderr
    assert sum("the run uses tasks:roll" in line for line in warnings) == 1
    skipped = rundir.read_config(out)["skipped"]
    assert len(skipped) == 4 and any("'wide'" in reason for reason in skipped)
    metrics = rundir.read_metrics(out)[-1]
    assert {"coverage/roll", "coverage/nav", "coverage/forw"} <= set(metrics)
    assert not any(name in key for key in metrics for name in ("wide", "hollow", "misnamed"))
    assert rundir.read_config(out)["components"]["task"]["plugin"] == "tasks"
    assert rundir.read_config(out)["components"]["encoder"] is None  # MeS trains none


@pytest.mark.slow
def test_a_run_that_picks_neither_contested_task_evaluates_neither(flawed_plugins, tmp_path):
    out = tmp_path / "run"
    result = aurora("run", *TINY, "--task", "nav", "--descriptor", "hc", "--iterations", "2", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    assert "task 'roll' is registered by" in result.stderr
    assert "coverage/roll" not in rundir.read_metrics(out)[-1]


@pytest.mark.slow
def test_a_misspelled_hook_leaves_the_plugin_s_correct_ones_installed(flawed_plugins):
    listing = aurora("plugins", "list", "--json")
    assert listing.returncode == 0, listing.stderr
    data = json.loads(listing.stdout)
    assert any(
        (c["kind"], c["name"], c["plugin"]) == ("selector", "kept-uniform", "misspelled-hook")
        for c in data["components"]
    )
    [broken] = [b for b in data["broken"] if b["plugin"] == "misspelled-hook"]
    assert broken["partly"] and "register_tasks" in broken["error"] and broken["distribution"] == DISTRIBUTION
    table = aurora("plugins", "list")
    assert "partly broken" in " ".join(table.stdout.split())


@pytest.mark.slow
def test_a_component_failing_mid_run_is_one_line_with_its_traceback_in_error_log_and_no_resume_hint(
    flawed_plugins, tmp_path
):
    out = tmp_path / "run"
    result = aurora("run", *TINY, "--iterations", "12", "--task", "nav", "--encoder", "crashing", "--out", str(out))
    assert result.returncode == 1, result.stderr[-3000:]
    assert "Traceback" not in result.stderr + result.stdout
    [line] = [line for line in result.stderr.splitlines() if "error" in line.lower()]
    assert "encoder 'crashing' from plugin 'crashing-encoder' (aurora-flawed-plugins" in line, line
    assert "KeyError" in line and "a resume would meet it again" in line and "--resume" not in line, line
    assert 'KeyError: "a bug in the encoder\'s training"' in (out / "error.log").read_text()
    assert rundir.read_metrics(out)[-1]["iteration"] == 5  # what ran before it is kept


@pytest.mark.slow
def test_a_sweep_reports_a_run_failing_in_its_own_code_at_once_and_does_not_retry_it(flawed_plugins, tmp_path):
    out = tmp_path / "sweep"
    result = aurora(
        *("sweep", "--out", str(out), "--tasks", "nav", "--variants", "aurora", "--seeds", "2"),
        *(*TINY, "--iterations", "12", "--encoder", "crashing"),
    )
    said = " ".join(result.stderr.split())
    assert result.returncode == 1, result.stderr[-3000:]
    assert said.count("failed: run nav-aurora-0 exited with 1: error: ") == 1, said
    assert "KeyError" in said and "it is not retried" in said
    for seed in (0, 1):
        assert (out / "logs" / f"nav-aurora-{seed}.log").read_text().count("resuming") == 0
