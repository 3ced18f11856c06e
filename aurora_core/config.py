"""The typed run configuration, its presets, and the layering preset < file < flags.

Everything here is validated before anything is compiled, and imports no jax.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aurora_core.errors import ConfigError

COMPONENT_KINDS = {
    "sim": "simulator",
    "controller": "controller",
    "task": "task",
    "descriptor": "descriptor",
    "encoder": "encoder",
    "container": "container",
    "selector": "selector",
    "variation": "variation",
}


@dataclass(frozen=True)
class Components:
    """The component chosen for each kind, by registered name."""

    sim: str = "brax"
    controller: str = "mlp"
    task: str = "roll"
    descriptor: str = "ae"
    encoder: str = "conv-ae"
    container: str = "unstructured"
    selector: str = "uniform"
    variation: str = "polynomial"


@dataclass(frozen=True)
class RunConfig:
    """Everything a run needs, resolved from preset, config file and flags."""

    preset: str = "quick"
    components: Components = field(default_factory=Components)
    iterations: int = 100
    batch_size: int = 64
    target_size: int | None = None
    latent_dim: int = 10
    seed: int = 0
    log_every: int = 10
    out: str | None = None
    options: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    def resolved_target_size(self, task_default: int) -> int:
        return self.target_size if self.target_size is not None else task_default

    def component_options(self, key: str) -> dict[str, Any]:
        return dict(self.options.get(key, {}))

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


PRESETS: dict[str, dict[str, Any]] = {
    # quick: 6,528 evaluations, about 2 minutes on the 2-core CPU with --sim mujoco and
    # 6 with brax (docs/benchmarks.md). Its size control is 4x the original's gain: at
    # the original's, l moves by at most ~1 % an iteration and a 100-iteration run ends
    # before the container settles (HC-roll: 38 % over target; docs/deviations.md).
    "quick": {"iterations": 100, "batch_size": 64, "log_every": 5, "target_size": 1000,
              "options": {"container": {"size_gain": 0.1}}},
    "paper": {"iterations": 15_000, "batch_size": 128, "log_every": 50},
}
POSITIVE_INTEGERS = ("iterations", "batch_size", "latent_dim", "log_every")
TOP_LEVEL_KEYS = {f.name for f in dataclasses.fields(RunConfig)} - {"preset"}


def _check_keys(where: str, given: Mapping[str, Any], valid: set[str]) -> None:
    for key in given:
        if key not in valid:
            raise ConfigError(f"unknown key {key!r} in {where}; valid keys: {', '.join(sorted(valid))}")


def read_config_file(path: Path) -> dict[str, Any]:
    """Parse a TOML run configuration, naming the file in every error."""
    try:
        text = path.read_text()
    except OSError as error:
        raise ConfigError(f"cannot read config file {str(path)!r}: {error.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {error}") from None
    _check_keys(f"config file {str(path)!r}", data, TOP_LEVEL_KEYS | {"preset"})
    return data


def resolve_config(
    preset: str | None = None,
    file_values: Mapping[str, Any] | None = None,
    flag_values: Mapping[str, Any] | None = None,
) -> RunConfig:
    """Layer flags over the config file over the preset, then validate the result."""
    file_values = dict(file_values or {})
    flag_values = {k: v for k, v in (flag_values or {}).items() if v is not None}
    chosen = preset or file_values.pop("preset", None) or "quick"
    file_values.pop("preset", None)
    if chosen not in PRESETS:
        raise ConfigError(f"unknown preset {chosen!r}; valid presets: {', '.join(PRESETS)}")

    merged: dict[str, Any] = {"preset": chosen}
    components = {}
    options: dict[str, dict[str, Any]] = {}
    for layer in (PRESETS[chosen], file_values, flag_values):
        layer = dict(layer)
        layer_components = layer.pop("components", {}) or {}
        _check_keys("components", layer_components, set(COMPONENT_KINDS))
        components.update(layer_components)
        for key, values in (layer.pop("options", {}) or {}).items():
            if key not in COMPONENT_KINDS:
                raise ConfigError(
                    f"unknown options section {key!r}; valid sections: {', '.join(COMPONENT_KINDS)}"
                )
            options.setdefault(key, {}).update(values)
        merged.update(layer)
    _check_keys("the configuration", {k: v for k, v in merged.items() if k != "preset"}, TOP_LEVEL_KEYS)
    config = RunConfig(**{**merged, "components": Components(**components), "options": options})
    validate(config)
    return config


def require_positive_integers(source: Any, names: tuple[str, ...]) -> None:
    """Raise ConfigError for the first attribute of ``source`` that is not an integer >= 1."""
    for name in names:
        value = getattr(source, name)
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ConfigError(f"{name} must be a positive integer, got {value!r}")


def validate(config: RunConfig) -> None:
    """Raise ConfigError naming the first invalid value and what would be valid."""
    require_positive_integers(config, POSITIVE_INTEGERS)
    if config.target_size is not None and (
        not isinstance(config.target_size, int) or config.target_size < 2
    ):
        raise ConfigError(f"target_size must be an integer of at least 2, got {config.target_size!r}")
    if not isinstance(config.seed, int) or isinstance(config.seed, bool):
        raise ConfigError(f"seed must be an integer, got {config.seed!r}")
    for key, name in dataclasses.asdict(config.components).items():
        if not isinstance(name, str) or not name:
            raise ConfigError(f"components.{key} must be a component name, got {name!r}")
