"""The components of one AURORA run, as plain values: what the algorithm takes."""

from __future__ import annotations

from dataclasses import dataclass, field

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


@dataclass(frozen=True)
class Components:
    """The simulator, controller, task, descriptor, container, selector and variation
    of a run, and every task its policies are scored by (``tasks``; the run's task
    alone when left empty). Frozen and hashable, so jitted code may close over it.

    Build it by hand, as in QDax's examples, or by name with
    ``aurora_core.build_components(...)``, which also checks it.
    """

    simulator: Simulator
    controller: Controller
    task: Task
    descriptor: Descriptor
    container: Container
    selector: Selector
    variation: Variation
    tasks: tuple[Task, ...] = field(default=())

    def __post_init__(self) -> None:
        names = [t.name for t in self.tasks]
        if self.task.name not in names:
            object.__setattr__(self, "tasks", (self.task, *self.tasks))
        elif len(set(names)) != len(names):
            raise ValueError(f"tasks must have distinct names, got {names}")

    @property
    def encoder(self) -> Encoder | None:
        """The descriptor's encoder (AURORA's auto-encoder), or None."""
        return self.descriptor.encoder
