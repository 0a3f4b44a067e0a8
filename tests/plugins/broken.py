"""A user's module that fails as it is imported (tests/test_plugin_kinds.py)."""

raise RuntimeError("this module is broken")
