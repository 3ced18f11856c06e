"""The deprecation path: aurora 0.1's forms work for one release, with one line naming the plugin."""

import pytest

from aurora_core.deprecation import AuroraDeprecationWarning


def plugin_function(source, name, **namespace):
    """A function defined in a module called ``name``, as a third-party plugin's would be."""
    scope = {"__name__": name, **namespace}
    exec(source, scope)
    return scope["call"]


def test_a_reporter_reading_the_components_off_the_assembly_still_works_and_is_named(tiny_ae_run):
    old_reporter = plugin_function("def call(run):\n    return [t.name for t in run.assembly.tasks]\n",
                                   "aurora_old_reporter.reporter")
    with pytest.warns(AuroraDeprecationWarning) as caught:
        names = old_reporter(tiny_ae_run)
    assert names == [t.name for t in tiny_ae_run.components.tasks]
    message = str(caught[0].message)
    assert message.startswith("aurora_old_reporter.reporter uses Assembly.tasks, deprecated since aurora 0.2")
    assert "removed in 0.3; use assembly.components.tasks" in message and "\n" not in message
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        tiny_ae_run.assembly.nothing  # noqa: B018


def test_sizing_the_mlp_from_a_simulator_class_still_works_and_is_named():
    from aurora_plugins.mlp.controller import MLPController
    from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod

    old_plugin = plugin_function("def call():\n    return MLPController.sized_for(MujocoHexapod)\n",
                                 "aurora_old_robot.controller", MLPController=MLPController,
                                 MujocoHexapod=MujocoHexapod)
    with pytest.warns(AuroraDeprecationWarning, match=r"^aurora_old_robot.controller uses "
                                                      r"MLPController.sized_for\(a simulator class\)"):
        controller = old_plugin()
    assert controller == MLPController.sized_for(MujocoHexapod())
