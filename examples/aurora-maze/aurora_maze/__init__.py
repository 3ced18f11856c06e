"""Registers the ``maze`` simulator and the ``maze`` task. Importing this imports no jax."""

from aurora_core import hookimpl


@hookimpl
def register_simulator(registry):
    registry.add(
        "maze",
        "aurora_maze.simulator:MazeSimulator",
        summary="A differential-drive robot in a 200 x 200 maze: 3 lasers, 2 bumpers (pure JAX)",
    )


@hookimpl
def register_task(registry):
    registry.add(
        "maze",
        "aurora_maze.task:MazeTask",
        summary="Final (x, y) in the maze; fitness: minus the power used",
    )
