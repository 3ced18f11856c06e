"""Build a run's components by name and check that they fit together, before compiling."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from aurora_core.config import COMPONENT_KINDS, RunConfig
from aurora_core.errors import AuroraError, ConfigError
from aurora_core.protocols import (
    Container,
    Controller,
    Descriptor,
    Encoder,
    Selector,
    Simulator,
    Task,
    Variation,
)
from aurora_core.registry import Registry


def check_component_names(config: RunConfig, registry: Registry) -> None:
    """Raise UnknownComponentError for the first name no installed plugin provides."""
    for key, name in dataclasses.asdict(config.components).items():
        registry.get(COMPONENT_KINDS[key], name)


@dataclass(frozen=True)
class Assembly:
    """The components of one run. Frozen and hashable, so jitted code may close over it."""

    simulator: Simulator
    controller: Controller
    task: Task
    tasks: tuple[Task, ...]  # every installed task, the run's included
    descriptor: Descriptor
    encoder: Encoder | None
    container: Container
    selector: Selector
    variation: Variation


def _create(registry: Registry, config: RunConfig, key: str, protocol: type, **context: Any) -> Any:
    name = getattr(config.components, key)
    options = {**config.component_options(key), **context}
    try:
        component = registry.create(COMPONENT_KINDS[key], name, **options)
    except TypeError as error:
        raise ConfigError(
            f"{COMPONENT_KINDS[key]} {name!r} rejected its options {sorted(options)}: {error}"
        ) from None
    if not isinstance(component, protocol):
        raise ConfigError(
            f"{COMPONENT_KINDS[key]} {name!r} does not implement the {protocol.__name__} protocol "
            f"(see docs/plugins.md); its provider is {registry.get(COMPONENT_KINDS[key], name).provider}"
        )
    return component


def assemble(config: RunConfig, registry: Registry) -> Assembly:
    """Create every component of ``config`` and check they are compatible."""
    check_component_names(config, registry)
    simulator = _create(registry, config, "sim", Simulator)
    controller = _create(registry, config, "controller", Controller)
    if (controller.input_size, controller.output_size) != (
        simulator.controller_input_size, simulator.action_size,
    ):
        raise ConfigError(
            f"controller {config.components.controller!r} maps {controller.input_size} inputs to "
            f"{controller.output_size} actions, but simulator {config.components.sim!r} provides "
            f"{simulator.controller_input_size} inputs and takes {simulator.action_size} actions"
        )
    tasks = []
    for name in registry.names("task"):
        try:
            options = config.component_options("task") if name == config.components.task else {}
            tasks.append(registry.create("task", name, **options))
        except (AuroraError, TypeError) as error:
            raise ConfigError(f"task {name!r} could not be built: {error}") from None
    task = next(t for t in tasks if t.name == config.components.task)
    target_size = config.resolved_target_size(getattr(task, "default_target_size", 5000))
    encoder = _create(registry, config, "encoder", Encoder, latent_dim=config.latent_dim)
    descriptor = _create(
        registry, config, "descriptor", Descriptor,
        task=task, encoder=encoder, observation_shape=simulator.observation_shape,
    )
    return Assembly(
        simulator=simulator,
        controller=controller,
        task=task,
        tasks=tuple(tasks),
        descriptor=descriptor,
        encoder=descriptor.encoder,
        container=_create(registry, config, "container", Container, target_size=target_size),
        selector=_create(registry, config, "selector", Selector),
        variation=_create(registry, config, "variation", Variation),
    )
