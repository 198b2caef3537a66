"""The one exception type the command line turns into a one-line message and a non-zero exit."""


class UserError(Exception):
    """Something the user can fix: the message says what was wrong and how to fix it."""
