"""Helpers of the robustness tests (issue 15): a hard time limit, so that a hang fails the test
instead of blocking the suite."""

from __future__ import annotations

import contextlib
import signal
import threading

import pytest


class TimeLimitExceeded(Exception):
    """Raised in the main thread when a :func:`time_limit` expires."""


@contextlib.contextmanager
def time_limit(seconds: float):
    """Fail with TimeLimitExceeded if the block runs longer than ``seconds`` of wall time.

    SIGALRM interrupts pure-Python loops (pint's evaluation of '10**10**10' is one); it is only
    available in the main thread on POSIX, elsewhere the block runs unguarded.
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def _expired(signum, frame):
        raise TimeLimitExceeded(f"took longer than {seconds} s")

    previous = signal.signal(signal.SIGALRM, _expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@pytest.fixture
def limit():
    """The :func:`time_limit` context manager, as a fixture."""
    return time_limit
