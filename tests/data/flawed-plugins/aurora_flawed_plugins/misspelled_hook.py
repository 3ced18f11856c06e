"""A plugin that implements register_tasks, a hook that does not exist."""

from aurora_core import hookimpl


@hookimpl
def register_tasks(registry):
    registry.add("typo-task", "builtins:object", summary="never registered")
