"""aurora_core.plugin_api: every name it promises resolves, from the module it names,
and importing it stays as light as ``from aurora_core import hookimpl``."""

import importlib
import subprocess
import sys

import pytest

import aurora_core.plugin_api as plugin_api


def test_every_name_of_the_plugin_api_is_the_defining_modules_own():
    assert plugin_api.__all__ == list(plugin_api._DEFINED_IN)
    for name, module in plugin_api._DEFINED_IN.items():
        assert getattr(plugin_api, name) is getattr(importlib.import_module(module), name), name


def test_every_protocol_is_in_the_plugin_api():
    import inspect
    from typing import Protocol

    from aurora_core import protocols

    declared = {
        name
        for name, value in vars(protocols).items()
        if inspect.isclass(value) and Protocol in value.__mro__ and value.__module__ == protocols.__name__
    }
    assert declared <= set(plugin_api.__all__), declared - set(plugin_api.__all__)


def test_an_unknown_name_lists_the_plugin_api():
    with pytest.raises(AttributeError, match=r"no attribute 'Engine'; the plugin API is hookimpl, Controller"):
        plugin_api.Engine  # noqa: B018


def test_importing_the_plugin_api_imports_no_jax():
    code = "import sys, aurora_core.plugin_api; assert 'jax' not in sys.modules, 'jax'"
    result = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]


def test_metrics_grid_still_works_for_one_release_with_a_warning():
    from aurora_core.algorithm import metrics
    from aurora_core.deprecation import AuroraDeprecationWarning

    with pytest.warns(AuroraDeprecationWarning, match=r"uses aurora_core.algorithm.metrics.Grid, deprecated since"):
        assert metrics.Grid is plugin_api.Grid
