"""How a ``softlube`` process ends when something outside it intervenes.

SIGTERM becomes :class:`Terminated` in the main thread (as SIGINT becomes KeyboardInterrupt),
so that ``finally`` blocks run: a sweep stops its workers, temporaries are removed, and
:func:`softlube.cli.app.main` prints one line and returns 143. A stdout that cannot be
written (a full device, a closed pipe) is pointed at devnull once the failure is reported,
so that the interpreter's final flush does not fail a second time at exit.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

__all__ = ["Terminated", "sigterm_raises", "silence_stdout", "stdout_fails"]


class Terminated(BaseException):
    """SIGTERM, raised in the main thread (like KeyboardInterrupt for SIGINT), so that
    ``finally`` blocks run: a sweep stops its workers, temporaries are removed."""


def _raise_terminated(signum, frame):
    raise Terminated


@contextlib.contextmanager
def sigterm_raises():
    """While running, SIGTERM raises :class:`Terminated` (only the main thread can set a
    handler; elsewhere, e.g. main() called from a thread, the handler is left alone)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def silence_stdout() -> None:
    """Point stdout at devnull, so that the interpreter's final flush of what could not be
    written does not raise again at exit."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


def stdout_fails() -> bool:
    try:
        sys.stdout.flush()
    except OSError:
        return True
    return False
