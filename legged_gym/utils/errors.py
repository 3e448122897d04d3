"""The one error a user's own mistake raises: scripts print its message and exit 2, never a traceback."""


class ConfigError(ValueError):
    """A config, a command line or a file the user gave cannot be used; the message names the fix."""
