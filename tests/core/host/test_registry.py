"""The plugin host, exercised with throwaway plugins on fresh plugin managers."""

import inspect
from types import SimpleNamespace

import pytest

from aurora_core import hookimpl
from aurora_core.errors import DuplicateComponentError, UnknownComponentError
from aurora_core.host import hookspecs
from aurora_core.host.kinds import KINDS
from aurora_core.host.registry import load_registry


def make_plugin(**hooks):
    return SimpleNamespace(**{name: hookimpl(function) for name, function in hooks.items()})


def selector_plugin(name="toy", factory=lambda **options: ("built", options)):
    def register_selector(registry):
        registry.add(name, factory, summary="a toy selector")

    return make_plugin(register_selector=register_selector)


def test_registered_component_is_built_by_name_with_options():
    registry = load_registry([("toy-plugin", selector_plugin())], entry_point_group=None)
    assert registry.names("selector") == ["toy"]
    assert registry.create("selector", "toy", size=3) == ("built", {"size": 3})
    assert registry.get("selector", "toy").provider.plugin == "toy-plugin"


def test_string_factory_is_imported_only_when_built():
    registry = load_registry([("lazy", selector_plugin(factory="collections:OrderedDict"))], entry_point_group=None)
    assert registry.create("selector", "toy", a=1) == {"a": 1}


def test_unknown_name_lists_installed_names():
    registry = load_registry([("a", selector_plugin("alpha")), ("b", selector_plugin("beta"))], entry_point_group=None)
    with pytest.raises(UnknownComponentError) as caught:
        registry.get("selector", "gamma")
    message = str(caught.value)
    assert "'gamma'" in message and "alpha, beta" in message


def test_unknown_kind_lists_kinds():
    registry = load_registry(entry_point_group=None)
    with pytest.raises(UnknownComponentError, match="simulator"):
        registry.names("robot")


def test_duplicate_name_loads_both_and_only_the_bare_name_fails():
    registry = load_registry(
        [("first", selector_plugin(factory=lambda: "one")), ("second", selector_plugin(factory=lambda: "two"))],
        entry_point_group=None,
    )
    assert [e.provider.plugin for e in registry.entries_of("selector", "toy")] == ["first", "second"]
    with pytest.raises(DuplicateComponentError) as caught:
        registry.get("selector", "toy")
    message = str(caught.value)
    assert "'first'" in message and "'second'" in message and "'toy'" in message
    assert "first:toy or second:toy" in message


def test_qualified_name_picks_one_provider():
    registry = load_registry(
        [("first", selector_plugin(factory=lambda: "one")), ("second", selector_plugin(factory=lambda: "two"))],
        entry_point_group=None,
    )
    assert registry.create("selector", "second:toy") == "two"
    assert registry.create("selector", "first:toy") == "one"
    with pytest.raises(UnknownComponentError, match="third:toy"):
        registry.get("selector", "third:toy")


def test_unknown_name_mentions_the_plugins_that_failed_to_load():
    plugin = make_plugin(register_selectors=lambda registry: None)
    registry = load_registry([("typo", plugin), ("good", selector_plugin())], entry_point_group=None)
    with pytest.raises(UnknownComponentError) as caught:
        registry.get("selector", "typo-selector")
    message = str(caught.value)
    assert "installed selectors: toy" in message
    assert "failed to load" in message and "plugin 'typo'" in message
    assert "register_selectors (did you mean 'register_selector'?)" in message


def test_unknown_name_suggests_the_closest():
    registry = load_registry([("a", selector_plugin("uniform"))], entry_point_group=None)
    with pytest.raises(UnknownComponentError, match="did you mean 'uniform'"):
        registry.get("selector", "unifrom")


def test_plugin_raising_while_registering_is_recorded_and_others_survive():
    def register_selector(registry):
        registry.add("half", lambda: None, summary="registered before the failure")
        raise RuntimeError("registration exploded")

    registry = load_registry(
        [("bad", make_plugin(register_selector=register_selector)), ("good", selector_plugin())],
        entry_point_group=None,
    )
    assert registry.names("selector") == ["toy"]
    assert [b.provider.plugin for b in registry.broken] == ["bad"]
    assert "registration exploded" in registry.broken[0].error


def test_hook_with_unknown_name_is_reported_and_the_plugin_s_other_hooks_are_kept():
    def register_selector(registry):
        registry.add("kept", lambda: None, summary="the correct hook of a plugin with a typo")

    plugin = make_plugin(
        register_robot=lambda registry: None,
        register_selectors=lambda registry: None,
        register_selector=register_selector,
    )
    registry = load_registry([("typo", plugin), ("good", selector_plugin())], entry_point_group=None)
    assert registry.names("selector") == ["kept", "toy"]
    [broken] = registry.broken
    assert broken.provider.plugin == "typo" and broken.partly
    assert "register_robot" in broken.error and "register_selectors (did you mean 'register_selector'?)" in broken.error
    assert "(partly broken)" in str(broken)


def test_a_plugin_with_only_unknown_hooks_is_broken_not_partly():
    registry = load_registry([("typo", make_plugin(register_robot=lambda registry: None))], entry_point_group=None)
    [broken] = registry.broken
    assert not broken.partly and "register_robot" in broken.error


def test_each_load_uses_a_fresh_plugin_manager():
    first = load_registry([("one", selector_plugin("one"))], entry_point_group=None)
    second = load_registry(entry_point_group=None)
    assert first.names("selector") == ["one"]
    assert second.names("selector") == []


def test_builtins_come_from_the_projects_own_entry_points():
    registry = load_registry()
    expected = {
        "simulator": {"brax"},
        "controller": {"mlp"},
        "task": {"nav", "forw", "roll"},
        "descriptor": {"hc", "mes", "ae"},
        "encoder": {"conv-ae"},
        "container": {"unstructured"},
        "selector": {"uniform"},
        "variation": {"polynomial"},
    }
    for kind, names in expected.items():
        assert names <= set(registry.names(kind)), kind
        for name in names:
            assert registry.get(kind, name).provider.distribution == "aurora-qd"


def test_there_is_one_documented_hook_per_kind():
    hooks = [name for name in vars(hookspecs) if name.startswith("register_")]
    assert hooks == [f"register_{kind.name}" for kind in KINDS]
    for kind in KINDS:
        hook = getattr(hookspecs, f"register_{kind.name}")
        assert hook.__doc__ == f"Add {kind.name} factories: {kind.role}."
        assert hasattr(hook, "aurora_spec")  # marked as a pluggy hookspec of the project
        assert list(inspect.signature(hook).parameters) == ["registry"]


def test_the_static_restatements_of_the_kinds_agree_with_the_table():
    import dataclasses

    from aurora_core.algorithm.components import Components
    from aurora_core.assembly.config import ComponentNames

    assert [f.name for f in dataclasses.fields(ComponentNames)] == [kind.key for kind in KINDS]
    component_fields = {f.name for f in dataclasses.fields(Components)}
    assert component_fields >= {kind.key for kind in KINDS if kind.key not in ("sim", "encoder", "reporters")}
