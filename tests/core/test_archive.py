"""The archive's schema: each quantity by accessor, the keys by one function each."""

import numpy as np
import pytest

from aurora_core.archive import Archive, task_bd_key, task_fitness_key
from aurora_core.runs import rundir


def arrays():
    return {
        "genotype": np.zeros((3, 4)),
        "fitness": np.arange(3.0),
        task_fitness_key("nav"): np.array([1.0, 2.0, 3.0]),
        task_bd_key("nav"): np.ones((3, 2)),
        task_fitness_key("roll"): np.array([-1.0, -2.0, -3.0]),
        task_bd_key("roll"): np.zeros((3, 2)),
    }


def test_each_quantity_is_the_array_of_its_key():
    archive = Archive(arrays())
    assert archive.tasks == ["nav", "roll"]
    assert archive.fitness("roll") is archive["task_fitness/roll"]
    assert archive.task_bd("nav") is archive["task_bd/nav"]
    assert archive.genotypes.shape == (3, 4) and len(archive) == 6 and set(archive) == set(arrays())


def test_a_task_that_did_not_score_the_archive_is_named_with_those_that_did():
    with pytest.raises(KeyError, match="no task 'forw' scored this archive; its tasks: nav, roll"):
        Archive(arrays()).fitness("forw")


def test_a_run_directorys_archive_is_read_as_an_archive(tmp_path):
    rundir.write_archive(tmp_path, arrays())
    archive = rundir.read_archive(tmp_path)
    assert isinstance(archive, Archive) and archive.tasks == ["nav", "roll"]
    np.testing.assert_array_equal(archive.fitness("nav"), [1.0, 2.0, 3.0])
