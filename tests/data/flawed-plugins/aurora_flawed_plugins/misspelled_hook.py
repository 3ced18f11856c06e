"""A plugin that implements register_tasks, a hook that does not exist, beside a correct
register_selector: the selector must stay installed."""

from aurora_core import hookimpl


@hookimpl
def register_tasks(registry):
    registry.add("typo-task", "builtins:object", summary="never registered")


@hookimpl
def register_selector(registry):
    registry.add(
        "kept-uniform",
        "aurora_plugins.selectors.uniform:UniformSelector",
        summary="the correct hook of a plugin with a misspelled one",
    )
