"""Plugins with the mistakes of docs/plugins.md's error table, one per module."""
