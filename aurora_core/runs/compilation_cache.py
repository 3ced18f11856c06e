"""JAX's persistent compilation cache, on by default for every command that compiles
(``aurora run``, ``reevaluate``, ``show`` and ``explore``).

A second run of the same configuration then loads its compiled programs from disk
instead of compiling them again (docs/benchmarks.md has the measured saving), and a
re-evaluation loads the run's own evaluation program.
``AURORA_COMPILATION_CACHE`` names another directory, or turns the cache off with
``off``. Programs that call back into the host (the mujoco simulator's physics) are
not cached by JAX; everything else is, however quickly it compiled: JAX's default
keeps only programs that took a second or more, and a mujoco run's 60-odd small
programs (about 0.08 s each) were compiled again by every run.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

ENVIRONMENT_VARIABLE = "AURORA_COMPILATION_CACHE"
OFF = ("", "0", "off", "false", "no", "none")


def cache_directory(environ: Mapping[str, str] = os.environ) -> Path | None:
    """Where compiled programs are kept, or None when the cache is off."""
    value = environ.get(ENVIRONMENT_VARIABLE)
    if value is not None:
        return None if value.strip().lower() in OFF else Path(value).expanduser()
    base = environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "aurora" / "jax-compilation"


def enable(directory: Path | None) -> None:
    """Point JAX's persistent cache at ``directory`` (a no-op for None)."""
    if directory is None:
        return
    import jax

    directory.mkdir(parents=True, exist_ok=True)
    jax.config.update("jax_compilation_cache_dir", str(directory))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)


def enable_configured(environ: Mapping[str, str] = os.environ) -> Path | None:
    """``enable`` the directory ``environ`` names (``cache_directory``); returns it, or
    None when the cache is off or its directory cannot be made (a warning names it: the
    command then compiles everything, as without a cache)."""
    directory = cache_directory(environ)
    try:
        enable(directory)
    except OSError as error:
        logging.getLogger(__name__).warning(
            "no compilation cache: %s; set %s to a writable directory, or to off", error, ENVIRONMENT_VARIABLE
        )
        return None
    return directory
