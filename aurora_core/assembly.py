"""Eager validation of a configuration's component names against the registry."""

from __future__ import annotations

import dataclasses

from aurora_core.config import COMPONENT_KINDS, RunConfig
from aurora_core.registry import Registry


def check_component_names(config: RunConfig, registry: Registry) -> None:
    """Raise UnknownComponentError for the first name no installed plugin provides."""
    for key, name in dataclasses.asdict(config.components).items():
        registry.get(COMPONENT_KINDS[key], name)
