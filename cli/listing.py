"""The data and the tables behind ``aurora plugins list`` and ``aurora plugins show``."""

from __future__ import annotations

from typing import Any

from aurora_core.errors import UnknownComponentError
from aurora_core.host.kinds import BY_KEY, BY_NAME
from aurora_core.host.registry import ComponentEntry, Registry


def _provider_fields(entry: ComponentEntry) -> dict[str, Any]:
    return {
        "plugin": entry.provider.plugin,
        "distribution": entry.provider.distribution,
        "version": entry.provider.version,
    }


def plugin_listing(registry: Registry) -> dict[str, list[dict[str, Any]]]:
    """Every component and every broken plugin, as plain JSON-ready data. A name that two
    plugins register is listed once per provider, each with ``conflict_with``."""
    components = []
    for entry in registry.entries():
        rivals = [e.provider.plugin for e in registry.entries_of(entry.kind, entry.name) if e is not entry]
        components.append(
            {
                "kind": entry.kind,
                "name": entry.name,
                **_provider_fields(entry),
                "summary": entry.summary,
                "conflict_with": rivals,
            }
        )
    broken = [
        {
            "plugin": failure.provider.plugin,
            "distribution": failure.provider.distribution,
            "version": failure.provider.version,
            "error": failure.error,
            "partly": failure.partly,
        }
        for failure in registry.broken
    ]
    return {"components": components, "broken": broken}


def _plugin_and_distribution(row: dict[str, Any]) -> str:
    """The entry-point name (what `PLUGIN:NAME` picks with) and the package that ships it."""
    return f"{row['plugin']} ({row['distribution']})" if row["distribution"] else row["plugin"]


def render_plugin_table(listing: dict[str, list[dict[str, Any]]]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="aurora components")
    for column in ("kind", "name", "plugin (distribution)", "version", "summary"):
        table.add_column(column)
    for row in listing["components"]:
        summary = row["summary"]
        if row["conflict_with"]:
            summary = (
                f"[red]conflict: also registered by {', '.join(row['conflict_with'])}; "
                f"pick with {row['plugin']}:{row['name']}[/red]  {summary}"
            )
        table.add_row(
            row["kind"],
            row["name"],
            _plugin_and_distribution(row),
            row["version"] or "-",
            summary,
        )
    console = Console()
    console.print(table)
    if listing["broken"]:
        broken = Table(title="broken plugins", style="red")
        for column in ("plugin", "provider", "version", "error"):
            broken.add_column(column)
        for row in listing["broken"]:
            error = (
                f"partly broken (its other components are listed above): {row['error']}"
                if row["partly"]
                else row["error"]
            )
            broken.add_row(row["plugin"], row["distribution"] or "-", row["version"] or "-", error)
        console.print(broken)


def component_details(registry: Registry, kind_name: str, name: str) -> dict[str, Any]:
    """One component's provider, summary, options (type and default) and the arguments
    the run supplies. Imports the component's module."""
    from aurora_core.assembly.contracts import blamed_on
    from aurora_core.host.options import REQUIRED, option_specs

    kind = BY_NAME.get(kind_name) or BY_KEY.get(kind_name)
    if kind is None:
        raise UnknownComponentError("component kind", kind_name, BY_NAME)
    entry = registry.get(kind.name, name)
    with blamed_on(entry.owner, "to import its factory"):
        factory = entry.resolve_factory()
    specs, open_ended = option_specs(factory, kind)
    return {
        "kind": kind.name,
        "name": entry.name,
        **_provider_fields(entry),
        "summary": entry.summary,
        "options": [
            {
                "name": spec.name,
                "type": spec.type_name,
                "default": None if spec.default is REQUIRED else spec.default,
                "required": spec.default is REQUIRED,
            }
            for spec in specs
        ],
        "accepts_other_options": open_ended,
        "supplied_by_the_run": list(kind.context),
        # Only the settings this factory takes: a grid container has no target size.
        "run_settings": [
            setting for setting in kind.run_settings if open_ended or any(spec.name == setting for spec in specs)
        ],
        "options_section": f"[options.{kind.key}]",
    }


def render_component_details(details: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console()
    provider = details["distribution"] or details["plugin"]
    console.print(
        f"[bold]{details['kind']} {details['name']}[/bold] from {provider} "
        f"{details['version'] or ''}: {details['summary']}",
        highlight=False,
    )
    key = details["options_section"][len("[options.") : -1]
    table = Table(title=escape(f"options: {details['options_section']} in a config file, or -o {key}.OPTION=VALUE"))
    for column in ("option", "type", "default"):
        table.add_column(column)
    for option in details["options"]:
        table.add_row(option["name"], option["type"], "required" if option["required"] else repr(option["default"]))
    console.print(table)
    for setting in details["run_settings"]:
        console.print(
            f"{setting} is also the run setting --{setting.replace('_', '-')}; the two are one value (docs/plugins.md)",
            highlight=False,
        )
    if details["supplied_by_the_run"]:
        console.print("supplied by the run: " + ", ".join(details["supplied_by_the_run"]), highlight=False)
    if details["accepts_other_options"]:
        console.print("also accepts options it does not declare (**options)")
