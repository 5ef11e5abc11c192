"""Monte Carlo rank scans: states drawn in a box, ranks computed in Rust in chunks, on this
machine or on a cluster (:mod:`.cluster`)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _arrays, _clients, _files, _ranges
from .._progress import progress_bar
from ..model import Model
from .cluster import scan_on_cluster
from .fields import check_depth, check_tol, strong_algebra, system
from .results import ScanResult, ScanSummary, Summarizer
from .symbolic import SymbolicSystem

if TYPE_CHECKING:
    pass

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem

#: From this many states a scan of the full swimmer at depth 1 uses the box model by default.
LOCAL_MIN_STATES = 20_000


def rank_scan(
    model: ControlModel,
    n: int,
    low: ArrayLike,
    high: ArrayLike,
    depth: int = 2,
    impulse: str = "zero",
    seed: int = 0,
    client: object = None,
    progress: bool | None = True,
    tol: float | None = None,
    chunk: int = 100_000,
    algebra: str = "strong",
    keep: str = "all",
    most_singular: int = 10,
    stream: str | Path | None = None,
    local: bool | None = None,
) -> ScanResult | ScanSummary:
    r"""Ranks at ``n`` states drawn uniformly in the box ``[low, high]``.

    Parameters
    ----------
    model : Swimmer, paper.ClosedFormModel or SymbolicSystem
    n : int
        Number of states, ``1 <= n < 2**63``.
    low, high : (dim,) float arrays
        The box, ``low <= high`` (equal entries fix a coordinate).
    depth, impulse, tol, algebra
        As in :func:`lie_rank`.
    seed : int
        State ``i`` depends only on ``(seed, i)``: results are bit-identical for any thread
        count, any chunking and on a Dask cluster.
    client : dask.distributed.Client or concurrent.futures executor, optional
        Split the scan into chunks of ``chunk`` states run on the cluster's workers (or the
        executor's threads or processes, any start method).
    progress : bool or None
        A tqdm bar (``None``: on a terminal or in a Jupyter kernel).
    chunk : int
        States per chunk (``1 <= chunk <= 10**7``): per Dask task, per summary step.
    keep : {"all", "summary"}
        ``"all"`` keeps every state (``n * (2 dim + 1)`` floats, refused above the output limit
        of :func:`swimrs.set_output_limit`); ``"summary"`` keeps the rank histogram, the
        distribution of :math:`\sigma_{\min}/\sigma_{\max}` and the ``most_singular`` states, in
        memory independent of ``n`` (a scan of 10**10 states runs in constant memory).
    most_singular : int
        States with the smallest ratio a summary keeps (``0..10**6``).
    stream : str or path, optional
        A directory: every chunk's rows ``(state, rank, singular values)`` are also written
        there as ``rows_<first state>.npz`` (atomically), whatever ``keep``.
    local : bool or None
        For the full swimmer of the radial family at ``depth=1``: take ``A``, ``M_r^-1`` and
        their first shape derivatives from a certified Chebyshev model of the rigid rows on
        the scan's shape box (built once, then cached on the swimmer: see
        ``Swimmer.local_model``; values within ``solver_tol``, first derivatives within 100
        ``solver_tol`` at its off-grid checks) instead of a differentiated exterior solve per
        state; where no model can be certified on the box the solve serves. ``None``: when
        ``n >= 20000`` (the model costs a few thousand solves). The flag is the same for every
        chunk, so results stay bit-identical across chunkings and clusters.

    Returns
    -------
    ScanResult
        ``keep="all"``: ``states (n, dim)``, ``ranks (n,)``, ``singular_values (n, dim)``, with
        ``histogram``, ``quantiles()`` of :math:`\sigma_{\min}/\sigma_{\max}` and
        ``most_singular()``.
    ScanSummary
        ``keep="summary"``: the same ``histogram``, ``quantiles()``, ``most_singular()``,
        ``summary()`` and ``save()``, and ``files`` (the streamed chunks).

    Example
    -------
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> res = control.rank_scan(cf, 1000, low=[-1, -1, -3, -2, -2, -2], high=[1, 1, 3, 2, 2, 2],
    ...                        depth=1, impulse='zero', seed=0, progress=False)
    >>> res.histogram
    {6: 1000}
    """
    sysm = system(model, impulse)
    count = _ranges.integer(n, "n.scan")
    d, t, strong = check_depth(depth, sysm), check_tol(tol), strong_algebra(algebra)
    summary = _arrays.choice(keep, "keep", ("all", "summary")) == "summary"
    n_keep = _ranges.integer(most_singular, "most_singular")
    dim = len(sysm.names)
    lo = _arrays.real_array(low, "low", (1,))
    hi = _arrays.real_array(high, "high", (1,))
    for name, a in (("low", lo), ("high", hi)):
        if a.shape[0] != dim:
            raise _arrays.InputError(f"{name} must have {dim} entries, got {a.shape[0]}")
    bad = np.flatnonzero(lo > hi)
    if bad.size:
        k = int(bad[0])
        raise _arrays.InputError(f"low[{k}]={lo[k]} > high[{k}]={hi[k]}: the box needs low <= high")
    s = _ranges.integer(seed, "seed.scan")
    loc = _arrays.boolean(local, "local", allow_none=True)
    use_box = bool(count >= LOCAL_MIN_STATES if loc is None else loc)
    size = _ranges.integer(chunk, "chunk")
    out_dir = _stream_dir(stream)
    if client is not None:
        _clients.check_client(client)
    if not summary:
        # refused before any work when the rows do not fit under the output limit
        try:
            _arrays.check_output(count * (2 * dim + 1), f"a rank scan of {count} states")
        except _arrays.InputError as e:
            raise _arrays.InputError(
                f'{e}; keep="summary" scans any number of states in constant memory'
            ) from None
    bar, update = progress_bar(count, progress, count >= 10_000, "rank scan", "state")
    acc = Summarizer(dim, n_keep) if summary else None
    parts: list[NDArray[np.float64]] = []
    files: list[Path] = []

    def take(first: int, rows: NDArray[np.float64]) -> None:
        if out_dir is not None:
            files.append(_write_rows(out_dir, first, rows))
        if acc is not None:
            acc.add(rows)
        else:
            parts.append(rows)

    try:
        if client is None and not summary and out_dir is None:
            take(0, sysm.core.scan(d, lo, hi, s, 0, count, t, update, strong, use_box))
        elif client is None:
            for first in range(0, count, size):
                m = min(size, count - first)
                take(first, sysm.core.scan(d, lo, hi, s, first, m, t, None, strong, use_box))
                if update is not None:
                    update(first + m, count)
        else:
            scan_on_cluster(
                client, model, impulse, d, lo, hi, s, t, strong, count, size, take, use_box
            )
            if update is not None:
                update(count, count)
    finally:
        if bar is not None:
            bar.close()
    meta = dict(dim=dim, depth=d, impulse=impulse, algebra=algebra, seed=s, tol=t, low=lo, high=hi)
    if acc is not None:
        return ScanSummary(
            count=count,
            names=sysm.names,
            rank_counts=acc.ranks,
            ratio_counts=acc.counts,
            ratio_min=acc.lo,
            ratio_max=acc.hi,
            singular_states=acc.states,
            singular_ratios=acc.ratios,
            files=files,
            **meta,  # type: ignore[arg-type]
        )
    rows = parts[0] if len(parts) == 1 else np.concatenate(parts)
    return ScanResult(
        states=rows[:, :dim],  # views of the one output array (no second pass over memory)
        ranks=rows[:, dim].astype(np.int64),
        singular_values=rows[:, dim + 1 :],
        names=sysm.names,
        **meta,  # type: ignore[arg-type]
    )


def _stream_dir(stream: Any) -> Path | None:
    if stream is None:
        return None
    p = Path(_files.path_text(stream, "stream", file=False))
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _arrays.InputError(f"stream={str(p)!r} is not a usable directory: {e}") from None
    return p


def _write_rows(directory: Path, first: int, rows: NDArray[np.float64]) -> Path:
    path = directory / f"rows_{first:019d}.npz"
    _files.write_atomic(path, lambda fh: np.savez(fh, first=first, rows=rows))
    return path
