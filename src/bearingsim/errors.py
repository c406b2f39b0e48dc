"""Error types. Bad input is a ``ValueError`` subclass that names the field, the value and what
is allowed, so that the CLI can print it on one line and exit with status 2."""

from __future__ import annotations


class BearingsimError(ValueError):
    """Base class of every error bearingsim raises on purpose."""


class InputError(BearingsimError):
    """An input value is not allowed.

    Parameters
    ----------
    field : str
        Name of the offending field, as the user wrote it (e.g. ``"rpm"``, ``"ball_diameter"``).
    value : object
        The value that was given.
    allowed : str
        What would have been accepted (e.g. ``"a positive speed such as 1500 rpm"``).
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"invalid {field}: {value!r}; allowed: {allowed}")


class SolverError(BearingsimError):
    """The time integration failed (non-finite state, step-size collapse, step budget)."""


class OutputError(BearingsimError):
    """An output file could not be written (read-only folder, disk full, name too long, ...).

    Parameters
    ----------
    path : str or Path
        The file that was being written.
    reason : str
        Why, e.g. ``"No space left on device"``.
    """

    def __init__(self, path, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"cannot write {self.path}: {reason}")
