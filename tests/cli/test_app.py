"""The aurora CLI: listing, clean errors, and lazy heavy imports."""

import json
import subprocess
import sys

from typer.testing import CliRunner

from aurora_cli.app import app
from tests.helpers import aurora

runner = CliRunner()

HEAVY_IMPORT_PROBE = """
import sys
from aurora_cli.app import main
sys.argv = ["aurora", *{args!r}]
try:
    main()
except SystemExit:
    pass
print("HEAVY:" + ",".join(m for m in ("jax", "jaxlib", "brax", "flax", "mujoco") if m in sys.modules))
"""


def heavy_modules_imported_by(*args):
    result = subprocess.run(
        [sys.executable, "-c", HEAVY_IMPORT_PROBE.format(args=list(args))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    line = [entry for entry in result.stdout.splitlines() if entry.startswith("HEAVY:")][-1]
    return [m for m in line[len("HEAVY:") :].split(",") if m]


def test_help_imports_no_jax_brax_or_flax():
    assert heavy_modules_imported_by("--help") == []


def test_plugins_list_imports_no_jax_brax_or_flax():
    assert heavy_modules_imported_by("plugins", "list") == []
    assert heavy_modules_imported_by("plugins", "list", "--json") == []


def test_plugins_list_json_shows_every_builtin_with_its_provider():
    result = runner.invoke(app, ["plugins", "list", "--json"])
    assert result.exit_code == 0, result.output
    listing = json.loads(result.output)
    builtins = {(c["kind"], c["name"]) for c in listing["components"] if c["distribution"] == "aurora-qd"}
    for kind in ("simulator", "controller", "task", "descriptor", "encoder", "container", "selector", "variation"):
        assert any(k == kind for k, _ in builtins), kind
    assert ("task", "roll") in builtins and ("descriptor", "ae") in builtins


def test_plugins_list_table_shows_components_with_their_plugin_and_distribution():
    result = runner.invoke(app, ["plugins", "list"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    assert "unstructured" in result.output and "plugin (distribution)" in result.output
    # The entry-point name is what PLUGIN:NAME picks with, beside the package that ships it.
    assert "mlp (aurora-qd)" in result.output and "containers (aurora-qd)" in result.output


def test_run_with_unknown_task_exits_2_and_lists_tasks():
    result = runner.invoke(app, ["run", "--task", "nope"])
    assert result.exit_code == 2
    assert "unknown task 'nope'" in result.output
    assert "forw, nav, roll" in result.output
    assert "Traceback" not in result.output


def test_run_with_bad_preset_exits_2_and_lists_presets():
    result = runner.invoke(app, ["run", "--preset", "huge"])
    assert result.exit_code == 2
    assert "valid presets: quick, paper" in result.output


def test_run_with_missing_config_file_exits_2(tmp_path):
    result = runner.invoke(app, ["run", "--config", str(tmp_path / "absent.toml")])
    assert result.exit_code == 2
    assert "absent.toml" in result.output


def test_console_script_reports_unknown_name_without_traceback():
    result = aurora("run", "--sim", "bullet", timeout=120)
    assert result.returncode == 2
    assert "unknown simulator 'bullet'; installed simulators: brax" in result.stderr
    assert "Traceback" not in result.stderr


def test_plugins_show_prints_options_with_types_and_defaults():
    result = runner.invoke(app, ["plugins", "show", "container", "unstructured"])
    assert result.exit_code == 0, result.output
    assert "size_gain" in result.output and "float" in result.output and "0.025" in result.output
    assert "[options.container]" in result.output and "--target-size" in result.output
    details = json.loads(runner.invoke(app, ["plugins", "show", "encoder", "conv-ae", "--json"]).output)
    assert {"name": "latent_dim", "type": "int", "default": 10, "required": False} in details["options"]
    assert details["distribution"] == "aurora-qd"


def test_plugins_show_accepts_the_config_key_of_a_kind():
    details = json.loads(runner.invoke(app, ["plugins", "show", "sim", "mujoco", "--json"]).output)
    assert details["kind"] == "simulator" and any(o["name"] == "threads" for o in details["options"])


def test_plugins_show_of_an_unknown_kind_or_name_exits_2():
    result = runner.invoke(app, ["plugins", "show", "robot", "x"])
    assert result.exit_code == 2 and "simulator" in result.output
    result = runner.invoke(app, ["plugins", "show", "task", "rol"])
    assert result.exit_code == 2 and "did you mean 'roll'" in result.output


def test_run_with_an_unknown_component_option_exits_2_with_a_suggestion(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", "--sim", "mujoco", "-o", "encoder.latent_dimm=7", "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "unknown option encoder.latent_dimm (did you mean 'latent_dim'?)" in result.output
    assert "Traceback" not in result.output and not out.exists()


def test_run_with_a_malformed_option_exits_2():
    result = runner.invoke(app, ["run", "-o", "latent_dim"])
    assert result.exit_code == 2 and "KIND.OPTION=VALUE" in result.output


def test_run_with_a_flag_and_an_option_that_disagree_exits_2():
    result = runner.invoke(app, ["run", "--latent-dim", "5", "-o", "encoder.latent_dim=7"])
    assert result.exit_code == 2 and "give one of them" in result.output


def test_run_help_has_one_flag_per_kind():
    result = runner.invoke(app, ["run", "--help"])
    from aurora_core.host.kinds import KINDS

    for kind in KINDS:
        assert f"--{kind.key}" in result.output
    assert "-o" in result.output


def test_run_help_shows_every_default():
    import re

    boxed = runner.invoke(app, ["run", "--help"], env={"COLUMNS": "200"}).output
    output = " ".join(re.sub(r"[│╭╮╰╯─]", " ", boxed).split())
    for default in (
        "default brax",
        "default roll",
        "default ae",
        "100 quick, 15,000 paper",
        "64 quick",
        "1,000 quick",
        "(default 10)",
        "(default 0)",
        "(default 50)",
        "default run-directory,tensorboard,progress",
        "runs/<date>-<time>-<task>-<descriptor>",
    ):
        assert default in output, default


def test_run_hides_xla_log_lines_before_jax_starts_unless_asked_for():
    """Programs loaded from the compilation cache make XLA log harmless "E" lines; a run
    sets TF_CPP_MIN_LOG_LEVEL=3 before jax is imported, over the 1 that a parent
    process importing jax exports, unless AURORA_XLA_LOGS asks for the lines."""
    probe = (
        "import os, sys\n"
        "from aurora_cli.app import main\n"
        "sys.argv = ['aurora', 'run', '--preset', 'huge']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('LEVEL:' + os.environ.get('TF_CPP_MIN_LOG_LEVEL', ''), 'jax' in sys.modules)\n"
    )
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("TF_CPP_MIN_LOG_LEVEL", "AURORA_XLA_LOGS")}
    for inherited in ({}, {"TF_CPP_MIN_LOG_LEVEL": "1"}):
        quiet = subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, env={**env, **inherited}
        )
        assert "LEVEL:3 False" in quiet.stdout
    chatty = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        timeout=120,
        env={**env, "TF_CPP_MIN_LOG_LEVEL": "0", "AURORA_XLA_LOGS": "1"},
    )
    assert "LEVEL:0" in chatty.stdout


def test_help_texts_are_reflowed_paragraphs_not_the_docstrings_line_breaks():
    import os

    from aurora_cli.app import app, plugins_app

    for typer_app in (app, plugins_app):
        for command in typer_app.registered_commands:
            for paragraph in (command.help or "").split("\n\n"):
                assert "\n" not in paragraph, (command.name, paragraph)
    shown = aurora("--help", timeout=60, env={**os.environ, "COLUMNS": "120"})
    assert "(PLUGIN:NAME picks one of two providers)" in shown.stdout, shown.stdout
