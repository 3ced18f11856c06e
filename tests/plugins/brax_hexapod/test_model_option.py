"""brax runs the pexod hexapod only: a robot's file is refused before anything loads."""

import pytest

from aurora_core.errors import ConfigError
from aurora_plugins.brax_hexapod.simulator import BraxHexapod


def test_a_model_file_on_brax_is_refused_with_the_simulator_that_takes_it():
    with pytest.raises(ConfigError, match=r"brax runs the pexod hexapod only, not sim.model='ant.xml'.*`sim` mujoco"):
        BraxHexapod(model="ant.xml")
