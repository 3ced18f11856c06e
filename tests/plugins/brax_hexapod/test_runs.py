"""The brax hexapod through the engine, end to end: the suite's one brax run (AURORA on
roll, 10 steps, 12 iterations of 8; tests.conftest's tiny_brax_run, which test_run
checks as a run directory), since brax compiles for about a minute on 2 cores. Every
member replays bit for bit at a smaller and a larger batch.

The suite's two-device runs are on mujoco (tests/core/algorithm/test_devices.py and
tests/plugins/mjcf_robot/test_simulator.py): the engine splits the batch the same way
for every simulator, and brax on several devices agrees with one device only to
float32 rounding, or statistically once a rounding flips a decision (docs/scale.md)."""

from aurora_core.runs import rundir
from aurora_core.runs.reevaluation import reevaluation, run_setup
from tests.helpers import assert_exact_replay


def test_every_member_of_a_brax_run_replays_exactly_at_a_smaller_and_a_larger_batch(tiny_brax_run, registry):
    """The members evaluated inside the run's chunks included: they are what a fused
    chunk used to evaluate another way. One setup serves both batches (assembling a brax
    run traces its physics for seconds); the mujoco run's replay at its own batch too is
    in tests/core/runs/test_reevaluation.py."""
    assert rundir.read_metrics(tiny_brax_run)[-1]["evaluations"] > 2 * 8  # offspring, not only the initial population
    setup = run_setup(tiny_brax_run, registry)
    for batch in (5, 100):  # the run's is 8
        summary, _ = reevaluation(setup.engine, setup.state, setup.archive, batch_size=batch)
        assert summary["members"] == len(setup.archive["fitness"]) > 8
        assert_exact_replay(summary)
