"""Errors a user can act on: the CLI prints their message and exits with code 2."""


class CtlrlError(Exception):
    """Base of every error whose message tells the user what to fix."""


class UsageError(CtlrlError):
    """Bad input from the command line: an unknown figure, profile, benchmark group, option value."""
