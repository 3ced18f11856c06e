"""The sweep's plan from the sweep directory alone: what to skip, resume, restart."""

import json

import pytest

from aurora_cli import sweeping
from aurora_core.errors import ConfigError
from aurora_core.runs import checkpoint
from aurora_studies import sweep

SPEC = sweep.SweepSpec(("roll", "nav"), ("aurora", "hc"), (0, 1), ("--sim", "mujoco"))


def write_checkpoint(run_dir, iteration):
    run_dir.mkdir(parents=True, exist_ok=True)
    checkpoint.save(run_dir, {"iteration": iteration}, {"added": 0}, {"iterations": 10})


def test_every_task_variant_and_seed_is_one_run_with_the_variants_descriptor():
    runs = SPEC.runs
    assert [r.name for r in runs[:3]] == ["roll-aurora-0", "roll-aurora-1", "roll-hc-0"]
    assert len(runs) == 8
    assert sweeping.fresh_arguments(runs[0], SPEC.run_options) == [
        "--task",
        "roll",
        "--descriptor",
        "ae",
        "--container",
        "unstructured",
        "--seed",
        "0",
        "--sim",
        "mujoco",
    ]
    assert sweep.SweepRun("nav", "pca", 2).descriptor == "pca"  # a third-party descriptor as it is


def test_containers_combine_with_variants_and_only_a_non_default_one_is_named():
    spec = sweep.SweepSpec(("nav",), ("aurora", "hc"), (0,), containers=("unstructured", "grid"))
    assert [r.name for r in spec.runs] == ["nav-aurora-0", "nav-aurora@grid-0", "nav-hc-0", "nav-hc@grid-0"]
    assert sweeping.fresh_arguments(spec.runs[3], ())[:6] == [
        "--task",
        "nav",
        "--descriptor",
        "hc",
        "--container",
        "grid",
    ]
    assert sweep.SweepRun("nav", "hc", 0, "my-plugin:grid").name == "nav-hc@grid-0"


def test_a_sweep_made_before_containers_were_an_axis_continues_and_may_grow_by_one(tmp_path):
    before = {"tasks": ["nav"], "variants": ["hc"], "seeds": [0], "run_options": ["--sim", "mujoco"]}
    (tmp_path / "sweep.json").write_text(json.dumps(before))
    sweep.open_sweep(tmp_path, sweep.SweepSpec(("nav",), ("hc",), (0,), ("--sim", "mujoco")))
    grown = sweep.SweepSpec(("nav",), ("hc",), (0,), ("--sim", "mujoco"), ("unstructured", "grid"))
    sweep.open_sweep(tmp_path, grown)
    assert json.loads((tmp_path / "sweep.json").read_text())["containers"] == ["unstructured", "grid"]
    with pytest.raises(ConfigError, match="holds another sweep"):
        sweep.open_sweep(tmp_path, sweep.SweepSpec(("nav",), ("hc",), (0,), ("--sim", "mujoco"), ("grid",)))


@pytest.mark.parametrize(
    "values, says",
    [
        (dict(tasks=()), "at least one of `tasks`"),
        (dict(containers=()), "at least one of `containers`"),
        (dict(containers=("grid", "other:grid")), "names one container twice"),
        (dict(seeds=(0, 0)), "`seeds` lists a value twice"),
    ],
)
def test_a_sweep_that_cannot_be_run_is_refused(values, says):
    with pytest.raises(ConfigError, match=says):
        sweep.SweepSpec(**{**dict(tasks=("roll",), variants=("hc",), seeds=(0,)), **values})


@pytest.mark.parametrize(
    "run_options, says",
    [
        (("--container", "grid"), "--container cannot be given to a sweep"),
        (("--seed", "3"), "--seed cannot be given to a sweep"),
        (("--out=x",), "--out=x cannot be given to a sweep"),
    ],
)
def test_a_run_option_the_sweep_sets_itself_is_refused(run_options, says):
    with pytest.raises(ConfigError, match=says):
        sweeping.check_run_options(run_options)


def test_a_rerun_skips_finished_runs_resumes_stopped_ones_and_restarts_the_rest(tmp_path):
    sweep.open_sweep(tmp_path, SPEC)
    runs = {r.name: r for r in SPEC.runs}
    write_checkpoint(sweep.run_directory(tmp_path, runs["roll-aurora-0"]), 10)
    write_checkpoint(sweep.run_directory(tmp_path, runs["roll-aurora-1"]), 4)
    early = sweep.run_directory(tmp_path, runs["nav-hc-1"])
    early.mkdir(parents=True)
    (early / "archive.npz").write_bytes(b"the initial population")

    launches, finished = sweep.plan(tmp_path, SPEC, lambda run: 10)

    assert [r.name for r in finished] == ["roll-aurora-0"]
    by_name = {launch.run.name: launch for launch in launches}
    assert len(launches) == 7
    resumed = sweep.run_directory(tmp_path, runs["roll-aurora-1"])
    assert by_name["roll-aurora-1"].resume and not by_name["nav-hc-1"].resume
    assert sweeping.run_command(by_name["roll-aurora-1"], SPEC.run_options)[-4:] == [
        "--resume",
        str(resumed),
        "--iterations",
        "10",
    ]
    assert sweeping.run_command(by_name["nav-hc-1"], SPEC.run_options)[-2:] == ["--out", str(early)]
    assert not early.exists()  # moved aside, not deleted
    assert (tmp_path / "abandoned" / "nav-hc-1" / "archive.npz").read_bytes() == b"the initial population"
    assert by_name["nav-aurora-0"].log == tmp_path / "logs" / "nav-aurora-0.log"


def test_more_iterations_turn_a_finished_run_into_one_to_extend(tmp_path):
    sweep.open_sweep(tmp_path, SPEC)
    write_checkpoint(sweep.run_directory(tmp_path, SPEC.runs[0]), 10)
    launches, finished = sweep.plan(tmp_path, SPEC, lambda run: 20)
    assert not finished and launches[0].resume


def test_a_sweep_directory_holds_one_sweep(tmp_path):
    sweep.open_sweep(tmp_path / "s", SPEC)
    assert json.loads((tmp_path / "s" / "sweep.json").read_text())["tasks"] == ["roll", "nav"]
    sweep.open_sweep(tmp_path / "s", SPEC)  # the same sweep again: fine
    other = sweep.SweepSpec(("roll",), SPEC.variants, SPEC.seeds, SPEC.run_options)
    with pytest.raises(ConfigError, match=r"holds another sweep \(tasks \['roll', 'nav'\] there, \['roll'\] now\)"):
        sweep.open_sweep(tmp_path / "s", other)
    more_seeds = sweep.SweepSpec(SPEC.tasks, SPEC.variants, (0, 1, 2, 3), SPEC.run_options)
    sweep.open_sweep(tmp_path / "s", more_seeds)  # a sweep may grow
    assert json.loads((tmp_path / "s" / "sweep.json").read_text())["seeds"] == [0, 1, 2, 3]
    with pytest.raises(ConfigError, match="holds another sweep"):
        sweep.open_sweep(tmp_path / "s", SPEC)  # but not shrink
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="is not a sweep directory"):
        sweep.open_sweep(tmp_path / "busy", SPEC)
    assert (tmp_path / "busy" / "notes.txt").read_text() == "mine"


def test_two_sweeps_cannot_run_in_one_directory(tmp_path):
    sweep.open_sweep(tmp_path, SPEC)
    with sweep.locked(tmp_path), pytest.raises(ConfigError, match="another sweep is running"), sweep.locked(tmp_path):
        pass
    with sweep.locked(tmp_path):  # released
        pass


def test_the_latest_iteration_comes_from_the_metrics_lines(tmp_path):
    assert sweep.latest_iteration(tmp_path) == 0
    (tmp_path / "metrics.jsonl").write_text('{"iteration": 0}\n{"iteration": 5}\n{"itera')
    assert sweep.latest_iteration(tmp_path) == 5


@pytest.mark.parametrize(
    "address, says",
    [
        ("nonsense", "must look like HOST:PORT"),
        ("127.0.0.1:1", "no Ray cluster answers at `address` '127.0.0.1:1'"),
    ],
)
def test_a_ray_address_with_nothing_behind_it_fails_at_once(address, says):
    pytest.importorskip("ray")
    with pytest.raises(ConfigError, match=says):
        sweep.RayExecutor(lambda launch: ["true"], address)


def test_stop_requests_are_counted_in_the_sweep_directory_and_cleared_by_the_next_start(tmp_path):
    sweep.open_sweep(tmp_path, SPEC)
    assert sweep.request_stop(tmp_path) == 1 and sweep.request_stop(tmp_path) == 2
    launches, _ = sweep.plan(tmp_path, SPEC, lambda run: 10)
    assert not (tmp_path / ".stop").exists()
    sweep.request_stop(tmp_path)
    # A run not yet started when the stop came is not started at all.
    assert sweep.run_process(("true",), launches[0].log, launches[0].stop_marker) is None
    assert not launches[0].log.exists()
