"""Errors that the CLI reports as a clean message with exit code 2."""

from __future__ import annotations

from collections.abc import Iterable


class AuroraError(Exception):
    """A problem the user can fix; its message says how."""


class ConfigError(AuroraError):
    """A configuration value is invalid."""


class UnknownComponentError(AuroraError):
    """No installed plugin provides a component of that kind and name."""

    def __init__(self, kind: str, name: str, available: Iterable[str]):
        self.kind, self.name, self.available = kind, name, sorted(available)
        choices = ", ".join(self.available) or "none installed"
        super().__init__(f"unknown {kind} {name!r}; installed {kind}s: {choices}")


class DuplicateComponentError(AuroraError):
    """Two plugins register a component of the same kind under the same name."""

    def __init__(self, kind: str, name: str, first: str, second: str):
        self.kind, self.name, self.first, self.second = kind, name, first, second
        super().__init__(
            f"{kind} {name!r} is registered twice: by {first} and by {second}; "
            "uninstall one of them or rename its component"
        )
