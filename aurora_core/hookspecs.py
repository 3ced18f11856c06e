"""The hooks a plugin implements: one ``register_<kind>`` hook per component kind.

Each hook receives a :class:`~aurora_core.registry.ComponentRegistrar` and calls
``registry.add(name, factory, summary=...)`` once per component it provides. A
factory is a callable, or a ``"module:attribute"`` string that is imported only
when the component is built, so listing plugins never imports jax.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from aurora_core.registry import ComponentRegistrar

PROJECT = "aurora"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)

KINDS = (
    "simulator",
    "controller",
    "task",
    "descriptor",
    "encoder",
    "container",
    "selector",
    "variation",
)


@hookspec
def register_simulator(registry: ComponentRegistrar) -> None:
    """Add Simulator factories: physics that rolls policies out."""


@hookspec
def register_controller(registry: ComponentRegistrar) -> None:
    """Add Controller factories: genotype to policy parameters to actions."""


@hookspec
def register_task(registry: ComponentRegistrar) -> None:
    """Add Task factories: fitness and task descriptor of a rollout."""


@hookspec
def register_descriptor(registry: ComponentRegistrar) -> None:
    """Add Descriptor factories: the behavioural descriptor the container uses."""


@hookspec
def register_encoder(registry: ComponentRegistrar) -> None:
    """Add Encoder factories: learned maps from observations to latent codes."""


@hookspec
def register_container(registry: ComponentRegistrar) -> None:
    """Add Container factories: where the population lives."""


@hookspec
def register_selector(registry: ComponentRegistrar) -> None:
    """Add Selector factories: how parents are drawn from the container."""


@hookspec
def register_variation(registry: ComponentRegistrar) -> None:
    """Add Variation factories: how offspring genotypes are made from parents."""
