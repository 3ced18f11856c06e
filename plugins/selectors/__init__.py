"""Parent selectors."""

from aurora_core import hookimpl


@hookimpl
def register_selector(registry):
    registry.add(
        "uniform",
        "aurora_plugins.selectors.uniform:UniformSelector",
        summary="Parents drawn uniformly from the container",
    )
