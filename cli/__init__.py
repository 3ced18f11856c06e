"""The ``aurora`` command line (installed as the ``aurora_cli`` package)."""
