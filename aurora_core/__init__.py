"""aurora's core: protocols, the plugin host, configuration and the AURORA engine.

The core imports no concrete plugin; plugins import ``hookimpl`` from here.
"""

from aurora_core.host.hookspecs import hookimpl

__all__ = ["hookimpl"]
__version__ = "0.1.0"
