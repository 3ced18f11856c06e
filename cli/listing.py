"""The data and the table behind ``aurora plugins list``."""

from __future__ import annotations

from typing import Any

from aurora_core.registry import Registry


def plugin_listing(registry: Registry) -> dict[str, list[dict[str, Any]]]:
    """Every component and every broken plugin, as plain JSON-ready data."""
    components = [
        {
            "kind": entry.kind,
            "name": entry.name,
            "plugin": entry.provider.plugin,
            "distribution": entry.provider.distribution,
            "version": entry.provider.version,
            "summary": entry.summary,
        }
        for entry in registry.entries()
    ]
    broken = [
        {
            "plugin": failure.provider.plugin,
            "distribution": failure.provider.distribution,
            "version": failure.provider.version,
            "error": failure.error,
        }
        for failure in registry.broken
    ]
    return {"components": components, "broken": broken}


def render_plugin_table(listing: dict[str, list[dict[str, Any]]]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="aurora components")
    for column in ("kind", "name", "provider", "version", "summary"):
        table.add_column(column)
    for row in listing["components"]:
        table.add_row(
            row["kind"], row["name"], row["distribution"] or row["plugin"],
            row["version"] or "-", row["summary"],
        )
    console = Console()
    console.print(table)
    if listing["broken"]:
        broken = Table(title="broken plugins", style="red")
        for column in ("plugin", "provider", "version", "error"):
            broken.add_column(column)
        for row in listing["broken"]:
            broken.add_row(row["plugin"], row["distribution"] or "-", row["version"] or "-", row["error"])
        console.print(broken)
