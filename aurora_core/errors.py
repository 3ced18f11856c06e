"""Errors that the CLI reports as a clean message with exit code 2."""

from __future__ import annotations

import contextlib
import difflib
from collections.abc import Iterable, Iterator
from typing import Any


class AuroraError(Exception):
    """A problem the user can fix; its message says how."""


class ConfigError(AuroraError):
    """A configuration value is invalid."""


class ContractError(AuroraError):
    """A component does not meet its protocol's contract; the message names its plugin."""


class ComponentFailure(AuroraError):  # noqa: N818  (a public name plugins may catch)
    """A component raised while the run was going; the message names it and its plugin."""

    @property
    def resumable(self) -> bool:
        """Whether resuming could get past it: a resource that failed or ran out (a full
        disk, memory, a lost device), not a bug, which a resume would meet again."""
        cause = self.__cause__
        return isinstance(cause, (OSError, MemoryError)) or "RESOURCE_EXHAUSTED" in str(cause)


def did_you_mean(given: str, choices: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices``, or nothing. Case is
    ignored: ``AE`` suggests ``ae``."""
    choices = list(choices)
    by_folded = {choice.casefold(): choice for choice in choices}
    close = difflib.get_close_matches(str(given).casefold(), list(by_folded), n=1, cutoff=0.6)
    return f" (did you mean {by_folded[close[0]]!r}?)" if close else ""


@contextlib.contextmanager
def blamed(prefix: str, error_type: type[AuroraError]) -> Iterator[None]:
    """Turn any error that is not already an AuroraError into ``error_type`` with one
    line, ``prefix: Type: first line of the message``; the original is its cause."""
    try:
        yield
    except AuroraError:
        raise
    except Exception as error:
        first_line = (str(error).strip().splitlines() or [""])[0][:300]
        raise error_type(f"{prefix}: {type(error).__name__}: {first_line}") from error


class UnknownComponentError(AuroraError):
    """No installed plugin provides a component of that kind and name."""

    def __init__(self, kind: str, name: str, available: Iterable[str], broken: Iterable[str] = ()):
        self.kind, self.name, self.available = kind, name, sorted(available)
        choices = ", ".join(self.available) or "none installed"
        message = f"unknown {kind} {name!r}{did_you_mean(name, self.available)}; installed {kind}s: {choices}"
        broken = list(broken)
        if broken:
            message += (
                ". These plugins failed to load, and one may provide it: "
                + "; ".join(broken)
                + " (`aurora plugins list` shows them)"
            )
        super().__init__(message)


class DuplicateComponentError(AuroraError):
    """Two plugins register a component of the same kind under the same name."""

    def __init__(self, kind: str, name: str, providers: list[str], plugins: list[str]):
        self.kind, self.name, self.providers = kind, name, providers
        choices = " or ".join(f"{plugin}:{name}" for plugin in plugins)
        super().__init__(
            f"{kind} {name!r} is registered by {' and by '.join(providers)}; "
            f"choose one with its qualified name ({choices}), or uninstall one of them"
        )


def setting(name: str) -> str:
    """How a message names a setting the user gave (``batch_size``, ``out``): in
    backticks. The Python API leaves it so, the keyword it is; the CLI prints its flag
    (``--batch-size``), so that each front end names what its user typed and no flag is
    spelled outside it."""
    return f"`{name}`"


def require_positive_integer(name: str, value: Any) -> None:
    """A ConfigError, ``NAME must be a positive integer, got VALUE``, unless ``value``
    is an int >= 1 (a bool is not one)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{name} must be a positive integer, got {value!r}{positive_integer_fix(name, value)}")


def positive_integer_fix(name: str, value: Any) -> str:
    """How to fix a value that should be a positive integer: ``; pass NAME=100`` for
    the string "100", ``; pass NAME=1 or more`` for 0. ``name`` may say where it was
    given first (``evolve: log_every``)."""
    name = name.rpartition(": ")[2]
    if isinstance(value, str) and value.strip().isdigit() and int(value) >= 1:
        return f"; pass {name}={int(value)}"
    if isinstance(value, float) and value.is_integer() and value >= 1:
        return f"; pass {name}={int(value)}"
    if isinstance(value, int) and not isinstance(value, bool) and value < 1:
        return f"; pass {name}=1 or more"
    return ""


def require_positive_integers(source: Any, names: tuple[str, ...]) -> None:
    """``require_positive_integer`` for each attribute of ``source`` named (a component's
    options, in its ``__post_init__``): the first that is not an int >= 1 raises."""
    for name in names:
        require_positive_integer(name, getattr(source, name))


def bare_name(name: str) -> str:
    """A component's name without the plugin that qualifies it: ``mine:conv-ae`` -> ``conv-ae``."""
    return str(name).rpartition(":")[2]
