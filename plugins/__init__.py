"""aurora's built-in plugins (installed as ``aurora_plugins``).

Each subpackage's ``__init__`` holds only its hook implementations, declared as an
``aurora`` entry point in pyproject.toml, the same path a third-party plugin takes.
The implementations live in sibling modules, imported only when built.
"""
