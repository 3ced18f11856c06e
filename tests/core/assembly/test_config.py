"""Configuration layering and validation."""

import dataclasses

import pytest

from aurora_core.assembly.config import (
    PRESETS,
    ComponentNames,
    parse_option_assignments,
    read_config_file,
    resolve_config,
)
from aurora_core.errors import ConfigError
from aurora_core.host.kinds import KINDS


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
    config = resolve_config(
        None, {"options": {"sim": {"pipeline": "generalized", "x": 1}}}, {"options": {"sim": {"x": 2}}}
    )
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
    assert resolve_config().options["container"] == {"size_gain": 0.1}
    assert "container" not in resolve_config("paper").options
    overridden = resolve_config(None, {"options": {"container": {"size_gain": 0.3, "k": 10}}})
    assert overridden.options["container"] == {"size_gain": 0.3, "k": 10}


def test_container_target_size_option_is_the_target_size_setting():
    config = resolve_config(None, {"options": {"container": {"target_size": 50}}})
    assert config.target_size == 50  # not the quick preset's 1,000
    assert "target_size" not in config.component_options("container")


def test_encoder_latent_dim_option_is_the_latent_dim_setting():
    assert resolve_config(None, {"options": {"encoder": {"latent_dim": 7}}}).latent_dim == 7


def test_a_later_layer_wins_whichever_way_the_setting_is_written():
    assert resolve_config(None, {"options": {"encoder": {"latent_dim": 7}}}, {"latent_dim": 5}).latent_dim == 5
    assert resolve_config(None, {"latent_dim": 5}, {"options": {"encoder": {"latent_dim": 7}}}).latent_dim == 7
    assert resolve_config(None, {"target_size": 80}, {"options": {"container": {"target_size": 60}}}).target_size == 60


def test_one_layer_giving_two_values_of_one_setting_is_refused():
    with pytest.raises(ConfigError, match=r"latent_dim = 5 and options.encoder.latent_dim = 7"):
        resolve_config(None, {"latent_dim": 5, "options": {"encoder": {"latent_dim": 7}}})
    assert resolve_config(None, {"target_size": 9, "options": {"container": {"target_size": 9}}}).target_size == 9


def test_option_assignments_parse_as_toml_values():
    assert parse_option_assignments(
        ["encoder.latent_dim=7", "simulator.pipeline=generalized", "container.eps=0.5", "task.x=[1, 2]"]
    ) == {
        "encoder": {"latent_dim": 7},
        "sim": {"pipeline": "generalized"},
        "container": {"eps": 0.5},
        "task": {"x": [1, 2]},
    }


@pytest.mark.parametrize(
    "assignment", ["latent_dim=7", "encoder.latent_dim", "encoder.=3", "container.grid.=3", "container.a.b.c=1"]
)
def test_malformed_option_assignment_is_refused(assignment):
    with pytest.raises(ConfigError, match="KIND.OPTION=VALUE or KIND.NAME.OPTION=VALUE"):
        parse_option_assignments([assignment])


def test_an_option_qualified_by_a_component_name_applies_to_that_component_only():
    flags = {
        "options": parse_option_assignments(
            ["container.grid.cells=5", "container.grid.low=-2", "container.unstructured.k=3"]
        )
    }
    assert flags["options"] == {"container": {"grid": {"cells": 5, "low": -2}, "unstructured": {"k": 3}}}
    grid = resolve_config(None, None, {**flags, "components": {"container": "grid"}})
    assert grid.component_options("container") == {"cells": 5, "low": -2}
    assert resolve_config(None, None, flags).component_options("container") == {"size_gain": 0.1, "k": 3}
    # A later layer's plain option wins over an earlier layer's qualified one, and the reverse.
    layered = resolve_config(
        None,
        {"options": {"container": {"grid": {"cells": 5}}}},
        {"options": {"container": {"cells": 7}}, "components": {"container": "grid"}},
    )
    assert layered.component_options("container") == {"cells": 7}
    qualified_target = resolve_config(None, None, {"options": {"container": {"unstructured": {"target_size": 50}}}})
    assert qualified_target.target_size == 50 and "target_size" not in qualified_target.preset_settings


def test_unknown_options_section_suggests_the_closest():
    with pytest.raises(ConfigError, match="did you mean 'encoder'"):
        resolve_config(None, {"options": {"encodr": {"latent_dim": 3}}})


def test_preset_component_options_apply_only_to_the_component_they_name():
    assert resolve_config(None).component_options("container") == {"size_gain": 0.1}
    other = resolve_config(None, {"components": {"container": "grid"}})
    assert other.component_options("container") == {}
    qualified = resolve_config(None, {"components": {"container": "containers:unstructured"}})
    assert qualified.component_options("container") == {"size_gain": 0.1}


def test_components_have_one_field_per_kind():
    assert [f.name for f in dataclasses.fields(ComponentNames)] == [kind.key for kind in KINDS]
    assert all(getattr(ComponentNames(), kind.key) == kind.default for kind in KINDS)
