"""Build a run's components by name and check that they fit together, before compiling.

Every component is checked against its protocol's contract (aurora_core.assembly.contracts):
its options against its factory's, its declared attributes, and the shapes of one
traced iteration. An installed task the run does not use is skipped with a warning
when it fails; anything the run uses is an error naming its plugin.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from aurora_core.algorithm.components import Components
from aurora_core.assembly import contracts
from aurora_core.assembly.config import RunConfig, qualified_names
from aurora_core.errors import AuroraError, ConfigError, ContractError, did_you_mean, setting
from aurora_core.host.kinds import BY_KEY, BY_NAME, KINDS
from aurora_core.host.options import accepted_context, checked_options
from aurora_core.host.registry import ComponentEntry, Registry
from aurora_core.protocols import Descriptor, Gridded, SimulatorFitted, TargetSized, Task

# The target size of a run whose task sets none (TargetSized) and whose user gives none.
DEFAULT_TARGET_SIZE = 5000


def default_target_size(task: Task) -> int:
    """The container's target size for ``task`` when the run gives none."""
    return task.default_target_size if isinstance(task, TargetSized) else DEFAULT_TARGET_SIZE


def chosen_entries(config: RunConfig, registry: Registry) -> dict[str, Any]:
    """The registry entry of every component ``config`` names, by config key (a list of
    entries for a kind a run uses several of); raises for an unknown name (listing the
    installed ones) or a contested one (naming both)."""
    entries: dict[str, Any] = {}
    for kind in KINDS:
        chosen = getattr(config.components, kind.key)
        if kind.multiple:
            entries[kind.key] = [registry.get(kind.name, name) for name in chosen]
        else:
            entries[kind.key] = registry.get(kind.name, chosen)
    return entries


@dataclass(frozen=True)
class Assembly:
    """A run's checked components and where they came from: who provided each
    (config.json), how errors name each (by config key), and the installed tasks left
    out, with why."""

    components: Components
    provenance: Mapping[str, Any] = field(default_factory=dict)
    owners: Mapping[str, str] = field(default_factory=dict)
    skipped: tuple[str, ...] = ()
    # The run's search under noise (config samples and noise), checked against its
    # simulator; None when each policy is evaluated once, without noise.
    sampling: Any = None
    # Per task, the options its fit to the simulator set (aurora_core.protocols.SimulatorFitted).
    task_fits: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)


def build(entry: ComponentEntry, options: Mapping[str, Any], context: Mapping[str, Any] = {}) -> Any:
    """``entry``'s component, built with checked options (and the part of the run's
    ``context`` its factory takes), and checked against its protocol."""
    kind = BY_NAME[entry.kind]
    with contracts.blamed_on(entry.owner, "to import its factory"):
        factory = entry.resolve_factory()
    checked = checked_options(factory, kind, entry.owner, dict(options))
    with contracts.blamed_on(entry.owner, "to build"):
        component = factory(**checked, **accepted_context(factory, dict(context)))
    contracts.check_members(component, entry.kind, entry.owner)
    return component


def controller_context(simulator: Any) -> dict[str, Any]:
    """What a controller factory is told about the simulator it drives."""
    return {
        "input_size": simulator.controller_input_size,
        "output_size": simulator.action_size,
        "output_scale": simulator.action_scale,
    }


def _takes_target_size(entry: ComponentEntry) -> bool:
    with contracts.blamed_on(entry.owner, "to import its factory"):
        factory = entry.resolve_factory()
    return bool(accepted_context(factory, {"target_size": 0}))


def check_qualified_options(sections: Mapping[str, Mapping[str, Any]], registry: Registry) -> None:
    """ConfigError for options qualified by a component name that is not installed
    (``-o container.gird.cells=5``): they would be dropped without a word."""
    for key, name in qualified_names({k: v for k, v in sections.items() if k in BY_KEY}):
        kind = BY_KEY[key].name
        if name not in registry.names(kind):
            installed = registry.names(kind)
            raise ConfigError(
                f"options for {kind} {name!r} (options.{key}.{name}){did_you_mean(name, installed)}, but no "
                f"{kind} of that name is installed; installed: {', '.join(installed)}"
            )


def check_run_settings(config: RunConfig, registry: Registry) -> None:
    """ConfigError for a run setting the user gave to a component that has no use for it:
    a target size for a container without size control. A preset's is left out quietly."""
    entry = registry.get("container", config.components.container)
    if config.target_size is not None and "target_size" not in config.preset_settings and not _takes_target_size(entry):
        raise ConfigError(
            f"target_size {config.target_size} (--target-size, or options.container.target_size) "
            f"does not apply to {entry.owner}: it has no container-size control; leave it out"
        )


def _provenance(entry: ComponentEntry | None) -> dict[str, Any] | None:
    if entry is None:
        return None
    provider = entry.provider
    return {
        "name": entry.name,
        "plugin": provider.plugin,
        "distribution": provider.distribution,
        "version": provider.version,
    }


def _installed_tasks(config: RunConfig, registry: Registry, run_task: ComponentEntry, simulator: Any):
    """Every installed task that builds, declares itself soundly and finds the extras it
    needs in the simulator's rollouts; the others, with why (none, for a task that is
    simply for another simulator)."""
    tasks, owners, skipped, fits = [], {}, [], {}
    for name in registry.names("task"):
        providers = registry.entries_of("task", name)
        if name == run_task.name:
            entry = run_task
            skipped += [
                f"task {name!r} of {other.provider}: the run uses {run_task.provider.plugin}:{name}"
                for other in providers
                if other is not run_task
            ]
        elif len(providers) > 1:
            skipped.append(
                f"task {name!r} is registered by {' and by '.join(str(e.provider) for e in providers)}, "
                f"so neither is evaluated; a run picks one with {setting('task')} PLUGIN:{name}"
            )
            continue
        else:
            entry = providers[0]
        try:
            task = build(entry, config.component_options("task") if entry is run_task else {})
            contracts.check_task_declaration(task, name, entry.owner)
            missing = [extra for extra in task.needs if extra not in simulator.extras]
            if missing and entry is run_task:
                raise ContractError(
                    f"{entry.owner} needs the rollout extras {', '.join(missing)}, which the "
                    f"simulator does not record; it records: {', '.join(simulator.extras) or 'none'}"
                )
            if not missing and isinstance(task, SimulatorFitted):
                with contracts.blamed_on(entry.owner, "to fit itself to the simulator"):
                    fitted = task.fitted_to(dict(simulator.extras))
                fits[name] = changed_fields(task, fitted)
                task = fitted
        except AuroraError as error:
            if entry is run_task:
                raise
            skipped.append(str(error))
            continue
        if missing:
            continue  # a task for another simulator: not an error, not evaluated
        tasks.append(task)
        owners[name] = entry.owner
    return tasks, owners, skipped, {name: fit for name, fit in fits.items() if fit and name in owners}


def changed_fields(task: Any, fitted: Any) -> dict[str, Any]:
    """The options a task's fit to the simulator changed (config.json's ``task_fits``, so that
    a task rebuilt from a run directory is the one the run scored with); none for a task
    that is not a dataclass."""
    if not (dataclasses.is_dataclass(task) and dataclasses.is_dataclass(fitted)):
        return {}
    return {
        f.name: getattr(fitted, f.name)
        for f in dataclasses.fields(fitted)
        if f.init and getattr(fitted, f.name) != getattr(task, f.name, None)
    }


def assemble(config: RunConfig, registry: Registry) -> Assembly:
    """Create every component of ``config``, check each one and how they fit together."""
    entries = chosen_entries(config, registry)
    owners = {key: entry.owner for key, entry in entries.items() if not BY_KEY[key].multiple}

    def create(key: str, **context: Any) -> Any:
        return build(entries[key], config.component_options(key), context)

    simulator = create("sim")
    contracts.check_action_scale(simulator, owners["sim"])
    controller = create("controller", **controller_context(simulator))
    contracts.check_controller_fits(controller, simulator, owners)
    tasks, task_owners, skipped, task_fits = _installed_tasks(config, registry, entries["task"], simulator)
    task = next(t for t in tasks if t.name == entries["task"].name)
    encoder = create("encoder", latent_dim=config.latent_dim)
    if encoder.latent_dim != config.latent_dim:
        raise ContractError(
            f"{owners['encoder']} was built with latent_dim={config.latent_dim} but reports "
            f"latent_dim {encoder.latent_dim}"
        )
    descriptor: Descriptor = create(
        "descriptor",
        task=task,
        encoder=encoder,
        observation_shape=simulator.observation_shape,
    )
    from aurora_core.records import DescriptorSpace  # imports jax, which resolving a configuration needs not

    check_run_settings(config, registry)
    own_grid = descriptor.grid if isinstance(descriptor, Gridded) else None
    container_context: dict[str, Any] = {
        "descriptor_space": DescriptorSpace(descriptor.dimension, bool(descriptor.standardised), own_grid)
    }
    if _takes_target_size(entries["container"]):
        container_context["target_size"] = config.resolved_target_size(default_target_size(task))
    if descriptor.encoder is None:
        del owners["encoder"]  # the descriptor uses no encoder
    components = Components(
        simulator=simulator,
        controller=controller,
        task=task,
        tasks=tuple(tasks),
        descriptor=descriptor,
        container=create("container", **container_context),
        selector=create("selector"),
        variation=create("variation"),
    )
    from aurora_core.algorithm.engine import chunk_length
    from aurora_core.algorithm.reevaluation import search_sampling

    sampling = search_sampling(config.noise, config.samples, simulator)
    failures = contracts.trace_iteration(
        components,
        owners,
        config.batch_size,
        task_owners,
        chunk_length=chunk_length(config.log_every),
        sampling=sampling,
    )
    provenance = {
        kind.key: [_provenance(e) for e in entries[kind.key]] if kind.multiple else _provenance(entries[kind.key])
        for kind in KINDS
    }
    if components.encoder is None:
        provenance["encoder"] = None  # the descriptor uses no encoder
    checked = dataclasses.replace(components, tasks=tuple(t for t in components.tasks if t.name not in failures))
    return Assembly(
        checked,
        provenance,
        owners,
        tuple(skipped) + tuple(str(error) for error in failures.values()),
        sampling,
        {name: fit for name, fit in task_fits.items() if name not in failures},
    )


def build_reporters(config: RunConfig, registry: Registry) -> list[Any]:
    """The run's reporters, in the order named (``components.reporters``)."""
    return [build(entry, {}) for entry in chosen_entries(config, registry)["reporters"]]


def reporter_owners(config: RunConfig, registry: Registry) -> list[str]:
    """How errors name the run's reporters, in ``build_reporters``' order:
    ``reporter 'tensorboard' from plugin 'reporters' (aurora-qd 0.3.0)``."""
    return [entry.owner for entry in chosen_entries(config, registry)["reporters"]]
