"""Errors that the CLI reports as a clear message with exit status 2 (no traceback)."""


class UserError(Exception):
    """Bad input from the user: a config, a path, a flag. The message says what and how to fix."""


class ConfigError(UserError):
    """A config file or override that does not validate; the message names each key path."""
