"""External robots, from the optional test dependencies gymnasium and dm-control: their
model files are read where those packages install them, never copied here."""

from pathlib import Path

import pytest


def model_file(package: str, relative: str) -> str:
    """The path of a model file that ``package`` ships, or a skip naming the extra."""
    module = pytest.importorskip(package, reason=f"{package} is a test dependency: pip install -e '.[test]'")
    path = Path(module.__file__).parent / relative
    assert path.is_file(), f"{package} no longer ships {relative}"
    return str(path)


@pytest.fixture(scope="session")
def ant_xml() -> str:
    """Gymnasium's Ant: a free torso and 4 legs of 2 hinges, 8 motors."""
    return model_file("gymnasium", "envs/mujoco/assets/ant.xml")


@pytest.fixture(scope="session")
def quadruped_xml() -> str:
    """dm_control's quadruped: a free torso, 4 legs of 4 joints, 12 actuators, and a ball of its own."""
    return model_file("dm_control", "suite/quadruped.xml")


@pytest.fixture(scope="session")
def walker_xml() -> str:
    """dm_control's walker: planar, its root carried by two slides and a hinge."""
    return model_file("dm_control", "suite/walker.xml")


@pytest.fixture(scope="session")
def humanoid_xml() -> str:
    """dm_control's humanoid, named by no issue or doc before its test: a free torso, 21
    hinge joints, 21 motors, two feet."""
    return model_file("dm_control", "suite/humanoid.xml")
