"""Containers."""

from aurora_core import hookimpl


@hookimpl
def register_container(registry):
    registry.add(
        "unstructured",
        "aurora_plugins.containers.unstructured:UnstructuredContainer",
        summary="Novelty-threshold archive with container-size control",
    )
    registry.add(
        "grid",
        "aurora_plugins.containers.grid:GridContainer",
        summary="MAP-Elites grid, one elite per cell; by default the hand-coded BD's task grid",
    )
