"""Re-evaluation: every member of a run replays bit for bit through the run's own
evaluation program, at any batch size; under noise, the stay and corrected coverage
are those of an independent count."""

import json
import shutil
import signal

import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app
from aurora_core.algorithm.reevaluation import exact_agreement, grid_summary
from aurora_core.errors import ConfigError
from aurora_core.grids import Grid
from aurora_core.runs.reevaluation import reevaluate_run
from tests.helpers import assert_exact_replay, signal_self

runner = CliRunner()


def test_every_member_of_a_mujoco_run_replays_exactly_at_three_batch_sizes(tiny_ae_run, registry):
    run_dir = tiny_ae_run.run_dir
    for batch in (8, 3, 100):  # the run's, smaller and larger
        summary = reevaluate_run(run_dir, registry, batch_size=batch)
        assert summary["members"] == len(tiny_ae_run.arrays()["fitness"]) > 8
        assert_exact_replay(summary)
        assert json.loads((run_dir / "reevaluations" / f"exact-b{batch}.json").read_text()) == summary


def test_aurora_reevaluate_loads_the_runs_programs_from_the_compilation_cache(tiny_ae_run, tmp_path, monkeypatch):
    from aurora_core.runs import compilation_cache

    enabled = []
    monkeypatch.setattr(compilation_cache, "enable", enabled.append)
    monkeypatch.setenv(compilation_cache.ENVIRONMENT_VARIABLE, str(tmp_path / "cache"))
    run_dir = tmp_path / "run"
    shutil.copytree(tiny_ae_run.run_dir, run_dir)
    result = runner.invoke(app, ["reevaluate", str(run_dir), "--limit", "2"])
    assert result.exit_code == 0, result.output
    assert enabled == [tmp_path / "cache"]


def test_a_member_that_does_not_replay_exits_1_and_is_counted(tiny_ae_run, tmp_path):
    run_dir = tmp_path / "altered"
    shutil.copytree(tiny_ae_run.run_dir, run_dir)
    archive = dict(np.load(run_dir / "archive.npz"))
    archive["task_fitness/nav"] = archive["task_fitness/nav"].copy()
    archive["task_fitness/nav"][1] += 0.25
    np.savez(run_dir / "archive.npz", **archive)
    result = runner.invoke(app, ["reevaluate", str(run_dir)])
    assert result.exit_code == 1, result.output
    members = len(archive["genotype"])
    assert f"nav: fitness {members - 1} of {members} identical (largest difference 0.25)" in result.output
    assert f"roll: fitness {members} of {members} identical" in result.output


def test_reevaluate_under_noise_writes_each_members_stay_and_the_corrected_coverage(tiny_ae_run, tmp_path):
    run_dir = tmp_path / "noisy"
    shutil.copytree(tiny_ae_run.run_dir, run_dir)
    noisy = ["reevaluate", str(run_dir), "--samples", "3", "--noise", "genotype=1e-3"]
    noisy += ["--noise", "initial_joint_angles=0.01", "--limit", "10"]
    result = runner.invoke(app, noisy)
    assert result.exit_code == 0, result.output
    assert "10 members re-evaluated 3 times each under genotype=0.001, initial_joint_angles=0.01" in result.output
    stem = "genotype=0.001-initial_joint_angles=0.01-k3-b8"
    folder = run_dir / "reevaluations"
    summary, members = json.loads((folder / f"{stem}.json").read_text()), np.load(folder / f"{stem}.npz")
    for task, part in summary["tasks"].items():
        stay = members[f"stay/{task}"]
        assert stay.shape == (10,) and ((stay >= 0) & (stay <= 1)).all()
        assert part["mean_stay"] == pytest.approx(float(stay.mean()))
        assert (members[f"fitness_q1/{task}"] <= members[f"fitness_median/{task}"]).all()
        assert (members[f"fitness_median/{task}"] <= members[f"fitness_q3/{task}"]).all()
    again = runner.invoke(app, noisy)
    assert again.output == result.output  # one seed, one draw of the noise


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (
            ["--noise", "wind=1"],
            "unknown perturbation 'wind'; this run's simulator can perturb: genotype, actions, initial_joint_angles",
        ),
        (["--noise", "genotype"], "--noise 'genotype' is not NAME=SCALE"),
        (["--noise", "genotype=-1"], "perturbation genotype=-1.0 must be a finite number >= 0"),
        (["--samples", "3"], "--samples needs a perturbation"),
        (["--batch-size", "0"], "--batch-size must be a positive integer, got 0"),
    ],
)
def test_bad_reevaluation_arguments_exit_2_naming_the_value(tiny_ae_run, arguments, message):
    before = (
        sorted((tiny_ae_run.run_dir / "reevaluations").glob("*"))
        if (tiny_ae_run.run_dir / "reevaluations").exists()
        else []
    )
    result = runner.invoke(app, ["reevaluate", str(tiny_ae_run.run_dir), *arguments])
    assert result.exit_code == 2
    assert message in result.output and "Traceback" not in result.output
    after = (
        sorted((tiny_ae_run.run_dir / "reevaluations").glob("*"))
        if (tiny_ae_run.run_dir / "reevaluations").exists()
        else []
    )
    assert after == before


def test_reevaluate_refuses_a_directory_that_is_not_a_run(tmp_path, registry):
    with pytest.raises(ConfigError, match="is not a run directory"):
        reevaluate_run(tmp_path, registry)


def test_exact_agreement_counts_rows_that_are_equal_bit_for_bit():
    recorded = np.array([[0.0, 1.0], [2.0, np.nan], [3.0, 4.0]])
    replayed = np.array([[0.0, 1.0], [2.0, np.nan], [3.0, 4.5]])
    assert exact_agreement(recorded, replayed) == {"members": 3, "identical": 2, "largest_difference": 0.5}


def test_the_stay_and_the_corrected_coverage_are_those_of_a_loop_over_members():
    grid = Grid((0.0, 0.0), (1.0, 1.0), (4, 4))
    rng = np.random.default_rng(0)
    descriptors = rng.uniform(size=(30, 2))
    fitness = rng.normal(size=30)
    sampled_descriptors = np.clip(descriptors[None] + rng.normal(scale=0.2, size=(5, 30, 2)), 0, 1)
    sampled_fitness = fitness[None] + rng.normal(scale=0.5, size=(5, 30))
    thresholds = np.array([-np.inf, 0.0, 0.5])
    summary, members = grid_summary(grid, descriptors, fitness, sampled_descriptors, sampled_fitness, thresholds)

    def cell(point):
        return tuple(min(int(v * 4), 3) for v in point)

    stay = [np.mean([cell(sampled_descriptors[k, i]) == cell(descriptors[i]) for k in range(5)]) for i in range(30)]
    np.testing.assert_allclose(members["stay"], stay)
    medians = [(np.median(sampled_descriptors[:, i], axis=0), np.median(sampled_fitness[:, i])) for i in range(30)]
    corrected = [len({cell(d) for d, f in medians if f > t}) for t in thresholds]
    assert summary["corrected_coverage"] == corrected
    reproducible = [
        len({cell(descriptors[i]) for i in range(30) if stay[i] >= 0.5 and fitness[i] > t}) for t in thresholds
    ]
    assert summary["reproducible_coverage"] == reproducible
    assert summary["coverage"] == [len({cell(descriptors[i]) for i in range(30) if fitness[i] > t}) for t in thresholds]
    assert summary["total"] == summary["coverage"][0]  # the first threshold is -inf here
    assert summary["corrected_total"] == corrected[0]
    assert summary["reproducible_total"] == reproducible[0]


def test_a_result_made_in_memory_and_one_read_from_disk_reevaluate_exactly(tiny_ae_run, registry):
    import aurora_core as aurora

    loaded = aurora.load_run(tiny_ae_run.run_dir)
    assert aurora.reevaluate(loaded, batch_size=5)["exact"]
    components = aurora.build_components(
        sim="mujoco", descriptor="mes", options={"sim": {"episode_steps": 10}}, batch_size=8, target_size=20
    )
    result = aurora.evolve(components, iterations=5, batch_size=8, log_every=5)
    summary = aurora.reevaluate(result, noise={"actions": 0.05}, samples=2)
    assert summary["members"] == result.size and set(summary["tasks"]) == set(result.tasks)


def test_a_signal_ends_reevaluate_at_once_writing_nothing(tiny_ae_run, tmp_path, signal_handlers, monkeypatch):
    from aurora_cli import running
    from aurora_core.runs import reevaluation

    run_dir = tmp_path / "stopped"
    shutil.copytree(tiny_ae_run.run_dir, run_dir)
    shutil.rmtree(run_dir / "reevaluations", ignore_errors=True)

    def leave_at_once(code):
        raise SystemExit(code)  # os._exit would end pytest too

    def signalled(*args):
        signal_self(signal.SIGTERM)
        raise AssertionError("the signal did not end the command")

    monkeypatch.setattr(running, "leave_at_once", leave_at_once)
    monkeypatch.setattr(reevaluation, "reevaluated", signalled)
    result = runner.invoke(app, ["reevaluate", str(run_dir), "--batch-size", "3"])
    assert result.exit_code == 130, result.output
    assert "interrupted: nothing of this re-evaluation is written" in result.output
    assert "Traceback" not in result.output
    assert not (run_dir / "reevaluations").exists()
