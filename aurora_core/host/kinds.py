"""The component kinds: one table that the CLI flags, the assembly and the listing are
built from. Three places restate it where a static declaration is needed (pluggy's
hookspecs, the ComponentNames dataclass of the config, the Components dataclass);
tests/core/host/test_registry.py checks that they agree with it. Imports nothing heavy."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Kind:
    """One kind of component: what registers it, what selects it, what it must implement."""

    name: str  # the hook is register_<name>
    key: str  # the config key, the `aurora run --<key>` flag and the [options.<key>] section
    protocol: str  # the class in aurora_core.protocols
    default: str | tuple[str, ...]  # the built-in(s) a run uses when it names none
    role: str  # one line: the hook's docstring and the flag's help
    # Factory arguments the run supplies itself, to a factory that takes them; not
    # settable as options.
    context: tuple[str, ...] = ()
    # Options that are also top-level run settings (`latent_dim`, `--latent-dim`).
    run_settings: tuple[str, ...] = ()
    # A run uses several of this kind at once (a list of names), not one.
    multiple: bool = False


# The run task when none is chosen (a run names its task with --task).
DEFAULT_TASK = "roll"

KINDS: tuple[Kind, ...] = (
    Kind("simulator", "sim", "Simulator", "brax", "physics that rolls policies out"),
    Kind(
        "controller",
        "controller",
        "Controller",
        "mlp",
        "genotype to policy parameters to actions, sized from the simulator",
        context=("input_size", "output_size", "output_scale"),
    ),
    Kind(
        "task",
        "task",
        "Task",
        DEFAULT_TASK,
        "fitness and task descriptor of a rollout; the run's task gives the container's fitness",
    ),
    Kind(
        "descriptor",
        "descriptor",
        "Descriptor",
        "ae",
        "the behavioural descriptor the container uses",
        context=("task", "encoder", "observation_shape"),
    ),
    Kind(
        "encoder",
        "encoder",
        "Encoder",
        "conv-ae",
        "a learned map from observations to latent codes, used by the ae descriptor",
        run_settings=("latent_dim",),
    ),
    Kind(
        "container",
        "container",
        "Container",
        "unstructured",
        "where the population lives",
        context=("descriptor_space",),
        run_settings=("target_size",),
    ),
    Kind("selector", "selector", "Selector", "uniform", "how parents are drawn from the container"),
    Kind("variation", "variation", "Variation", "polynomial", "how offspring genotypes are made from parents"),
    Kind(
        "reporter",
        "reporters",
        "Reporter",
        ("run-directory", "tensorboard", "progress"),
        "what a run writes and shows as it goes: files, loggers, progress",
        multiple=True,
    ),
)
BY_NAME = {kind.name: kind for kind in KINDS}
BY_KEY = {kind.key: kind for kind in KINDS}
