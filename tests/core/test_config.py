"""Configuration layering and validation."""

import pytest

from aurora_core.config import PRESETS, read_config_file, resolve_config
from aurora_core.errors import ConfigError


def test_flags_override_file_override_preset():
    config = resolve_config(
        "paper",
        {"iterations": 7, "batch_size": 5, "components": {"task": "nav"}},
        {"iterations": 3, "components": {"descriptor": "mes"}},
    )
    assert config.iterations == 3
    assert config.batch_size == 5
    assert config.log_every == PRESETS["paper"]["log_every"]
    assert (config.components.task, config.components.descriptor) == ("nav", "mes")


def test_preset_can_come_from_the_file():
    assert resolve_config(None, {"preset": "paper"}).iterations == PRESETS["paper"]["iterations"]


def test_component_options_merge_per_section():
    config = resolve_config(None, {"options": {"sim": {"pipeline": "generalized", "x": 1}}},
                            {"options": {"sim": {"x": 2}}})
    assert config.component_options("sim") == {"pipeline": "generalized", "x": 2}


@pytest.mark.parametrize(
    ("file_values", "flags", "fragment"),
    [
        ({}, {"iterations": 0}, "iterations must be a positive integer, got 0"),
        ({"batch_size": "many"}, {}, "batch_size must be a positive integer, got 'many'"),
        ({"iteratons": 3}, {}, "unknown key 'iteratons'"),
        ({"components": {"robot": "x"}}, {}, "unknown key 'robot' in components"),
        ({"options": {"robot": {}}}, {}, "unknown options section 'robot'"),
        ({}, {"target_size": 1}, "target_size must be an integer of at least 2"),
    ],
)
def test_invalid_values_are_named(file_values, flags, fragment):
    with pytest.raises(ConfigError, match=fragment):
        resolve_config(None, file_values, flags)


def test_unknown_preset_lists_presets():
    with pytest.raises(ConfigError, match="unknown preset 'fast'; valid presets: quick, paper"):
        resolve_config("fast")


def test_config_file_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("iterations = = 3")
    with pytest.raises(ConfigError, match="bad.toml"):
        read_config_file(bad)
    with pytest.raises(ConfigError, match="cannot read config file"):
        read_config_file(tmp_path / "missing.toml")


def test_a_preset_sets_component_options_that_a_file_or_flag_overrides():
    assert resolve_config().options["container"]["size_gain"] == 0.1
    assert "container" not in resolve_config("paper").options
    overridden = resolve_config(None, {"options": {"container": {"size_gain": 0.3, "k": 10}}})
    assert overridden.options["container"] == {"size_gain": 0.3, "k": 10}
