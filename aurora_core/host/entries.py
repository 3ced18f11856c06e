"""What a plugin's ``register_<kind>`` hook is handed and what it adds: a registrar,
and one entry per component with its provider. Below both the hook specifications and
the registry, so each names them without importing the other."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

Factory = Callable[..., Any]


@dataclass(frozen=True)
class Provider:
    """Who registered a component: the plugin and the distribution that ships it."""

    plugin: str
    distribution: str | None = None
    version: str | None = None

    def __str__(self) -> str:
        if self.distribution is None:
            return f"plugin {self.plugin!r}"
        return f"plugin {self.plugin!r} ({self.distribution} {self.version})"


@dataclass(frozen=True)
class ComponentEntry:
    """One named component of one kind, and the factory that builds it."""

    kind: str
    name: str
    factory: Factory | str
    summary: str
    provider: Provider

    @property
    def owner(self) -> str:
        """How errors name it: ``task 'walk' from plugin 'tasks' (aurora-qd 0.1.0)``."""
        return f"{self.kind} {self.name!r} from {self.provider}"

    def resolve_factory(self) -> Factory:
        if callable(self.factory):
            return self.factory
        module_name, _, attribute = self.factory.partition(":")
        return getattr(importlib.import_module(module_name), attribute)


class ComponentRegistrar:
    """What a ``register_<kind>`` hook receives: ``add`` components of that kind."""

    def __init__(self, kind: str, provider: Provider):
        self.kind, self._provider = kind, provider
        self.added: list[ComponentEntry] = []

    def add(self, name: str, factory: Factory | str, *, summary: str) -> None:
        """Register ``factory`` under ``name``; ``summary`` is one line for listings."""
        self.added.append(ComponentEntry(self.kind, name, factory, summary, self._provider))
