"""The hooks a plugin implements: one ``register_<kind>`` hook per kind of
:data:`aurora_core.kinds.KINDS` (``register_simulator``, ``register_controller``,
``register_task``, ``register_descriptor``, ``register_encoder``,
``register_container``, ``register_selector``, ``register_variation``).

Each hook receives a :class:`~aurora_core.registry.ComponentRegistrar` and calls
``registry.add(name, factory, summary=...)`` once per component it provides. A
factory is a callable, or a ``"module:attribute"`` string that is imported only
when the component is built, so listing plugins never imports jax.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

from aurora_core.kinds import KINDS

if TYPE_CHECKING:
    from aurora_core.registry import ComponentRegistrar

PROJECT = "aurora"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


def _register_hook(kind_name: str, role: str):
    def register(registry: ComponentRegistrar) -> None: ...

    register.__name__ = register.__qualname__ = f"register_{kind_name}"
    register.__doc__ = f"Add {kind_name} factories: {role}."
    return hookspec(register)


for _kind in KINDS:
    globals()[f"register_{_kind.name}"] = _register_hook(_kind.name, _kind.role)
del _kind
