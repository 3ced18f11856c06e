"""A component's options are its factory's keyword arguments: a dataclass's fields.

They are read from the factory itself, so ``aurora plugins show`` can print them and
a run can reject an unknown or mistyped option before anything is built.
"""

from __future__ import annotations

import dataclasses
import inspect
import types
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from aurora_core.errors import ConfigError, did_you_mean
from aurora_core.host.kinds import Kind

REQUIRED = inspect.Parameter.empty


@dataclass(frozen=True)
class OptionSpec:
    """One option of a component: its name, type (None: not declared) and default."""

    name: str
    annotation: Any
    default: Any = REQUIRED

    @property
    def type_name(self) -> str:
        if self.annotation is None:
            return "any"
        if isinstance(self.annotation, type):
            return self.annotation.__name__
        return str(self.annotation).replace("typing.", "")


def factory_keywords(factory: Any) -> tuple[list[OptionSpec], bool]:
    """Every keyword argument ``factory`` takes (a dataclass: its ``__init__``, InitVars
    included), and whether it also takes ``**options``."""
    try:
        hints = typing.get_type_hints(factory)
    except Exception:
        hints = {}
    try:
        parameters = inspect.signature(factory).parameters.values()
    except (TypeError, ValueError):
        return [], True
    specs, open_ended = [], False
    for parameter in parameters:
        if parameter.kind is inspect.Parameter.VAR_KEYWORD:
            open_ended = True
        elif parameter.kind in (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD):
            hint = hints.get(parameter.name)
            if isinstance(hint, dataclasses.InitVar):
                hint = hint.type
            specs.append(OptionSpec(parameter.name, hint, parameter.default))
    return specs, open_ended


def option_specs(factory: Any, kind: Kind) -> tuple[list[OptionSpec], bool]:
    """The options of ``factory`` (the run's context arguments left out), and whether it
    also takes any other keyword (``**options``)."""
    specs, open_ended = factory_keywords(factory)
    return [spec for spec in specs if spec.name not in kind.context], open_ended


def accepted_context(factory: Any, context: dict[str, Any]) -> dict[str, Any]:
    """The part of the run's ``context`` that ``factory`` takes."""
    specs, open_ended = factory_keywords(factory)
    names = {spec.name for spec in specs}
    return {name: value for name, value in context.items() if open_ended or name in names}


def checked_options(factory: Any, kind: Kind, owner: str, options: dict[str, Any]) -> dict[str, Any]:
    """``options`` checked against the factory's: every name known, every value of its
    type (TOML arrays become tuples, integers may stand for floats)."""
    specs, open_ended = option_specs(factory, kind)
    by_name = {spec.name: spec for spec in specs}
    checked = {}
    for name, value in options.items():
        if name in kind.context:
            raise ConfigError(f"{owner}: option {name!r} is supplied by the run and cannot be set")
        spec = by_name.get(name)
        if spec is None:
            if open_ended:
                checked[name] = value
                continue
            valid = ", ".join(sorted(by_name)) or "none"
            raise ConfigError(
                f"unknown option {kind.key}.{name}{did_you_mean(name, by_name)} for {owner}; "
                f"its options: {valid} (aurora plugins show {kind.name} NAME lists them)"
            )
        try:
            checked[name] = _conform(value, spec.annotation)
        except TypeError:
            raise ConfigError(f"option {kind.key}.{name} of {owner} must be {spec.type_name}, got {value!r}") from None
    return checked


# A scalar annotation: what passes as it, and the value it passes as (a TOML integer may
# stand for a float; a bool is never an int).
_SCALARS: dict[Any, tuple[Callable[[Any], bool], Callable[[Any], Any]]] = {
    bool: (lambda v: isinstance(v, bool), lambda v: v),
    int: (lambda v: isinstance(v, int) and not isinstance(v, bool), lambda v: v),
    float: (lambda v: isinstance(v, (int, float)) and not isinstance(v, bool), float),
    str: (lambda v: isinstance(v, str), lambda v: v),
}


def _conform(value: Any, annotation: Any) -> Any:
    """``value`` as ``annotation`` asks, or TypeError. Types it cannot judge pass."""
    if annotation is None or annotation is Any:
        return value
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        return _conform_union(value, annotation)
    if annotation in _SCALARS:
        accepts, converted = _SCALARS[annotation]
        if accepts(value):
            return converted(value)
        raise TypeError(annotation)
    if annotation is tuple or origin is tuple:
        return _conform_tuple(value, annotation)
    return value


def _conform_union(value: Any, annotation: Any) -> Any:
    for member in typing.get_args(annotation):
        if member is type(None):
            if value is None:
                return None
            continue
        try:
            return _conform(value, member)
        except TypeError:
            pass
    raise TypeError(annotation)


def _conform_tuple(value: Any, annotation: Any) -> tuple:
    """A list or tuple as ``tuple[X, ...]``, ``tuple[X, Y]`` or a bare ``tuple`` asks."""
    if not isinstance(value, (list, tuple)):
        raise TypeError(annotation)
    members = typing.get_args(annotation)
    if len(members) == 2 and members[1] is Ellipsis:
        return tuple(_conform(v, members[0]) for v in value)
    if members and len(members) == len(value):
        return tuple(_conform(v, m) for v, m in zip(value, members, strict=True))
    if members:
        raise TypeError(annotation)
    return tuple(value)
