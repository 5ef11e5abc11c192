"""A rank scan on a Dask cluster: chunks of states, each a Rust batch on a worker."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _clients
from ..model import Model
from .fields import system
from .symbolic import SymbolicSystem

if TYPE_CHECKING:
    pass

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem


def scan_chunk(
    model: Any,
    impulse: str,
    depth: int,
    low: Any,
    high: Any,
    seed: int,
    start: int,
    count: int,
    tol: float,
    strong: bool,
    local: bool = False,
) -> NDArray[np.float64]:
    """One chunk of a scan (run on a Dask worker)."""
    core = system(model, impulse).core
    return np.asarray(
        core.scan(depth, low, high, seed, start, count, tol, None, strong, local),
        dtype=np.float64,
    )


#: Chunks in flight at once on a cluster (results are taken in order as they complete).
CLUSTER_WINDOW = 16


def scan_on_cluster(
    client: Any,
    model: Any,
    impulse: str,
    d: int,
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    s: int,
    t: float,
    strong: bool,
    count: int,
    size: int,
    take: Any,
    local: bool = False,
) -> None:
    """Chunks of the scan on Dask workers, at most :data:`CLUSTER_WINDOW` in flight, results
    taken in the order of their first state."""
    starts = iter(range(0, count, size))
    pending: list[tuple[int, Any]] = []

    def submit() -> bool:
        first = next(starts, None)
        if first is None:
            return False
        m = min(size, count - first)
        args = (model, impulse, d, lo, hi, s, first, m, t, strong, local)
        pending.append((first, _clients.submit(client, scan_chunk, *args)))
        return True

    while len(pending) < CLUSTER_WINDOW and submit():
        pass
    try:
        while pending:
            first, fut = pending[0]
            take(first, _clients.result(fut))
            pending.pop(0)
            submit()
    except BaseException:
        _clients.cancel(f for _, f in pending)
        raise
