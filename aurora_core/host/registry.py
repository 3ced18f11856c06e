"""The plugin host: loads the ``aurora`` entry points and keeps one typed registry.

Built-in components are declared through this project's own entry points, so they
travel exactly the path a third-party package does. Only this module talks to
pluggy; the rest of the code asks a ``Registry`` for components by name.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from importlib import metadata
from types import ModuleType
from typing import Any

import pluggy

from aurora_core.errors import DuplicateComponentError, UnknownComponentError, did_you_mean
from aurora_core.host import hookspecs
from aurora_core.host.entries import ComponentEntry, ComponentRegistrar, Provider
from aurora_core.host.kinds import KINDS

ENTRY_POINT_GROUP = "aurora"


@dataclass(frozen=True)
class BrokenPlugin:
    """A plugin that failed to import or to register, with the error it raised.
    ``partly``: its other hooks worked, and their components are installed."""

    provider: Provider
    error: str
    details: str
    partly: bool = False

    def __str__(self) -> str:
        return f"{self.provider}{' (partly broken)' if self.partly else ''}: {self.error}"


@dataclass
class Registry:
    """Every installed component by kind and name, and the plugins that broke.

    Two plugins may register the same kind and name: both are listed, and a run
    picks one with the qualified name ``plugin:name``; the bare name is an error
    that names both providers.
    """

    _entries: dict[str, dict[str, list[ComponentEntry]]] = field(
        default_factory=lambda: {kind.name: {} for kind in KINDS}
    )
    broken: list[BrokenPlugin] = field(default_factory=list)

    def _add(self, entry: ComponentEntry) -> None:
        self._entries[entry.kind].setdefault(entry.name, []).append(entry)

    def names(self, kind: str) -> list[str]:
        """The sorted names of the installed components of ``kind``."""
        return sorted(self._kind(kind))

    def entries_of(self, kind: str, name: str) -> list[ComponentEntry]:
        """Every entry registered as ``kind`` ``name`` (more than one: a conflict)."""
        return list(self._kind(kind).get(name, []))

    def providers(self, kind: str, name: str) -> list[ComponentEntry]:
        """``entries_of``, by its 0.2 name, with a warning (aurora_core.deprecation.OLD_FORMS)."""
        from aurora_core.deprecation import deprecated

        deprecated("Registry.providers")
        return self.entries_of(kind, name)

    def get(self, kind: str, name: str) -> ComponentEntry:
        """The entry of ``kind`` called ``name``, or ``plugin:name`` to pick one provider.

        The errors list the installed names and mention the plugins that failed to load,
        or name both providers of a contested name.
        """
        plugin, _, bare = name.rpartition(":")
        entries = self._kind(kind).get(bare, [])
        if plugin:
            entries = [e for e in entries if e.provider.plugin == plugin]
        if not entries:
            installed = [
                n if len(e) == 1 else f"{n} (from {' or '.join(x.provider.plugin for x in e)})"
                for n, e in sorted(self._kind(kind).items())
            ]
            raise UnknownComponentError(kind, name, installed, [str(b) for b in self.broken])
        if len(entries) > 1:
            # By plugin name: the order entry points are found in is the file system's.
            entries = sorted(entries, key=lambda entry: entry.provider.plugin)
            raise DuplicateComponentError(
                kind, bare, [str(e.provider) for e in entries], [e.provider.plugin for e in entries]
            )
        return entries[0]

    def create(self, kind: str, name: str, **options: Any) -> Any:
        """Build the component ``name`` of ``kind`` with its options."""
        return self.get(kind, name).resolve_factory()(**options)

    def entries(self) -> Iterator[ComponentEntry]:
        """Every entry, ordered by kind then name, then provider."""
        for kind in KINDS:
            for name in sorted(self._entries[kind.name]):
                yield from self._entries[kind.name][name]

    def _kind(self, kind: str) -> dict[str, list[ComponentEntry]]:
        if kind not in self._entries:
            raise UnknownComponentError("component kind", kind, self._entries)
        return self._entries[kind]


def _describe_failure(error: BaseException) -> tuple[str, str]:
    summary = f"{type(error).__name__}: {error}"
    return summary, "".join(traceback.format_exception(error))


def _new_plugin_manager() -> pluggy.PluginManager:
    manager = pluggy.PluginManager(hookspecs.PROJECT)
    manager.add_hookspecs(hookspecs)
    return manager


def _provider_of(entry_point: metadata.EntryPoint) -> Provider:
    dist = entry_point.dist
    if dist is None:
        return Provider(entry_point.name)
    return Provider(entry_point.name, dist.name, dist.version)


def load_registry(
    plugins: Iterable[tuple[str, ModuleType | object]] = (),
    *,
    entry_point_group: str | None = ENTRY_POINT_GROUP,
) -> Registry:
    """Build a fresh registry from the entry points of ``entry_point_group``.

    ``plugins`` adds (name, module-or-object) pairs registered directly, which is how
    tests add throwaway plugins; pass ``entry_point_group=None`` to load only those.
    A plugin that fails to import, fails validation or raises while registering is
    recorded in ``Registry.broken`` and leaves the others working.
    """
    registry = Registry()
    manager = _new_plugin_manager()
    candidates: list[tuple[Provider, Callable[[], object]]] = []
    if entry_point_group is not None:
        for entry_point in metadata.entry_points(group=entry_point_group):
            candidates.append((_provider_of(entry_point), entry_point.load))
    for name, plugin in plugins:
        candidates.append((Provider(name), lambda plugin=plugin: plugin))

    providers, misspelled = _registered(manager, candidates, registry)
    _add_components(manager, providers, registry)
    for plugin, error in misspelled.items():
        provider = providers[plugin]
        registered = any(entry.provider == provider for entry in registry.entries())
        registry.broken.append(BrokenPlugin(provider, error, error, partly=registered))
    return registry


def _registered(
    manager: pluggy.PluginManager, candidates: list[tuple[Provider, Callable[[], object]]], registry: Registry
) -> tuple[dict[str, Provider], dict[str, str]]:
    """Each candidate plugin loaded and registered with pluggy (one that fails is
    recorded broken in ``registry``): the providers by plugin name, and what is wrong
    with the hooks of those that implement one that does not exist."""
    providers: dict[str, Provider] = {}
    misspelled: dict[str, str] = {}
    for provider, load in candidates:
        try:
            manager.register(load(), name=provider.plugin)
        except Exception as error:
            if manager.has_plugin(provider.plugin):
                manager.unregister(name=provider.plugin)
            registry.broken.append(BrokenPlugin(provider, *_describe_failure(error)))
            continue
        providers[provider.plugin] = provider
        unknown = _unknown_hooks(manager, provider.plugin)
        if unknown:
            misspelled[provider.plugin] = unknown
    return providers, misspelled


def _add_components(manager: pluggy.PluginManager, providers: dict[str, Provider], registry: Registry) -> None:
    """Every registered plugin's ``register_<kind>`` hooks called, kind by kind, and what
    they register added; a hook that raises leaves its plugin broken, the others working."""
    for kind in KINDS:
        hook = getattr(manager.hook, f"register_{kind.name}")
        for implementation in hook.get_hookimpls():
            provider = providers[implementation.plugin_name]
            registrar = ComponentRegistrar(kind.name, provider)
            try:
                implementation.function(registry=registrar)
            except Exception as error:
                registry.broken.append(BrokenPlugin(provider, *_describe_failure(error)))
                continue
            for entry in registrar.added:
                registry._add(entry)


def _unknown_hooks(manager: pluggy.PluginManager, plugin_name: str) -> str:
    """What is wrong with a plugin's hook implementations that name no hook (a misspelled
    ``register_tasks``), or "" if there are none. pluggy's ``check_pending`` finds the same;
    here the plugin's other hooks are kept."""
    known = [f"register_{k.name}" for k in KINDS]
    unknown = [
        caller.name for caller in manager.get_hookcallers(manager.get_plugin(plugin_name)) or [] if caller.spec is None
    ]
    if not unknown:
        return ""
    return (
        f"implements {', '.join(f'{name}{did_you_mean(name, known)}' for name in unknown)}, "
        f"which is not a hook; the hooks are {', '.join(known)}"
    )
