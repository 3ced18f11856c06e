"""Any robot of an MJCF file on MuJoCo's C library, behind ``--sim mujoco -o sim.model=PATH``
(registered by aurora_plugins.mujoco_hexapod, whose ``mujoco`` simulator it serves)."""
