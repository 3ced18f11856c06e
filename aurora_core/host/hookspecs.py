"""The hooks a plugin implements: one ``register_<kind>`` hook per kind of component
(aurora_core.host.kinds.KINDS; a test checks that the two agree).

Each hook receives a ``ComponentRegistrar`` and calls
``registry.add(name, factory, summary=...)`` once per component it provides. A factory
is a callable, or a ``"module:attribute"`` string that is imported only when the
component is built, so listing plugins never imports jax.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from aurora_core.host.entries import ComponentRegistrar

PROJECT = "aurora"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def register_simulator(registry: ComponentRegistrar) -> None:
    """Add simulator factories: physics that rolls policies out."""


@hookspec
def register_controller(registry: ComponentRegistrar) -> None:
    """Add controller factories: genotype to policy parameters to actions, sized from the simulator."""


@hookspec
def register_task(registry: ComponentRegistrar) -> None:
    """Add task factories: fitness and task descriptor of a rollout; the run's task gives the container's fitness."""


@hookspec
def register_descriptor(registry: ComponentRegistrar) -> None:
    """Add descriptor factories: the behavioural descriptor the container uses."""


@hookspec
def register_encoder(registry: ComponentRegistrar) -> None:
    """Add encoder factories: a learned map from observations to latent codes, used by the ae descriptor."""


@hookspec
def register_container(registry: ComponentRegistrar) -> None:
    """Add container factories: where the population lives."""


@hookspec
def register_selector(registry: ComponentRegistrar) -> None:
    """Add selector factories: how parents are drawn from the container."""


@hookspec
def register_variation(registry: ComponentRegistrar) -> None:
    """Add variation factories: how offspring genotypes are made from parents."""


@hookspec
def register_reporter(registry: ComponentRegistrar) -> None:
    """Add reporter factories: what a run writes and shows as it goes: files, loggers, progress."""
