"""The brax hexapod through the engine, end to end: one tiny MeS run (10 steps, 2
iterations of 8) on 1 and on 2 forced CPU devices, made once for the module, since brax
compiles for about a minute on 2 cores. The two runs agree to float32 rounding, and
every member of the first replays bit for bit at any batch size."""

import numpy as np

from aurora_core.runs import rundir
from aurora_core.runs.reevaluation import reevaluation, run_setup
from tests.helpers import assert_exact_replay, runs_on_one_and_two_devices, slow_fixture


@slow_fixture(scope="module")
def brax_runs(tmp_path_factory):
    """The run directories of the tiny brax run, by device count (1 and 2)."""
    return runs_on_one_and_two_devices("brax", "mes", 10, tmp_path_factory.mktemp("brax-devices"))


def test_two_devices_make_the_same_decisions_on_brax(brax_runs):
    # Each device evaluates half the padded batch (32 rows against 64 on one device), and
    # XLA's CPU kernels may round another batch size differently (measured before the
    # padding: about 1e-6 m after 10 steps at 4 against 8), so brax agrees to float32
    # rounding, not bit for bit (docs/scale.md).
    one, two = rundir.read_archive(brax_runs[1]), rundir.read_archive(brax_runs[2])
    assert one.keys() == two.keys()
    np.testing.assert_array_equal(one["genotype"], two["genotype"])
    for name in one:
        np.testing.assert_allclose(one[name], two[name], atol=1e-3, rtol=1e-3, err_msg=name)


def test_every_member_of_a_brax_run_replays_exactly_at_three_batch_sizes(brax_runs, registry):
    """The members evaluated inside the run's chunks included: they are what a fused
    chunk used to evaluate another way. One setup serves the three batches (assembling
    a brax run traces its physics for seconds)."""
    run_dir = brax_runs[1]
    assert rundir.read_metrics(run_dir)[-1]["evaluations"] > 2 * 8  # offspring, not only the initial population
    setup = run_setup(run_dir, registry)
    for batch in (8, 5, 100):  # the run's, smaller and larger
        summary, _ = reevaluation(setup.engine, setup.state, setup.archive, batch_size=batch)
        assert summary["members"] == len(setup.archive["fitness"]) > 8
        assert_exact_replay(summary)
