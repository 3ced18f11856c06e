"""A component's options, read from its factory, and checked before it is built."""

from dataclasses import dataclass

import pytest

from aurora_core.errors import ConfigError
from aurora_core.host.kinds import BY_NAME
from aurora_core.host.options import REQUIRED, checked_options, option_specs


@dataclass(frozen=True)
class Widget:
    size: int
    rate: float = 0.5
    mode: str = "fast"
    cap: int | None = None
    bounds: tuple[float, ...] = (0.0, 1.0)
    task: object = None  # a descriptor's context argument


def check(**options):
    return checked_options(Widget, BY_NAME["descriptor"], "descriptor 'widget'", options)


def test_a_dataclass_options_are_its_fields_less_the_runs_context():
    specs, open_ended = option_specs(Widget, BY_NAME["descriptor"])
    assert [(s.name, s.type_name, s.default) for s in specs] == [
        ("size", "int", REQUIRED),
        ("rate", "float", 0.5),
        ("mode", "str", "fast"),
        ("cap", "int | None", None),
        ("bounds", "tuple[float, ...]", (0.0, 1.0)),
    ]
    assert not open_ended


def test_values_are_conformed_to_their_types():
    assert check(size=3, rate=1, bounds=[1, 2], cap=None) == {
        "size": 3,
        "rate": 1.0,
        "bounds": (1.0, 2.0),
        "cap": None,
    }
    assert isinstance(check(rate=1)["rate"], float)


@pytest.mark.parametrize(
    "options, says",
    [
        ({"size": "three"}, "descriptor.size of descriptor 'widget' must be int, got 'three'"),
        ({"size": True}, "must be int"),
        ({"rate": "fast"}, "must be float"),
        ({"bounds": 3}, "must be tuple[float, ...]"),
        ({"cap": 1.5}, "must be int | None"),
    ],
)
def test_a_value_of_the_wrong_type_is_refused(options, says):
    with pytest.raises(ConfigError, match=says.replace("[", r"\[").replace("|", r"\|")):
        check(**options)


def test_an_unknown_option_suggests_the_closest_and_lists_all():
    with pytest.raises(ConfigError) as caught:
        check(rat=0.1)
    message = str(caught.value)
    assert "unknown option descriptor.rat (did you mean 'rate'?)" in message
    assert "bounds, cap, mode, rate, size" in message


def test_a_context_argument_cannot_be_set():
    with pytest.raises(ConfigError, match="'task' is supplied by the run"):
        check(task="nav")


def test_a_factory_taking_any_keyword_accepts_any_option():
    def factory(size: int = 1, **options):
        return options

    specs, open_ended = option_specs(factory, BY_NAME["selector"])
    assert [s.name for s in specs] == ["size"] and open_ended
    assert checked_options(factory, BY_NAME["selector"], "selector 'x'", {"other": 1}) == {"other": 1}
