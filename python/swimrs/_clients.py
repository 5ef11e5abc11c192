"""Work on a client: a ``dask.distributed.Client`` or a ``concurrent.futures`` executor.

One checker for every ``client=`` argument, one submit (``pure=False`` for Dask only: an
executor's ``submit`` takes no such keyword), and one wait that Ctrl-C ends: results are taken
with a short timeout in a loop, so ``KeyboardInterrupt`` reaches the caller at once, and the
futures not yet started are cancelled on the way out. Process pools work with any start
method: a ``fork`` worker copies a parent whose thread pool is running, and the core gives such
a child a thread pool of its own (``batch::on_pool``).
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
import time
from collections.abc import Callable, Iterable
from typing import Any

from ._arrays import InputError, describe

__all__ = ["check_client", "results", "submit"]

#: Seconds between two looks at a future (the latency of Ctrl-C).
POLL = 0.1


def check_client(client: Any) -> Any:
    """``client`` itself when it has a callable ``submit``."""
    if not callable(getattr(client, "submit", None)):
        raise InputError(
            "client must have a submit(fn, *args) method (a dask Client or a "
            f"concurrent.futures executor), got {describe(client)}"
        )
    return client


def _is_dask(client: Any) -> bool:
    return type(client).__module__.split(".")[0] == "distributed"


#: When a job was last interrupted in this worker process (``time.monotonic()``), or None.
_interrupted_at: float | None = None
#: Seconds after an interrupt during which a worker process refuses the jobs queued behind it.
DRAIN = 2.0


#: Whether this worker process's main thread is inside a job (:class:`Guarded`).
_in_job = False


def _worker_sigint(signum: int, frame: Any) -> None:
    """A worker process's SIGINT handler: inside a job, ``KeyboardInterrupt`` as usual (the
    core's long work stops by its own flag); between jobs only the time is noted. Between jobs
    the executor may be writing a result to its pipe, and an exception there would cut the
    message short and leave the caller's executor waiting for its end forever (found when a
    Ctrl-C reached a pool of workers sending 6 MB results)."""
    global _interrupted_at
    _interrupted_at = time.monotonic()
    if _in_job:
        raise KeyboardInterrupt


def _guard_worker_signals() -> None:
    """Installs :func:`_worker_sigint` in a worker process's main thread, once (where Python's
    default handler is in place: a handler of the user's is left alone)."""
    if threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _worker_sigint)


class Guarded:
    """A job as a worker process runs it: a Ctrl-C reaches every process of the terminal's
    group, so a worker interrupted in one job would otherwise start the jobs already queued
    for it (minutes of work the caller no longer waits for, and an exit that waits for them);
    for :data:`DRAIN` seconds after an interrupt a worker process refuses its queued jobs at
    once, and an interrupt between jobs is noted instead of raised (:func:`_worker_sigint`).
    Threads of the caller's own process are never refused."""

    def __init__(self, fn: Callable[..., Any]) -> None:
        self.fn = fn

    def __call__(self, *args: Any) -> Any:
        global _interrupted_at, _in_job
        worker = multiprocessing.parent_process() is not None
        if worker:
            _guard_worker_signals()
        if worker and _interrupted_at is not None and time.monotonic() - _interrupted_at < DRAIN:
            raise KeyboardInterrupt("an earlier job of this worker was interrupted")
        main = threading.current_thread() is threading.main_thread()
        if main:
            _in_job = True
        try:
            return self.fn(*args)
        except KeyboardInterrupt:
            if worker:
                _interrupted_at = time.monotonic()
            raise
        finally:
            if main:
                _in_job = False


def submit(client: Any, fn: Callable[..., Any], *args: Any) -> Any:
    """``client.submit(fn, *args)`` (``pure=False`` on Dask), the job :class:`Guarded`; the
    future it returns must have a ``result()``."""
    job = Guarded(fn)
    fut = client.submit(job, *args, pure=False) if _is_dask(client) else client.submit(job, *args)
    if not callable(getattr(fut, "result", None)):
        raise InputError(
            f"client.submit returned {describe(fut)}, not a future with a result() method"
        )
    return fut


def result(fut: Any) -> Any:
    """``fut.result()``, waited for in steps of :data:`POLL` seconds (Ctrl-C ends the wait)."""
    while True:
        try:
            return fut.result(timeout=POLL)
        except TimeoutError:
            continue
        except RuntimeError as e:
            # CPython: a Ctrl-C landing inside Condition.wait's lock release surfaces as
            # "cannot release un-acquired lock" with the KeyboardInterrupt as its context
            if isinstance(e.__context__, KeyboardInterrupt):
                raise KeyboardInterrupt from e
            raise
        except Exception as e:
            # dask raises its own TimeoutError (a subclass on recent versions, not on old ones)
            if type(e).__name__ == "TimeoutError":
                continue
            raise


def results(futures: Iterable[Any]) -> list[Any]:
    """The results of ``futures`` in order; on any exception (Ctrl-C included) the futures not
    yet done are cancelled first."""
    pending = list(futures)
    out = []
    try:
        for f in pending:
            out.append(result(f))
    except BaseException:
        cancel(pending)
        raise
    return out


def cancel(futures: Iterable[Any]) -> None:
    """Cancel every future that supports it (best effort)."""
    for f in futures:
        c = getattr(f, "cancel", None)
        if callable(c):
            try:
                c()
            except Exception:  # a cancel that fails leaves a future running, nothing worse
                pass
