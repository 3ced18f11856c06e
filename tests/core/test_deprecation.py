"""The deprecation path: aurora 0.1's forms work for one release, with one line naming the plugin."""

import pytest

from aurora_core.deprecation import AuroraDeprecationWarning
from aurora_core.errors import ConfigError


def plugin_function(source, name, **namespace):
    """A function defined in a module called ``name``, as a third-party plugin's would be."""
    scope = {"__name__": name, **namespace}
    exec(source, scope)
    return scope["call"]


def release(version: str) -> tuple[int, ...]:
    return tuple(int(part) for part in version.split(".")[:2])


def test_no_old_form_outlives_its_release():
    # The release in development is __version__ (0.3.0.dev0 is 0.3's), or the minor
    # after a release: a form it removes must be gone, so this fails on the first commit
    # towards a release until that release's forms are removed, with a CHANGELOG line.
    import aurora_core
    from aurora_core.deprecation import OLD_FORMS

    major, minor = release(aurora_core.__version__)
    developed = (major, minor) if ".dev" in aurora_core.__version__ else (major, minor + 1)
    due = {name: form.removed_in for name, form in OLD_FORMS.items() if release(form.removed_in) <= developed}
    assert not due, f"remove these old forms, due in the release in development: {due}"
    assert all(release(form.since) < release(form.removed_in) for form in OLD_FORMS.values())


def test_the_forms_due_in_0_3_are_gone(tiny_ae_run):
    from aurora_plugins.mlp.controller import MLPController
    from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod

    with pytest.raises(AttributeError, match="no attribute 'tasks'"):
        tiny_ae_run.assembly.tasks  # noqa: B018 -- 0.1's form, removed in 0.3: run.components.tasks
    with pytest.raises(
        ConfigError, match=r"output_scale must be a number .* MLPController.sized_for\(Simulator\(...\)\)"
    ):
        MLPController.sized_for(MujocoHexapod)  # 0.1's class form, removed in 0.3


@pytest.mark.parametrize(
    ("old", "new", "name"),
    [
        ("aurora_core.registry", "aurora_core.host.registry", "load_registry"),
        ("aurora_core.rundir", "aurora_core.runs.rundir", "read_archive"),
        ("aurora_core.config", "aurora_core.assembly.config", "resolve_config"),
        ("aurora_core.engine", "aurora_core.algorithm.replications", "Replications"),
        ("aurora_core.report", "aurora_studies.report", "survey"),
        ("aurora_core.studies.explore", "aurora_studies.explore", "write_explorer"),
    ],
)
def test_a_module_path_that_moved_imports_from_its_old_place_with_one_line_naming_the_importer(
    old, new, name, monkeypatch
):
    import importlib
    import sys

    from aurora_core.moved_modules import MOVED

    for module in [m for m in sys.modules if m == old or m.startswith(old + ".")]:
        monkeypatch.delitem(sys.modules, module)
    importer = plugin_function(
        f"def call():\n    from {old} import {name}\n    return {name}\n", "aurora_old_plugin.tests"
    )
    with pytest.warns(AuroraDeprecationWarning) as caught:
        value = importer()
    assert value is getattr(importlib.import_module(new), name)
    # A module under a moved package (aurora_core.studies.explore) warns for the package too.
    [message] = [str(w.message) for w in caught if f" imports {old}," in str(w.message)]
    assert message.startswith(f"aurora_old_plugin.tests imports {old}, moved in aurora {MOVED[old][0]}")
    assert "removed from there in 0.4; import " in message and new in message.split("; import ")[1]
    assert "\n" not in message


def test_the_assembly_functions_still_import_from_the_package_with_a_warning():
    import aurora_core.assembly
    from aurora_core.assembly.building import assemble

    with pytest.warns(AuroraDeprecationWarning, match="aurora_core.assembly.assemble, deprecated since aurora 0.3"):
        assert aurora_core.assembly.assemble is assemble
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        aurora_core.assembly.nothing  # noqa: B018


def test_a_from_import_of_an_old_name_names_the_importing_module_not_the_import_machinery():
    importer = plugin_function(
        "def call():\n    from aurora_core.assembly import assemble\n", "aurora_old_plugin.build"
    )
    with pytest.warns(AuroraDeprecationWarning) as caught:
        importer()
    messages = [str(w.message) for w in caught if "aurora_core.assembly.assemble" in str(w.message)]
    assert messages, [str(w.message) for w in caught]
    assert all(m.startswith("aurora_old_plugin.build uses") for m in messages), messages
    assert messages[0].startswith("aurora_old_plugin.build uses aurora_core.assembly.assemble, deprecated since")


def test_the_conformance_kit_and_the_assembly_submodules_import_under_warnings_as_errors():
    import subprocess
    import sys

    code = (
        "from aurora_core.assembly import contracts, building, config\n"
        "import aurora_core.testing\n"
        "import aurora_core as aurora\n"
        "aurora.build_components\n"
    )
    result = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]


def test_renamed_names_still_work_for_one_release_with_a_warning(tiny_ae_run, registry):
    import aurora_core as aurora
    from aurora_core.assembly import contracts

    result = aurora.load_run(tiny_ae_run.run_dir)
    with pytest.warns(AuroraDeprecationWarning, match="uses Result.population, deprecated since aurora 0.3"):
        assert result.population is result.arrays
    with pytest.warns(AuroraDeprecationWarning, match="uses Registry.providers, deprecated since aurora 0.3"):
        assert registry.providers("task", "nav") == registry.entries_of("task", "nav")
    with pytest.warns(AuroraDeprecationWarning, match="uses contracts.trace_evaluation"):
        components = tiny_ae_run.components
        owners = {
            "sim": "s",
            "controller": "c",
            "descriptor": "d",
            "encoder": "e",
            "container": "k",
            "selector": "x",
            "variation": "v",
            "task": "t",
        }
        assert contracts.trace_evaluation(components, owners, 4, {t.name: t.name for t in components.tasks}) == {}


def test_the_unstructured_state_imports_by_its_0_2_name_with_one_line_naming_the_importer():
    from aurora_plugins.containers.unstructured import UnstructuredState

    importer = plugin_function(
        "def call():\n    from aurora_plugins.containers.unstructured import ArchiveState\n    return ArchiveState\n",
        "aurora_old_plugin.container",
    )
    with pytest.warns(AuroraDeprecationWarning) as caught:
        assert importer() is UnstructuredState
    assert [str(w.message) for w in caught] == [
        "aurora_old_plugin.container uses aurora_plugins.containers.unstructured.ArchiveState, deprecated since "
        "aurora 0.3 and removed in 0.4; use aurora_plugins.containers.unstructured.UnstructuredState"
    ]
