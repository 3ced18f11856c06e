"""The progress bar says what runs and in which container, and shows l and the encoder
loss only for runs that have them."""

from types import SimpleNamespace
from typing import cast

import pytest

from aurora_core.assembly.building import assemble
from aurora_core.assembly.config import resolve_config
from aurora_core.protocols import RunView
from aurora_plugins.reporters.progress import ProgressReporter
from tests.helpers import TINY


def shown(registry, descriptor, container="unstructured", task="nav"):
    """The progress bar's text columns for a run of these components (assembled, not run)."""
    values = {k: v for k, v in TINY.items() if not (container == "grid" and k == "target_size")}
    config = resolve_config(
        None, values, {"components": {"descriptor": descriptor, "container": container, "task": task}}
    )
    # The columns read only the config and the components of a RunView.
    run = cast(RunView, SimpleNamespace(config=config, components=assemble(config, registry).components))
    columns = ProgressReporter().columns(run)
    return [column.text_format for column in columns if hasattr(column, "text_format")]


@pytest.mark.parametrize(
    "descriptor, container, task, label, state",
    [
        (
            "ae",
            "unstructured",
            "roll",
            "AURORA · unstructured",
            "archive {task.fields[size]}  l {task.fields[l]}  loss {task.fields[loss]}",
        ),
        ("mes", "unstructured", "nav", "MeS · unstructured", "archive {task.fields[size]}  l {task.fields[l]}"),
        ("hc", "unstructured", "forw", "HC-forw · unstructured", "archive {task.fields[size]}  l {task.fields[l]}"),
        ("hc", "grid", "nav", "HC-nav · grid", "archive {task.fields[size]}"),
    ],
    ids=["aurora", "mes", "hc", "hc-grid"],
)
def test_the_label_names_the_variant_and_container_and_only_what_the_run_has_is_shown(
    registry, descriptor, container, task, label, state
):
    texts = shown(registry, descriptor, container, task)
    assert texts[0] == f"[bold]{label}[/bold] {{task.completed}}/{{task.total}} it"
    assert texts[-1] == state
