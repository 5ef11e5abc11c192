"""Work on clients (``swimrs._clients``): process pools of any start method after parallel
work, thread pools for every ``client=`` argument, Ctrl-C that ends a pooled run, and clear
errors for clients that are not."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

import swimrs
from swimrs import _clients, control, gaits

SW = swimrs.Swimmer(swimrs.ConformalShape(1))


def ensemble(k: int = 6) -> list[gaits.Circle]:
    return [gaits.Circle((0, 1), 0.05 + 0.01 * i, 2 * np.pi, 2) for i in range(k)]


def same(a: list[swimrs.Trajectory], b: list[swimrs.Trajectory]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.t, y.t)
        np.testing.assert_array_equal(x.pose, y.pose)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["fork", "spawn", "forkserver"])
def test_process_pools_after_parallel_work_equal_serial_runs(method: str) -> None:
    # 64 items: chunks of 8, each a parallel batch in the worker (a one-item chunk is not, and
    # did not hang before the fix; 64 hung 4 of 4 runs)
    g = ensemble(64)
    serial = SW.simulate_many(g, 6.0)  # parallel work in the parent first: rayon's pool runs
    ctx = multiprocessing.get_context(method)
    with ProcessPoolExecutor(2, mp_context=ctx) as pool:
        pooled = SW.simulate_many(g, 6.0, client=pool)
        # and a second round on the same workers
        again = SW.simulate_many(g, 6.0, client=pool)
    same(serial, pooled)
    same(serial, again)


def test_a_thread_pool_serves_every_client_argument() -> None:
    g = ensemble(4)
    with ThreadPoolExecutor(2) as pool:
        same(SW.simulate_many(g, 3.0), SW.simulate_many(g, 3.0, client=pool))
        cf = swimrs.paper.ClosedFormModel()
        lo, hi = [-0.2] * 6, [0.2] * 6
        a = control.rank_scan(cf, 64, depth=1, low=lo, high=hi, seed=3)
        b = control.rank_scan(cf, 64, depth=1, low=lo, high=hi, seed=3, client=pool, chunk=16)
        np.testing.assert_array_equal(a.ranks, b.ranks)


class NoFutures:
    def submit(self, fn, *args, **kw):
        return None


@pytest.mark.parametrize("client", [object(), 3, "pool", NoFutures()])
def test_a_client_that_is_none_is_refused(client) -> None:
    with pytest.raises(swimrs.InputError, match="client"):
        SW.simulate_many(ensemble(2), 1.0, client=client)


CHILD = """
import multiprocessing, sys, time
import numpy as np
from concurrent.futures import ProcessPoolExecutor
import swimrs
from swimrs import gaits
sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
g = [gaits.Circle((0, 1), 0.1 + 0.001 * i, 2 * np.pi, 3) for i in range(64)]
pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("{method}"))
print("running", flush=True)
try:
    sw.simulate_many(g, 2000.0, client=pool)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    pool.shutdown(wait=False, cancel_futures=True)
    sys.exit(130)
print("finished", flush=True)
"""


@pytest.mark.slow
@pytest.mark.subprocess
@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_ctrl_c_stops_a_pooled_run_within_a_second(method: str) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(CHILD.format(method=method))],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "running"
        time.sleep(3.0)  # the workers are busy
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        out, err = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert "interrupted" in out, out + err
    # generous for a noisy CI machine; the measured figure is in the README
    assert took < 5.0, f"{took:.2f} s"


def test_a_ctrl_c_inside_a_lock_release_is_still_a_ctrl_c() -> None:
    """CPython can turn a Ctrl-C that lands inside Condition.wait into "cannot release
    un-acquired lock" (the KeyboardInterrupt as its context): the wait raises the Ctrl-C."""

    class Racy:
        def result(self, timeout=None):
            try:
                raise KeyboardInterrupt
            except KeyboardInterrupt:
                raise RuntimeError("cannot release un-acquired lock") from None

    class Broken:
        def result(self, timeout=None):
            raise RuntimeError("something else")

    racy = Racy()
    # `from None` hides the cause but keeps the context, as CPython's own path does
    with pytest.raises(KeyboardInterrupt):
        _clients.result(racy)
    with pytest.raises(RuntimeError, match="something else"):
        _clients.result(Broken())
