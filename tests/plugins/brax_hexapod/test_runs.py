"""The brax hexapod through the engine, end to end: one tiny MeS run (10 steps, 2
iterations of 8), made once for the module, since brax compiles for about a minute on
2 cores. Every member replays bit for bit at a smaller and a larger batch.

The suite's two-device runs are on mujoco (tests/core/algorithm/test_devices.py and
tests/plugins/mjcf_robot/test_simulator.py): the engine splits the batch the same way
for every simulator, and brax on several devices agrees with one device only to
float32 rounding, or statistically once a rounding flips a decision (docs/scale.md)."""

from aurora_core.runs import rundir
from aurora_core.runs.reevaluation import reevaluation, run_setup
from tests.helpers import assert_exact_replay, slow_fixture


@slow_fixture(scope="module")
def brax_run(tmp_path_factory):
    """The run directory of the tiny brax run."""
    from tests.core.algorithm.device_run import device_run

    out = tmp_path_factory.mktemp("brax-run") / "run"
    assert device_run("brax", "mes", 10, out) == 1
    return out


def test_every_member_of_a_brax_run_replays_exactly_at_a_smaller_and_a_larger_batch(brax_run, registry):
    """The members evaluated inside the run's chunks included: they are what a fused
    chunk used to evaluate another way. One setup serves both batches (assembling a brax
    run traces its physics for seconds); the mujoco run's replay at its own batch too is
    in tests/core/runs/test_reevaluation.py."""
    assert rundir.read_metrics(brax_run)[-1]["evaluations"] > 2 * 8  # offspring, not only the initial population
    setup = run_setup(brax_run, registry)
    for batch in (5, 100):  # the run's is 8
        summary, _ = reevaluation(setup.engine, setup.state, setup.archive, batch_size=batch)
        assert summary["members"] == len(setup.archive["fitness"]) > 8
        assert_exact_replay(summary)
