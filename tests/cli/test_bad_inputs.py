"""Every bad input: exit code 2, one message naming the bad value (and the valid
choices where there are some), no traceback, and the output directory untouched."""

import pytest
from typer.testing import CliRunner

from aurora_cli.app import app

runner = CliRunner()


@pytest.fixture
def files(tmp_path):
    (tmp_path / "broken.toml").write_text("iterations = [1,")
    (tmp_path / "typo.toml").write_text("iteratons = 5\n")
    (tmp_path / "section.toml").write_text("[options.encodr]\nlatent_dim = 3\n")
    (tmp_path / "plain").mkdir()
    return tmp_path


CASES = [
    (["--iterations", "0"], "--iterations must be a positive integer, got 0; pass 1 or more"),
    (["--batch-size", "-3"], "--batch-size must be a positive integer, got -3"),
    (["--checkpoint-every", "0"], "--checkpoint-every must be a positive integer, got 0"),
    (["--target-size", "1"], "--target-size must be an integer of at least 2, got 1; pass 2 or more"),
    (["--descriptor", "AE"], "unknown descriptor 'AE' (did you mean 'ae'?)"),
    (["--iterations", "40000000", "--batch-size", "128"], "more than the counter holds"),
    (["--seed", "abc"], "Invalid value for '--seed'"),
    (["--preset", "huge"], "unknown preset 'huge'; valid presets: quick, paper"),
    (["--preset", "papr"], "did you mean 'paper'"),
    (["--task", "nope"], "unknown task 'nope'; installed tasks: forw,"),
    (["--sim", "bullet"], "unknown simulator 'bullet'"),
    (["--descriptor", "aee"], "unknown descriptor 'aee' (did you mean 'ae'?)"),
    (["--controller", "mpl"], "unknown controller 'mpl' (did you mean 'mlp'?)"),
    (["--encoder", "conv"], "unknown encoder 'conv'"),
    (["--container", "gird"], "unknown container 'gird' (did you mean 'grid'?)"),
    (["--selector", "uniformm"], "unknown selector 'uniformm' (did you mean 'uniform'?)"),
    (["--variation", "gaussian"], "unknown variation 'gaussian'"),
    (["--reporters", "run-directory,tensorbord"], "unknown reporter 'tensorbord' (did you mean 'tensorboard'?)"),
    (["-o", "encoder.latent_dimm=7"], "unknown option encoder.latent_dimm (did you mean 'latent_dim'?)"),
    (["-o", "encoder.max_epochs=many"], "option encoder.max_epochs of encoder 'conv-ae'"),
    (["-o", "latent_dim"], "-o 'latent_dim' must look like KIND.OPTION=VALUE"),
    (["-o", "container.gird.cells=5"], "options for container 'gird' (options.container.gird) (did you mean 'grid'?)"),
    (["--container", "grid", "--descriptor", "hc", "--target-size", "50"], "does not apply to container 'grid'"),
    (["--container", "grid", "--descriptor", "hc", "-o", "container.target_size=50"], "no container-size control"),
    (["--container", "grid", "--descriptor", "ae", "--sim", "mujoco"], "without bounds in standard deviations"),
    (["--container", "grid", "--descriptor", "mes", "--sim", "mujoco"], "needs its low, high, cells"),
    (["--container", "grid", "-o", "container.descriptor_space=1"], "option 'descriptor_space' is supplied by the run"),
    (["-o", "descriptor.task=nav"], "option 'task' is supplied by the run"),
    (["--latent-dim", "5", "-o", "encoder.latent_dim=7"], "give one of them"),
    (["--config", "{tmp}/absent.toml"], "absent.toml"),
    (["--config", "{tmp}/broken.toml"], "broken.toml' is not valid TOML"),
    (["--config", "{tmp}/typo.toml"], "unknown key 'iteratons'"),
    (["--config", "{tmp}/typo.toml"], "did you mean 'iterations'"),
    (["--config", "{tmp}/section.toml"], "unknown options section 'encodr'"),
    (["--resume", "{tmp}/plain"], "plain' has no checkpoint.msgpack, so it cannot be resumed"),
    (["--resume", "{tmp}/absent-run"], "absent-run' has no checkpoint.msgpack"),
]


@pytest.mark.parametrize("args, says", CASES, ids=[" ".join(a)[:40] for a, _ in CASES])
def test_a_bad_input_exits_2_naming_it_and_writes_nothing(files, args, says):
    out = files / "out"
    args = [a.replace("{tmp}", str(files)) for a in args]
    before = sorted(p.name for p in files.iterdir())
    result = runner.invoke(app, ["run", *args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert says in " ".join(result.output.split()), result.output
    if "Invalid value" not in says:  # Typer's own usage errors are its boxed panel
        assert len(result.output.strip().splitlines()) == 1, result.output
    assert "Traceback" not in result.output
    assert not out.exists()
    assert sorted(p.name for p in files.iterdir()) == before


def test_an_existing_directory_is_never_overwritten(files):
    taken = files / "taken"
    taken.mkdir()
    (taken / "archive.npz").write_text("precious")
    result = runner.invoke(app, ["run", "--sim", "mujoco", "--out", str(taken)])
    assert result.exit_code == 2 and "already exists and is not empty" in result.output
    assert (taken / "archive.npz").read_text() == "precious"


SWEEP_CASES = [
    (["--variants", "aurora,aurx"], "unknown descriptor 'aurx'; installed descriptors: ae, hc, mes"),
    (["--variants", "aurora,aurx"], "the paper's variants are aurora, mes, hc"),
    (["--tasks", "roll,rol"], "unknown task 'rol'"),
    (["--seeds", "0"], "--seeds must be at least 1, got 0"),
    (["--executor", "slurm"], "unknown executor 'slurm'; valid executors: local, ray"),
    (["--jobs", "0"], "--jobs must be at least 1, got 0"),
    (["--address", "10.0.0.1:6379"], "--address is for --executor ray"),
    (["--executor", "ray", "--address", "nonsense"], "--address 'nonsense' must look like HOST:PORT"),
    (["--seed", "4"], "--seed cannot be given to a sweep"),
    (["--iterations", "0"], "run nav-aurora-0: --iterations must be a positive integer, got 0"),
    (["--bogus", "3"], "No such option: --bogus"),
]


@pytest.mark.parametrize("args, says", SWEEP_CASES, ids=[" ".join(a)[:40] for a, _ in SWEEP_CASES])
def test_a_bad_sweep_exits_2_naming_it_and_writes_nothing(tmp_path, args, says):
    out = tmp_path / "sweep"
    result = runner.invoke(app, ["sweep", "--out", str(out), *args])
    assert result.exit_code == 2, result.output
    assert says in " ".join(result.output.split()), result.output
    assert "Traceback" not in result.output
    assert not out.exists()


def test_a_sweep_directory_of_another_sweep_or_of_anything_else_is_left_alone(tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    result = runner.invoke(app, ["sweep", "--out", str(other), "--sim", "mujoco"])
    assert result.exit_code == 2 and "is not a sweep directory" in " ".join(result.output.split())
    assert [p.name for p in other.iterdir()] == ["notes.txt"]


@pytest.mark.parametrize(
    "source, out, extra, says",
    [
        ("absent", "report", [], "'{tmp}/absent' is not a directory"),
        ("plain", "report", [], "holds no finished run directories"),
        ("plain", "taken", [], "'{tmp}/taken' already exists and is not empty"),
        ("plain", "report", ["--compact-runs", "taken"], "--compact-runs '{tmp}/taken' already exists"),
        ("plain", "report", ["--compact-runs", "plain/compact"], "is inside '{tmp}/plain'"),
    ],
)
def test_a_bad_report_exits_2_naming_it(files, source, out, extra, says):
    (files / "taken").mkdir()
    (files / "taken" / "coverage.csv").write_text("precious")
    extra = [str(files / e) if e in ("taken", "plain/compact") else e for e in extra]
    result = runner.invoke(app, ["report", str(files / source), "--out", str(files / out), *extra])
    assert result.exit_code == 2, result.output
    assert says.replace("{tmp}", str(files)) in " ".join(result.output.split()), result.output
    assert (files / "taken" / "coverage.csv").read_text() == "precious"
    assert not (files / "report").exists() and not (files / "plain" / "compact").exists()


@pytest.fixture
def read_only(tmp_path):
    """A read-only file system (a tmpfs mounted ro, as root), else a directory without
    write permission (which root could write anyway)."""
    import os
    import subprocess

    mount = tmp_path / "read-only"
    mount.mkdir()
    if (
        subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=1m,ro", "tmpfs", str(mount)], capture_output=True
        ).returncode
        == 0
    ):
        yield mount
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)
        return
    if os.geteuid() == 0:
        pytest.skip("cannot mount here, and root writes in any directory")
    mount.chmod(0o555)
    yield mount
    mount.chmod(0o755)


@pytest.mark.parametrize(
    "where, says",
    [
        ("{tmp}/a-file/run", "is below '{tmp}/a-file', which is a file"),
        ("{tmp}/a-file", "is a file, not a directory"),
        ("{tmp}/missing/deeper/run", "is in a directory that does not exist ('{tmp}/missing/deeper')"),
        ("{read_only}/run", "cannot be written: '{read_only}' is read-only or not yours"),
    ],
    ids=["parent-is-a-file", "out-is-a-file", "parent-missing", "read-only"],
)
@pytest.mark.parametrize("command", ["run", "sweep", "report"])
def test_an_output_directory_that_cannot_be_written_exits_2_before_anything_starts(
    files, read_only, where, says, command
):
    (files / "a-file").write_text("not a directory")
    out = where.format(tmp=files, read_only=read_only)
    before = sorted(p.name for p in files.iterdir())
    args = {
        "run": ["run", "--sim", "mujoco", "--out", out],
        "sweep": ["sweep", "--out", out, "--sim", "mujoco"],
        "report": ["report", str(files), "--out", out],
    }[command]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert says.format(tmp=files, read_only=read_only) in " ".join(result.output.split()), result.output
    assert len(result.output.strip().splitlines()) == 1, result.output
    assert "Traceback" not in result.output
    assert sorted(p.name for p in files.iterdir()) == before
