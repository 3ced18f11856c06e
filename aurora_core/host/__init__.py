"""The plugin host: the kinds of component, one ``register_<kind>`` hook per kind, the
registry of installed components, and their options. Imports no jax."""
