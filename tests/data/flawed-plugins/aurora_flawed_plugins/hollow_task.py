"""A task class with none of the Task protocol's attributes."""

from aurora_core import hookimpl


class HollowTask:
    pass


@hookimpl
def register_task(registry):
    registry.add("hollow", HollowTask, summary="a task with no attributes")
