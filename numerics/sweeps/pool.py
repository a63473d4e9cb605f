"""The executors of a sweep, and how their workers stop.

``make_executor(executor, workers, n_tasks)`` returns the executor a sweep submits its points
to: the one given (a ``concurrent.futures.Executor``, or a Dask client through its
``get_executor()``), or one the sweep owns: an :class:`InlineExecutor` for one worker, else a
process pool whose workers

- ignore SIGINT: Ctrl-C reaches the terminal's whole process group, and only the sweep
  decides what happens next (it stops the workers: :func:`stop_pool`), so no worker prints
  its own traceback;
- exit when the sweep's process dies, even by SIGKILL (nothing else would stop them): each
  worker polls its parent pid every PARENT_POLL_S seconds from a daemon thread, and exits
  when it changes (the worker was reparented: its parent is gone).

``stop_pool(pool)`` is what an interrupted sweep (KeyboardInterrupt, SIGTERM) does with a pool
it owns: cancel the points not started, terminate the workers (SIGTERM, then SIGKILL after
STOP_S seconds) and reap them, so that no child outlives the sweep and the interpreter's exit
does not wait for the points being computed.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import os
import signal
import threading
import time

__all__ = ["PARENT_POLL_S", "STOP_S", "InlineExecutor", "make_executor", "stop_pool"]

PARENT_POLL_S = 0.5  # how often a worker checks that its parent lives
STOP_S = 2.0  # how long stop_pool waits for a terminated worker before it kills it


class InlineExecutor(cf.Executor):
    """Runs each task at submit time in this process (``workers=1``; debugging)."""

    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            fut.set_exception(exc)
        return fut


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)  # the parent is gone: nobody will read this worker's result


def _init_worker() -> None:
    """Initializer of every pool worker (module docstring)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    threading.Thread(
        target=_watch_parent, args=(os.getppid(),), name="softlube-parent-watch", daemon=True
    ).start()


def make_executor(executor, workers, n_tasks):
    """(executor, owned): the given one (a Dask Client through get_executor()), or a new one
    owned by the sweep (in-process for one worker or one task, else a process pool)."""
    if executor is not None:
        if not isinstance(executor, cf.Executor) and hasattr(executor, "get_executor"):
            return executor.get_executor(), False
        if not hasattr(executor, "submit"):
            raise TypeError(
                f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
            )
        return executor, False
    n = workers or os.cpu_count() or 1
    if n == 1 or n_tasks <= 1:
        return InlineExecutor(), True
    return cf.ProcessPoolExecutor(max_workers=min(n, n_tasks), initializer=_init_worker), True


def stop_pool(pool) -> None:
    """Cancel the pending points and end the workers now (module docstring)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    # the pipe ends this process holds, taken before shutdown() drops the references
    ends = [
        getattr(getattr(pool, queue, None), end, None)
        for queue, end in (("_result_queue", "_writer"), ("_call_queue", "_reader"))
    ]
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    deadline = time.monotonic() + STOP_S
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(max(0.0, deadline - time.monotonic()))
    for p in procs:
        with contextlib.suppress(Exception):
            if p.is_alive():
                p.kill()
                p.join(STOP_S)
    # A worker killed while sending its result leaves the pool's manager thread waiting for
    # the rest of the message, and the call-queue feeder waiting to write to workers that are
    # gone: both would block the interpreter's exit (it joins them). This process holds the
    # other ends of both pipes (the workers inherited them): closing them gives the manager
    # an EOF and the feeder an EPIPE, so both threads finish. (CPython's ProcessPoolExecutor
    # internals: an attribute absent on another version is skipped.)
    for conn in ends:
        if conn is not None:
            with contextlib.suppress(Exception):
                conn.close()
