"""Containers."""

from aurora_core import hookimpl


@hookimpl
def register_container(registry):
    registry.add(
        "unstructured",
        "aurora_plugins.containers.unstructured:UnstructuredContainer",
        summary="Novelty-threshold archive with container-size control",
    )
