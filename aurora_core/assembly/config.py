"""The typed run configuration, its presets, and its one resolution: the layering
preset < file < flags for a new run, and a resumed run's own settings under its flags.

Everything here is validated before anything is compiled, and imports no jax.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aurora_core.errors import ConfigError, bare_name, did_you_mean, require_positive_integers, setting
from aurora_core.host.kinds import BY_KEY, BY_NAME, KINDS

RUN_SETTINGS = {setting: kind.key for kind in KINDS for setting in kind.run_settings}


@dataclass(frozen=True)
class ComponentNames:
    """The component chosen for each kind, by registered name (`plugin:name` picks one
    of two providers): one field per kind of aurora_core.host.kinds, with its default
    (a test checks that they agree)."""

    sim: str = "brax"
    controller: str = "mlp"
    task: str = "roll"
    descriptor: str = "ae"
    encoder: str = "conv-ae"
    container: str = "unstructured"
    selector: str = "uniform"
    variation: str = "polynomial"
    reporters: tuple[str, ...] = ("run-directory", "tensorboard", "progress")


@dataclass(frozen=True)
class RunConfig:
    """Everything a run needs, resolved from preset, config file and flags."""

    preset: str = "quick"
    components: ComponentNames = field(default_factory=ComponentNames)
    iterations: int = 100
    batch_size: int = 64
    target_size: int | None = None
    latent_dim: int = 10
    seed: int = 0
    log_every: int = 10
    checkpoint_every: int = 50
    # Search under noise (docs/reevaluation.md): each policy evaluated ``samples``
    # times under ``noise`` (a perturbation's name -> its standard deviation).
    samples: int = 1
    noise: Mapping[str, float] = field(default_factory=dict)
    out: str | None = None
    options: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    # The settings whose value is the preset's, not the config file's or a flag's: a
    # preset's target_size is left out for a container without size control, a user's
    # is an error there.
    preset_settings: tuple[str, ...] = ()

    def resolved_target_size(self, task_default: int) -> int:
        return self.target_size if self.target_size is not None else task_default

    def component_options(self, key: str) -> dict[str, Any]:
        """The ``[options.<key>]`` of a kind, its run settings (latent_dim, target_size) excluded."""
        return dict(self.options.get(key, {}))

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


PRESETS: dict[str, dict[str, Any]] = {
    # quick: 6,528 evaluations, about 2 minutes on the 2-core CPU with --sim mujoco and
    # 6 with brax (docs/benchmarks.md). Its size control is 4x the original's gain: at
    # the original's, l moves by at most ~1 % an iteration and a 100-iteration run ends
    # before the container settles (one HC run ended 38 % over target; docs/deviations.md).
    # Its options are qualified by the component they are for (-o container.unstructured.size_gain),
    # so that another container is not handed an option it does not have.
    "quick": {
        "iterations": 100,
        "batch_size": 64,
        "log_every": 5,
        "target_size": 1000,
        "options": {"container": {"unstructured": {"size_gain": 0.1}}},
    },
    "paper": {"iterations": 15_000, "batch_size": 128, "log_every": 50},
}
POSITIVE_INTEGERS = ("iterations", "batch_size", "latent_dim", "log_every", "checkpoint_every", "samples")
# The evaluation counter is a 32-bit integer on the device (jax's default).
LARGEST_EVALUATION_COUNT = 2**31 - 1
TOP_LEVEL_KEYS = {f.name for f in dataclasses.fields(RunConfig)} - {"preset", "preset_settings"}


def _check_keys(where: str, given: Mapping[str, Any], valid: set[str]) -> None:
    for key in given:
        if key not in valid:
            raise ConfigError(
                f"unknown key {key!r} in {where}{did_you_mean(key, valid)}; valid keys: {', '.join(sorted(valid))}"
            )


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


def parse_option_assignments(assignments: list[str]) -> dict[str, dict[str, Any]]:
    """``["encoder.latent_dim=7", "container.grid.cells=5", ...]`` (``aurora run -o``) as
    options sections; ``KIND.NAME.OPTION`` is an option for component NAME only (a
    nested section, as ``[options.container.grid]`` in a file).

    A value is read as a TOML value (7, 0.5, true, [1, 2], "text"); anything that is
    not one is taken as a plain string.
    """
    options: dict[str, dict[str, Any]] = {}
    for assignment in assignments:
        target, equals, text = assignment.partition("=")
        section, *names = (part.strip() for part in target.split("."))
        if not equals or not 1 <= len(names) <= 2 or not all(names):
            raise ConfigError(
                f"-o {assignment!r} must look like KIND.OPTION=VALUE or KIND.NAME.OPTION=VALUE, for "
                "example -o encoder.latent_dim=7 or -o container.grid.cells=5"
            )
        section = BY_NAME[section].key if section in BY_NAME else section
        try:
            value = tomllib.loads(f"value = {text.strip()}")["value"]
        except tomllib.TOMLDecodeError:
            value = text.strip()
        where = options.setdefault(section, {})
        for name in names[:-1]:
            where = where.setdefault(name, {})
        where[names[-1]] = value
    return options


def qualified_names(sections: Mapping[str, Mapping[str, Any]]) -> list[tuple[str, str]]:
    """The (kind key, component name) of every component-qualified options section."""
    return [
        (key, name) for key, values in sections.items() for name, value in values.items() if isinstance(value, Mapping)
    ]


def _for_chosen(key: str, values: Mapping[str, Any], chosen: Any) -> dict[str, Any]:
    """A layer's options of one kind: its plain ones, then those qualified by the name of
    the component chosen (bare, without its plugin), which win; other names are dropped."""
    names = {bare_name(name) for name in (chosen if isinstance(chosen, tuple) else (chosen,))}
    flat = {option: value for option, value in values.items() if not isinstance(value, Mapping)}
    for name, qualified in values.items():
        if isinstance(qualified, Mapping) and name in names:
            nested = [option for option, value in qualified.items() if isinstance(value, Mapping)]
            if nested:
                raise ConfigError(f"options.{key}.{name}.{nested[0]} must be a single value")
            flat.update(qualified)
    return flat


def _options_sections(where: str, sections: Any) -> dict[str, dict[str, Any]]:
    if not isinstance(sections, Mapping) or not all(isinstance(v, Mapping) for v in sections.values()):
        raise ConfigError(f"options in {where} must be sections such as [options.encoder], got {sections!r}")
    for key in sections:
        if key not in BY_KEY:
            raise ConfigError(
                f"unknown options section {key!r} in {where}{did_you_mean(key, BY_KEY)}; "
                f"valid sections: {', '.join(BY_KEY)}"
            )
    return {key: dict(values) for key, values in sections.items()}


def _lift_run_settings(where: str, layer: dict[str, Any], options: dict[str, dict[str, Any]]) -> None:
    """Move ``[options.encoder] latent_dim`` and ``[options.container] target_size`` to
    their top-level setting: one value per layer, whichever way it was written."""
    for name, section in RUN_SETTINGS.items():
        if name not in options.get(section, {}):
            continue
        value = options[section].pop(name)
        if name in layer and layer[name] != value:
            raise ConfigError(
                f"{where} sets {name} = {layer[name]!r} and options.{section}.{name} = "
                f"{value!r}; they are the same name, so give one of them"
            )
        layer[name] = value


def resolve_config(
    preset: str | None = None,
    file_values: Mapping[str, Any] | None = None,
    flag_values: Mapping[str, Any] | None = None,
) -> RunConfig:
    """Layer flags over the config file over the preset, then validate the result.

    Each setting comes from the last layer that gives it. ``latent_dim`` and
    ``target_size`` may be given as top-level settings or as options of the encoder
    and the container; within one layer the two must agree.
    """
    file_values = dict(file_values or {})
    flag_values = {k: v for k, v in (flag_values or {}).items() if v is not None}
    chosen = preset or file_values.pop("preset", None) or "quick"
    file_values.pop("preset", None)
    if chosen not in PRESETS:
        raise ConfigError(
            f"unknown preset {chosen!r}{did_you_mean(chosen, PRESETS)}; valid presets: {', '.join(PRESETS)}"
        )

    merged: dict[str, Any] = {"preset": chosen}
    set_by: dict[str, str] = {}
    layers = (
        (f"preset {chosen!r}", PRESETS[chosen]),
        ("the config file", file_values),
        ("the command line", flag_values),
    )
    components: dict[str, Any] = {}
    for _, layer in layers:
        _check_keys("components", layer.get("components", {}) or {}, set(BY_KEY))
        components.update(layer.get("components", {}) or {})
    for key, value in components.items():
        if BY_KEY[key].multiple and isinstance(value, (list, tuple)):
            components[key] = tuple(value)
    chosen_components = ComponentNames(**components)
    options: dict[str, dict[str, Any]] = {}
    for where, layer in layers:
        layer = dict(layer)
        layer.pop("components", None)
        layer_options = {
            key: _for_chosen(key, values, getattr(chosen_components, key))
            for key, values in _options_sections(where, layer.pop("options", {}) or {}).items()
        }
        _lift_run_settings(where, layer, layer_options)
        for key, values in layer_options.items():
            options.setdefault(key, {}).update(values)
        merged.update(layer)
        set_by.update(dict.fromkeys(layer, where))
    _check_keys("the configuration", {k: v for k, v in merged.items() if k != "preset"}, TOP_LEVEL_KEYS)
    options = {key: values for key, values in options.items() if values}
    from_preset = tuple(sorted(key for key, where in set_by.items() if where == layers[0][0]))
    config = RunConfig(
        **{**merged, "components": chosen_components, "options": options, "preset_settings": from_preset}
    )
    validate(config)
    return config


def resolve_resumed(saved: Mapping[str, Any], where: str, flag_values: Mapping[str, Any], run_dir: Path) -> RunConfig:
    """The configuration to resume the run in ``run_dir`` with: ``saved``, its own
    (read from ``where``, its checkpoint), under ``flag_values``.

    The settings are the run's own. A flag may repeat one of them, and ``iterations``
    may grow; any other flag that differs is an error naming both values.
    """
    config = config_from_dict(saved, where)
    iterations = flag_values.get("iterations")
    if iterations is not None and iterations < config.iterations:
        raise ConfigError(
            f"{setting('iterations')} {iterations} is below the run's {config.iterations}; a resumed run "
            "may only extend its iterations"
        )
    for key, value in flag_values.items():
        if value is None or key in ("iterations", "components", "options", "out"):
            continue
        if getattr(config, key) != value:
            raise ConfigError(_contradiction(f"{setting(key)} {value!r}", key, getattr(config, key)))
    for key, name in (flag_values.get("components") or {}).items():
        if getattr(config.components, key) != name:
            raise ConfigError(_contradiction(f"{setting(key)} {name!r}", f"{key}", getattr(config.components, key)))
    for section, options in (flag_values.get("options") or {}).items():
        for option, value in options.items():
            kept = config.options.get(section, {}).get(option, "its default")
            if kept != value:
                raise ConfigError(
                    _contradiction(f"{setting('options')} {section}.{option}={value!r}", f"{section}.{option}", kept)
                )
    out = flag_values.get("out")
    if out is not None and Path(out).resolve() != Path(run_dir).resolve():
        raise ConfigError(
            f"{setting('out')} {out!r} is not the resumed run's directory {str(run_dir)!r}; give one of them"
        )
    return dataclasses.replace(config, iterations=iterations or config.iterations, out=str(run_dir))


def _contradiction(given: str, name: str, saved: Any) -> str:
    return (
        f"{given} contradicts the resumed run's {name} {saved!r}; a resumed run keeps its "
        f"settings (only {setting('iterations')} may grow)"
    )


def validate(config: RunConfig) -> None:
    """Raise ConfigError naming the first invalid value and what would be valid."""
    require_positive_integers(config, POSITIVE_INTEGERS)
    _check_budget(config)
    if config.target_size is not None and (not isinstance(config.target_size, int) or config.target_size < 2):
        raise ConfigError(f"target_size must be an integer of at least 2, got {config.target_size!r}")
    if not isinstance(config.seed, int) or isinstance(config.seed, bool):
        raise ConfigError(f"seed must be an integer, got {config.seed!r}")
    _check_component_names(config.components)
    for key, values in config.options.items():
        for option, value in values.items():
            if not isinstance(option, str) or isinstance(value, Mapping):
                raise ConfigError(f"options.{key}.{option} must be a single value, got {value!r}")


def _check_budget(config: RunConfig) -> None:
    """The evaluation count fits its counter, and the search's noise is well formed."""
    evaluations = (config.iterations + 2) * config.batch_size * config.samples
    if evaluations > LARGEST_EVALUATION_COUNT:
        raise ConfigError(
            f"iterations {config.iterations} x batch_size {config.batch_size} x samples {config.samples} "
            f"makes {evaluations:,} evaluations, more than the counter holds ({LARGEST_EVALUATION_COUNT:,}); "
            f"lower {setting('iterations')}, {setting('batch_size')} or {setting('samples')}"
        )
    if not isinstance(config.noise, Mapping) or not all(
        isinstance(name, str)
        and isinstance(scale, int | float)
        and not isinstance(scale, bool)
        and math.isfinite(scale)
        and scale >= 0
        for name, scale in config.noise.items()
    ):
        raise ConfigError(f"noise must map perturbation names to numbers >= 0, got {config.noise!r}")
    if config.samples > 1 and not any(config.noise.values()):
        raise ConfigError(
            f"samples = {config.samples} needs noise (--noise NAME=SCALE): "
            "noiseless samples of a policy are all the same"
        )


def _check_component_names(components: ComponentNames) -> None:
    for key, name in dataclasses.asdict(components).items():
        if BY_KEY[key].multiple:
            if not isinstance(name, tuple) or not all(isinstance(n, str) and n for n in name):
                raise ConfigError(f"components.{key} must be a list of component names, got {name!r}")
        elif not isinstance(name, str) or not name:
            raise ConfigError(f"components.{key} must be a component name, got {name!r}")


def config_from_dict(data: Mapping[str, Any], where: str) -> RunConfig:
    """The RunConfig that ``to_dict`` wrote (a checkpoint's), validated; ConfigError naming
    ``where`` if it is not one."""
    try:
        values = {key: data[key] for key in TOP_LEVEL_KEYS | {"preset"} if key in data}
        values["preset_settings"] = tuple(data.get("preset_settings", ()))
        components: dict[str, Any] = {
            key: tuple(name) if BY_KEY[key].multiple else name for key, name in dict(data["components"]).items()
        }
        if "noise" in values:
            values["noise"] = dict(values["noise"])
        config = RunConfig(
            **{
                **values,
                "components": ComponentNames(**components),
                "options": {k: dict(v) for k, v in dict(data.get("options", {})).items()},
            }
        )
    except (KeyError, TypeError, ValueError) as error:
        raise ConfigError(f"{where} does not hold a run configuration: {error}") from None
    validate(config)
    return config
