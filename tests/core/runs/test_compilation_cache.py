from pathlib import Path

from aurora_core.runs.compilation_cache import cache_directory


def test_the_cache_defaults_to_the_user_cache_directory():
    assert cache_directory({"XDG_CACHE_HOME": "/c"}) == Path("/c/aurora/jax-compilation")
    assert cache_directory({}) == Path.home() / ".cache" / "aurora" / "jax-compilation"


def test_the_environment_names_another_directory_or_turns_it_off():
    assert cache_directory({"AURORA_COMPILATION_CACHE": "/tmp/x"}) == Path("/tmp/x")
    for off in ("off", "0", "", "OFF", "none"):
        assert cache_directory({"AURORA_COMPILATION_CACHE": off}) is None
