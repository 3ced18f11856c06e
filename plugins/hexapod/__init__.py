"""The pexod hexapod shared by the brax and mujoco simulators: a library, not a plugin."""
