"""Runs on disk: the runner around the algorithm's loop, the run directory, checkpoints,
the watchdog and the compilation cache."""
