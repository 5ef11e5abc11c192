"""The results of a rank scan: every state (:class:`ScanResult`) or a summary in bounded memory
(:class:`ScanSummary`), both a :class:`Scan`."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .. import _arrays, _files, _ranges
from .._display import repr_line, short, summary_html
from ..model import Model
from .symbolic import SymbolicSystem

if TYPE_CHECKING:
    import pandas

#: What the control functions take: a swimmer model or a symbolic control-affine system.
ControlModel = Model | SymbolicSystem


@dataclass(repr=False)
class Scan:
    r"""What every rank scan has (:class:`ScanResult`, :class:`ScanSummary`): its settings, the
    rank :attr:`histogram`, the :meth:`quantiles` of :math:`\sigma_{\min}/\sigma_{\max}`, the
    :meth:`most_singular` states, a JSON-ready :meth:`summary` and :meth:`save`."""

    dim: int
    depth: int
    impulse: str
    algebra: str
    seed: int
    tol: float
    low: NDArray[np.float64]
    high: NDArray[np.float64]
    names: list[str]

    @property
    def n(self) -> int:
        """Number of states scanned."""
        raise NotImplementedError

    @property
    def histogram(self) -> dict[int, int]:
        """Number of states of each rank."""
        raise NotImplementedError

    def quantiles(self, qs: tuple[float, ...] = (0.0, 0.01, 0.5, 0.99, 1.0)) -> dict[float, float]:
        r"""Quantiles of :math:`\sigma_{\min}/\sigma_{\max}`, each ``q`` in ``[0, 1]``."""
        raise NotImplementedError

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        r"""The ``k`` states with the smallest :math:`\sigma_{\min}/\sigma_{\max}`, ``(k, dim)``."""
        raise NotImplementedError

    def _singular(self, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The ``k`` most singular states and their ratios, for :meth:`summary`."""
        raise NotImplementedError

    def summary(self, k: int = 5) -> dict[str, object]:
        """A JSON-ready summary: settings, rank histogram, ratio quantiles and the ``k`` most
        singular states with their ratios."""
        states, ratios = self._singular(_arrays.integer(k, "k", 0))
        return {
            "n": int(self.n),
            "dim": self.dim,
            "depth": self.depth,
            "impulse": self.impulse,
            "algebra": self.algebra,
            "seed": self.seed,
            "tol": self.tol,
            "state": self.names,
            "low": self.low.tolist(),
            "high": self.high.tolist(),
            "rank_histogram": {str(a): b for a, b in self.histogram.items()},
            "ratio_quantiles": {str(a): b for a, b in self.quantiles().items()},
            "most_singular": [
                {"state": q.tolist(), "ratio": float(r)}
                for q, r in zip(states, ratios, strict=True)
            ],
        }

    def save(self, path: str | Path) -> Path:
        """Writes the scan (see the subclass), atomically; returns the path written."""
        raise NotImplementedError

    def _rows(self) -> list[tuple[str, Any]]:
        q = self.quantiles((0.0, 0.5))
        return [
            ("n", self.n),
            ("dim", self.dim),
            ("depth", self.depth),
            ("impulse", self.impulse),
            ("histogram", self.histogram),
            ("min_ratio", q[0.0]),
            ("median_ratio", q[0.5]),
        ]

    def __repr__(self) -> str:
        return repr_line(type(self).__name__, self._rows())

    def _repr_html_(self) -> str:
        """A summary table: the settings, the rank histogram and quantiles of
        ``sigma_min / sigma_max``."""
        quant = ", ".join(f"{q:g}: {v:.3g}" for q, v in self.quantiles().items())
        rows = [
            ("states", short(self.n)),
            ("state", short(", ".join(self.names), 120)),
            ("low", short(self.low)),
            ("high", short(self.high)),
            ("depth", short(self.depth)),
            ("impulse", self.impulse),
            ("algebra", self.algebra),
            ("tol", short(self.tol)),
            ("seed", short(self.seed)),
            ("states of each rank", _histogram_text(self.histogram, self.n)),
            ("quantiles of sigma_min / sigma_max", quant),
        ]
        return summary_html(f"{type(self).__name__}: rank scan of {self.n} states", rows)


def _histogram_text(histogram: dict[int, int], n: int | None = None) -> str:
    """``"rank 6: 980, rank 5: 20"`` (highest rank first; with ``n``, percentages)."""
    parts = []
    for rank, count in sorted(histogram.items(), reverse=True):
        share = f" ({100 * count / n:.3g} %)" if n else ""
        parts.append(f"rank {rank}: {count}{share}")
    return ", ".join(parts)


@dataclass(repr=False)
class ScanResult(Scan):
    """A Monte Carlo rank scan (see :func:`rank_scan`).

    Example
    -------
    >>> from swimrs import control, paper
    >>> cf = paper.ClosedFormModel()
    >>> res = control.rank_scan(cf, 100, low=[-1] * 6, high=[1] * 6, depth=1, impulse='zero',
    ...                        seed=0, progress=False)
    >>> res.histogram
    {6: 100}
    >>> res.states.shape, res.singular_values.shape
    ((100, 6), (100, 6))
    """

    states: NDArray[np.float64]
    ranks: NDArray[np.int64]
    singular_values: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of states scanned."""
        return len(self.ranks)

    @property
    def ratio(self) -> NDArray[np.float64]:
        r"""The ratio :math:`\sigma_{\min}/\sigma_{\max}` per state, ``(n,)``; 0 for a state whose
        fields all vanish (rank 0, every singular value 0), as the streamed summary counts it."""
        sv = self.singular_values
        top = sv[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            out: NDArray[np.float64] = np.where(top > 0, sv[:, -1] / np.where(top > 0, top, 1), 0.0)
        return out

    @property
    def histogram(self) -> dict[int, int]:
        """Number of states of each rank."""
        r, c = np.unique(self.ranks, return_counts=True)
        return {int(a): int(b) for a, b in zip(r, c, strict=True)}

    def quantiles(self, qs: tuple[float, ...] = (0.0, 0.01, 0.5, 0.99, 1.0)) -> dict[float, float]:
        r"""Quantiles of :math:`\sigma_{\min}/\sigma_{\max}`, each ``q`` in ``[0, 1]``."""
        return {q: float(np.quantile(self.ratio, _quantile(q))) for q in _quantile_list(qs)}

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        r"""The ``k`` states with the smallest :math:`\sigma_{\min}/\sigma_{\max}`, ``(k, dim)``."""
        kk = _arrays.integer(k, "k", 0)
        return self.states[np.argsort(self.ratio, kind="stable")[:kk]]

    def _singular(self, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        order = np.argsort(self.ratio, kind="stable")[:k]
        return self.states[order], self.ratio[order]

    def to_pandas(self) -> pandas.DataFrame:
        r"""The scan as a ``pandas.DataFrame``: one row per state, the state's coordinates
        (columns named as :attr:`names`), ``rank``, ``ratio`` (:math:`\sigma_{\min}/\sigma_{\max}`)
        and the singular values ``sv1..``. Needs pandas (``pip install pandas``).

        Example
        -------
        >>> from swimrs import control, paper
        >>> res = control.rank_scan(paper.ClosedFormModel(), 20, low=[-1] * 6, high=[1] * 6,
        ...                         depth=1, impulse="zero", seed=0, progress=False)
        >>> df = res.to_pandas()
        >>> df.shape, int(df["rank"].min())
        ((20, 14), 6)
        """
        pd = _pandas("ScanResult.to_pandas")
        data: dict[str, Any] = {n: self.states[:, i] for i, n in enumerate(self.names)}
        data["rank"] = self.ranks
        data["ratio"] = self.ratio
        for k in range(self.singular_values.shape[1]):
            data[f"sv{k + 1}"] = self.singular_values[:, k]
        return pd.DataFrame(data)

    def save(self, path: str | Path) -> Path:
        """Writes ``path`` (``.npz``, suffix added when missing: states, ranks, singular
        values, box) and the same path with ``.json`` (the :meth:`summary`), each atomically;
        returns the ``.npz`` path."""
        target = _files.npz_path(path, "ScanResult.save")

        def npz(fh: Any) -> None:
            np.savez(
                fh,
                states=self.states,
                ranks=self.ranks,
                singular_values=self.singular_values,
                low=self.low,
                high=self.high,
            )

        _files.write_atomic(target, npz)
        _files.write_json(target.with_suffix(".json"), self.summary())
        return target


def _pandas(what: str) -> Any:
    try:
        import pandas
    except ImportError:
        raise ModuleNotFoundError(f"{what} needs pandas: pip install pandas") from None
    return pandas


def _quantile_list(qs: Any) -> list[float]:
    try:
        return list(qs)
    except TypeError:
        raise _arrays.InputError(
            f"qs must be a sequence of quantiles in [0, 1], got {qs!r}"
        ) from None


def _quantile(q: Any) -> float:
    return _ranges.real(q, "quantile")


#: Bins per decade of the histogram of ``log10(sigma_min / sigma_max)`` behind the quantiles of
#: a summary scan, over ``[RATIO_FLOOR, 1]``.
RATIO_BINS_PER_DECADE = 1000
#: Smallest ratio the summary histogram resolves (smaller ratios, and zeros, fall in its first
#: bin; the exact minimum is kept apart).
RATIO_FLOOR = 1e-20


@dataclass(repr=False)
class ScanSummary(Scan):
    r"""A rank scan kept as a summary (``rank_scan(..., keep="summary")``): the rank histogram,
    the distribution of :math:`\sigma_{\min}/\sigma_{\max}` as a histogram of its logarithm
    (quantiles to ``1 / RATIO_BINS_PER_DECADE`` of a decade; minimum and maximum exact) and the
    ``k`` most singular states, in memory independent of the number of states."""

    count: int
    rank_counts: NDArray[np.int64]
    ratio_counts: NDArray[np.int64]
    ratio_min: float
    ratio_max: float
    singular_states: NDArray[np.float64]
    singular_ratios: NDArray[np.float64]
    files: list[Path] = field(default_factory=list)

    @property
    def n(self) -> int:
        """Number of states scanned."""
        return self.count

    @property
    def histogram(self) -> dict[int, int]:
        """Number of states of each rank."""
        return {int(r): int(c) for r, c in enumerate(self.rank_counts) if c}

    def quantiles(self, qs: tuple[float, ...] = (0.0, 0.01, 0.5, 0.99, 1.0)) -> dict[float, float]:
        r"""Quantiles of :math:`\sigma_{\min}/\sigma_{\max}` from the histogram.

        The geometric middle of the bin holding each quantile (within a factor
        ``10**(0.5 / RATIO_BINS_PER_DECADE)``, 0.12 %, of the exact quantile, for ratios above
        ``RATIO_FLOOR``); 0 and 1 give the exact minimum and maximum."""
        cum = np.cumsum(self.ratio_counts)
        edges = ratio_edges()
        out = {}
        for q in _quantile_list(qs):
            x = _quantile(q)
            if x == 0.0:
                out[q] = self.ratio_min
            elif x == 1.0:
                out[q] = self.ratio_max
            else:
                b = int(np.searchsorted(cum, x * self.n, side="left"))
                mid = np.sqrt(edges[b] * edges[b + 1])
                out[q] = float(min(max(mid, self.ratio_min), self.ratio_max))
        return out

    def most_singular(self, k: int = 10) -> NDArray[np.float64]:
        r"""The ``k`` kept states with the smallest :math:`\sigma_{\min}/\sigma_{\max}`,
        ``(k, dim)``."""
        kk = _arrays.integer(k, "k", 0, len(self.singular_states))
        return self.singular_states[:kk]

    def _singular(self, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return self.singular_states[:k], self.singular_ratios[:k]

    def save(self, path: str | Path) -> Path:
        """Writes the :meth:`summary` (with every kept state) as JSON, atomically."""
        try:
            target = Path(path)
        except TypeError:
            raise _arrays.InputError(f"path must be a str or a path, got {path!r}") from None
        if target.suffix != ".json":
            target = target.with_name(target.name + ".json")
        _files.write_json(target, self.summary(len(self.singular_states)))
        return target


def ratio_edges() -> NDArray[np.float64]:
    decades = int(round(-np.log10(RATIO_FLOOR)))
    return np.logspace(-decades, 0, decades * RATIO_BINS_PER_DECADE + 1)


class Summarizer:
    """Accumulates scan rows ``(state, rank, singular values)`` chunk by chunk."""

    def __init__(self, dim: int, keep: int) -> None:
        self.dim, self.keep = dim, keep
        self.ranks = np.zeros(dim + 1, dtype=np.int64)
        self.edges = ratio_edges()
        self.counts = np.zeros(len(self.edges) - 1, dtype=np.int64)
        self.lo, self.hi = np.inf, -np.inf
        self.states = np.zeros((0, dim))
        self.ratios = np.zeros(0)

    def add(self, rows: NDArray[np.float64]) -> None:
        d = self.dim
        self.ranks += np.bincount(rows[:, d].astype(np.int64), minlength=d + 1)[: d + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(rows[:, d + 1] > 0, rows[:, -1] / rows[:, d + 1], 0.0)
        self.lo, self.hi = min(self.lo, float(ratio.min())), max(self.hi, float(ratio.max()))
        clipped = np.clip(ratio, self.edges[0], 1.0)
        self.counts += np.histogram(clipped, bins=self.edges)[0]
        states = np.concatenate([self.states, rows[:, :d]])
        ratios = np.concatenate([self.ratios, ratio])
        best = np.argsort(ratios, kind="stable")[: self.keep]
        self.states, self.ratios = states[best], ratios[best]
