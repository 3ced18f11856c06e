"""A run's archive arrays by name: the one schema of ``archive.npz`` and of
``Result.arrays``, with an accessor per quantity, so that no reader spells a key.

Each array has one row per member of the container:
- ``genotype`` [N, G], ``descriptor`` [N, d] (the BD the container used), ``fitness``
  [N] (the run task's);
- ``task_fitness/<task>`` [N] and ``task_bd/<task>`` [N, k] for every task that scored
  the run's policies;
- ``observation`` [N, T, S] where the container keeps its members' observations.

Below the algorithm and the runs (it imports numpy only), so that each reads and
writes through it, and a plugin through ``aurora_core.plugin_api``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

GENOTYPE, DESCRIPTOR, FITNESS, OBSERVATION = "genotype", "descriptor", "fitness", "observation"
TASK_FITNESS, TASK_BD = "task_fitness/", "task_bd/"


def task_fitness_key(task: str) -> str:
    """The key of ``task``'s fitness of every member."""
    return f"{TASK_FITNESS}{task}"


def task_bd_key(task: str) -> str:
    """The key of ``task``'s descriptor of every member."""
    return f"{TASK_BD}{task}"


class Archive(Mapping[str, np.ndarray]):
    """A run's archive arrays, read-only, by key (a Mapping, as ``np.load`` gives them)
    or by quantity: ``genotypes``, ``fitness(task)``, ``task_bd(task)``, ``tasks``."""

    def __init__(self, arrays: Mapping[str, np.ndarray]):
        self._arrays = dict(arrays)

    def __getitem__(self, key: str) -> np.ndarray:
        return self._arrays[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._arrays)

    def __len__(self) -> int:
        return len(self._arrays)

    def __repr__(self) -> str:
        return f"Archive({len(self.genotypes) if GENOTYPE in self else 0} members, tasks {self.tasks})"

    @property
    def tasks(self) -> list[str]:
        """The tasks that scored every member, in the archive's order."""
        return [key[len(TASK_FITNESS) :] for key in self._arrays if key.startswith(TASK_FITNESS)]

    @property
    def genotypes(self) -> np.ndarray:
        """Every member's genotype [N, G]."""
        return self._arrays[GENOTYPE]

    def fitness(self, task: str) -> np.ndarray:
        """``task``'s fitness of every member [N]; a KeyError naming the archive's tasks
        when no such task scored it."""
        return self._arrays[self._scored(task_fitness_key(task), task)]

    def task_bd(self, task: str) -> np.ndarray:
        """``task``'s descriptor of every member [N, k]."""
        return self._arrays[self._scored(task_bd_key(task), task)]

    def _scored(self, key: str, task: str) -> str:
        if key not in self._arrays:
            raise KeyError(f"no task {task!r} scored this archive; its tasks: {', '.join(self.tasks) or 'none'}")
        return key
