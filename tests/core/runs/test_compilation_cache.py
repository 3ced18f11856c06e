from pathlib import Path

from aurora_core.runs.compilation_cache import cache_directory, enable_configured


def test_the_cache_defaults_to_the_user_cache_directory():
    assert cache_directory({"XDG_CACHE_HOME": "/c"}) == Path("/c/aurora/jax-compilation")
    assert cache_directory({}) == Path.home() / ".cache" / "aurora" / "jax-compilation"


def test_the_environment_names_another_directory_or_turns_it_off():
    assert cache_directory({"AURORA_COMPILATION_CACHE": "/tmp/x"}) == Path("/tmp/x")
    for off in ("off", "0", "", "OFF", "none"):
        assert cache_directory({"AURORA_COMPILATION_CACHE": off}) is None


def test_the_cache_keeps_programs_however_quickly_they_compiled(tmp_path):
    import subprocess
    import sys

    code = (
        "import jax; from pathlib import Path; from aurora_core.runs.compilation_cache import enable; "
        f"enable(Path({str(tmp_path / 'cache')!r})); jax.jit(lambda x: x * 2 + 1)(1.0).block_until_ready()"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    assert any((tmp_path / "cache").iterdir()), "a program of a few milliseconds is cached too"


def test_a_cache_directory_that_cannot_be_made_is_a_warning_not_a_failure(tmp_path, caplog):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    assert enable_configured({"AURORA_COMPILATION_CACHE": str(blocker / "cache")}) is None
    assert "no compilation cache" in caplog.text and "AURORA_COMPILATION_CACHE" in caplog.text
