"""The controllability claims of Section 4, decided numerically by :mod:`swimrs.control`
(exact Jacobians, SVD ranks) at sampled states, for the closed-form model and for the full
Mason–Burdick model (boundary integrals): theorems control_3_p0, control_3_drift and
control_general, the singular and invariant sets, the scallop theorem."""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from ... import control
from ...gaits import Fourier
from ...shapes import RadialShape
from ...swimmer import Swimmer
from ..closed_form import ClosedFormModel
from ..printed import PrintedPaper
from .claim import Claim, Settings, verdict


def _box(dim: int, impulse: str) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = -np.ones(dim), np.ones(dim)
    lo[2], hi[2] = -np.pi, np.pi
    k = 6 if impulse == "free" else 3
    lo[k:], hi[k:] = -2.0, 2.0
    return lo, hi


def _scan_line(label: str, res: control.Scan) -> str:
    q = res.quantiles((0.0, 0.5))
    count = res.n
    return (
        f"| {label} | {count} | {res.depth} | {res.algebra} | {res.histogram} | "
        f"{q[0.0]:.2e} | {q[0.5]:.2e} |"
    )


_SCAN_HEAD = [
    "| model | states | depth | algebra | rank histogram | min sigma_min/sigma_max | median |",
    "|---|---|---|---|---|---|---|",
]


@lru_cache(maxsize=4)
def _models(cfg: Settings) -> list[tuple[str, Any, int]]:
    """The models every rank claim samples, built once per settings (their compiled control
    systems are cached on them)."""
    out: list[tuple[str, Any, int]] = [
        ("closed form (derived)", ClosedFormModel(cfg.mass, cfg.rho, cfg.eps), cfg.n_closed),
        (
            "closed form (printed)",
            ClosedFormModel(cfg.mass, cfg.rho, cfg.eps, printed=True),
            cfg.n_closed,
        ),
    ]
    if cfg.full:
        sw = Swimmer(RadialShape.mason_burdick(cfg.eps), cfg.mass, cfg.rho, solver="bie")
        out.append(("full Mason-Burdick (star Nyström)", sw, cfg.n_full))
    return out


def theorem_p0(pp: PrintedPaper, cfg: Settings) -> Claim:
    c = Claim(
        "theorem_p0",
        "Theorem control_3_p0: with p* = 0 the Mason-Burdick swimmer is controllable "
        "(Lie algebra rank 6)",
        "theorem control_3_p0",
        "",
    )
    c.evidence += _SCAN_HEAD
    ok = True
    for label, model, n in _models(cfg):
        lo, hi = _box(6, "zero")
        res = control.rank_scan(
            model, n, lo, hi, depth=1, impulse="zero", seed=cfg.seed, progress=False
        )
        ok &= set(res.histogram) == {pp.claimed_rank_p0}
        c.evidence.append(_scan_line(label, res))
        # the printed singular set s2 = s3 = 0
        lo[4:], hi[4:] = 0.0, 0.0
        res0 = control.rank_scan(
            model, max(n // 10, 10), lo, hi, depth=1, impulse="zero", seed=cfg.seed, progress=False
        )
        ok &= set(res0.histogram) == {pp.claimed_rank_p0}
        c.evidence.append(_scan_line(label + ", on s2 = s3 = 0", res0))
        # the circle where the derived closed form's first brackets degenerate (claim zero_set_p0)
        rad = np.sqrt(cfg.mass / (2 * np.pi * cfg.eps**2 * cfg.rho))
        ang = np.linspace(0, 2 * np.pi, 7)[:-1]
        for depth in (1, 2):
            ranks = {
                control.lie_rank(
                    model, np.r_[0.1, 0.2, 0.4, 0.5, rad * np.cos(a), rad * np.sin(a)], depth=depth
                ).rank
                for a in ang
            }
            if depth == 2:
                ok &= ranks == {pp.claimed_rank_p0}
            c.evidence.append(
                f"| {label}, on s2^2 + s3^2 = M / (2 pi eps^2 rho) | {len(ang)} | {depth} | "
                f"strong | ranks {sorted(ranks)} | | |"
            )
    c.verdict = verdict(ok)
    c.evidence.append("")
    c.evidence.append(
        "States uniform in d in [-1, 1]^2, theta in [-pi, pi], s in [-2, 2]^3 (eps = "
        f"{cfg.eps}, M = {cfg.mass}, rho = {cfg.rho})."
    )
    return c


def theorem_drift(pp: PrintedPaper, cfg: Settings) -> Claim:
    c = Claim(
        "theorem_drift",
        "Theorem control_3_drift: with p* != 0 the Lie algebra of g_1, g_2, g_3 "
        "has rank 9 (strong controllability) away from p1 = p2 = 0",
        "theorem control_3_drift",
        "",
    )
    c.evidence += _SCAN_HEAD
    ok, derived_ranks, explained = True, set(), ""
    printed_ranks: dict[str, set[int]] = {}
    for label, model, n in _models(cfg):
        lo, hi = _box(9, "free")
        for algebra in ("controls", "strong"):
            res = control.rank_scan(
                model,
                n,
                lo,
                hi,
                depth=2,
                impulse="free",
                algebra=algebra,
                seed=cfg.seed,
                progress=False,
            )
            c.evidence.append(_scan_line(label, res))
            if "printed" in label:
                printed_ranks[algebra] = set(res.histogram)
            else:
                ok &= set(res.histogram) == {pp.claimed_rank_p}
                derived_ranks |= set(res.histogram)
                if not explained and isinstance(res, control.ScanResult):
                    r = control.lie_rank(model, res.states[0], depth=2, impulse="free")
                    explained = r.explanation
    depth3 = _depth3_ranks(cfg)
    if depth3:
        c.evidence.append(
            f"| full Mason-Burdick (star Nyström), random states | 3 | 3 | strong | ranks "
            f"{sorted(depth3)} | | |"
        )
    c.verdict = verdict(ok)
    c.evidence.append("")
    c.evidence.append("Derived and full models: " + (explained or "full rank") + ".")
    if not ok:
        c.instead = (
            f"With the equations of motion the rank is {sorted(derived_ranks)} = 9 - 3 at every "
            "sampled state, for the Lie algebra of the g_i and for the strong accessibility "
            "algebra alike: the spatial impulse (P_x, P_y) and the angular impulse L are first "
            "integrals of every field (Ham_reconstr), so each motion stays on a 6-dimensional "
            "level set. On each level set the rank is full (6), so the swimmer is strongly "
            "accessible within it. Even the printed fields give Lie{g_i} rank "
            f"{sorted(printed_ranks.get('controls', set()))}, not 9; their strong accessibility "
            f"algebra has rank {sorted(printed_ranks.get('strong', set()))}, reached only through "
            "the printed drift and impulse rows that break the conservation laws."
        )
        if depth3:
            c.instead += (
                f" Brackets of depth 3 on the full model leave the rank at {sorted(depth3)}: the "
                "bound is the conservation laws, not the depth (the closed form, a truncation at "
                "eps^2, is not trusted at depth 3)."
            )
    return c


def _depth3_ranks(cfg: Settings) -> set[int]:
    """The strong accessibility rank at depth 3 of the full model (the closed form's
    truncation does not hold there: docs/paper-findings.md) at three random states with
    impulse; empty without the full model."""
    full = [m for label, m, _ in _models(cfg) if label.startswith("full")]
    if not full:
        return set()
    rng = np.random.default_rng(cfg.seed + 3)
    states = [np.r_[rng.uniform(-1, 1, 6), rng.uniform(-2, 2, 3)] for _ in range(3)]
    return {
        control.lie_rank(full[0], q, depth=3, impulse="free", algebra="strong").rank for q in states
    }


def singular_sets(pp: PrintedPaper, cfg: Settings) -> Claim:
    c = Claim(
        "singular_sets_drift",
        "With p* != 0 the rank drops only on s2 = 0, s3 = 0, p2 = 0, "
        "p2 = 2 pi p1 rho s2 s3 / M and p1 = p2 = 0",
        "proof of theorem control_3_drift",
        "",
    )
    rng = np.random.default_rng(cfg.seed)
    k = 2 * np.pi * cfg.rho / cfg.mass
    sets: dict[str, Callable[[np.ndarray], None]] = {
        "generic": lambda q: None,
        "s2 = 0": lambda q: q.__setitem__(7, 0.0),
        "s3 = 0": lambda q: q.__setitem__(8, 0.0),
        "p2 = 0": lambda q: q.__setitem__(4, 0.0),
        "p2 = 2 pi p1 rho s2 s3 / M": lambda q: q.__setitem__(4, k * q[3] * q[7] * q[8]),
        "p1 = p2 = 0": lambda q: q.__setitem__(slice(3, 5), 0.0),
    }
    models = [(label, m) for label, m, _ in _models(cfg)]
    head = " | ".join(f"{label}, {a}" for label, _ in models for a in ("controls", "strong"))
    c.evidence.append(f"| set | {head} |")
    c.evidence.append("|---|" + "---|" * (2 * len(models)))
    ranks: dict[str, list[int]] = {}
    for name, put in sets.items():
        row = []
        for _label, model in models:
            for algebra in ("controls", "strong"):
                got = set()
                for _ in range(3):
                    q = np.r_[rng.uniform(-1, 1, 6), rng.uniform(-2, 2, 3)]
                    put(q)
                    got.add(
                        control.lie_rank(model, q, depth=2, impulse="free", algebra=algebra).rank
                    )
                row.append(max(got))
        ranks[name] = row
        c.evidence.append(f"| {name} | " + " | ".join(str(r) for r in row) + " |")
    claimed = [n for n in sets if n not in ("generic", "p1 = p2 = 0")]
    ok = all(all(r < g for r, g in zip(ranks[n], ranks["generic"], strict=True)) for n in claimed)
    c.verdict = verdict(ok)
    c.evidence.append("")
    c.evidence.append(
        "Largest rank over three random states on each set (depth 2); 'controls' is the "
        "paper's algebra Lie{g_i}, 'strong' the strong accessibility algebra."
    )
    if not ok:
        c.instead = (
            "Only p1 = p2 = 0 lowers the rank (of the printed fields); the other sets are "
            "not singular for any of the models, and with the equations of motion the rank "
            "is 6 = dim - 3 everywhere, by conservation of the spatial impulse."
        )
    return c


def invariant_sets(pp: PrintedPaper, cfg: Settings) -> Claim:
    c = Claim(
        "invariant_sets",
        "The sets p1 = p2 = 0, p3 = const are invariant, and the system restricted "
        "to them is strongly controllable",
        "theorem control_3_drift",
        "",
    )
    rng = np.random.default_rng(cfg.seed)
    ok = True
    c.evidence.append(
        "| model | largest impulse rate on the set | rank on the set (depth 2, strong) |"
    )
    c.evidence.append("|---|---|---|")
    for label, model, _ in _models(cfg):
        worst, ranks = 0.0, set()
        for _ in range(5):
            q = np.r_[rng.uniform(-1, 1, 3), 0.0, 0.0, rng.uniform(0.2, 1), rng.uniform(-2, 2, 3)]
            f, g = control.vector_fields(model, q, "free")
            worst = max(worst, float(np.abs(np.c_[f, g][3:6]).max()))
            ranks.add(control.lie_rank(model, q, depth=2, impulse="free").rank)
        invariant = worst < 1e-12
        ok &= invariant and ("printed" in label or ranks == {6})
        c.evidence.append(f"| {label} | {worst:.1e} | {sorted(ranks)} |")
    c.verdict = verdict(ok)
    c.evidence.append("")
    c.evidence.append(
        "On the set the impulse is (0, 0, p3) and every field leaves it unchanged; the "
        "6-dimensional set (d, theta, s) is then spanned (rank 6) by the brackets."
    )
    return c


def general(cfg: Settings, impulse: str) -> Claim:
    free = impulse == "free"
    claimed = "m + 6" if free else "m + 3"
    c = Claim(
        f"general_{impulse}",
        f"General m > 3, p* {'!=' if free else '='} 0: the rank is {claimed}",
        "theorem control_general" if not free else "theorem for eq. control_eqp2_gen",
        "",
    )
    modes = [("cos", 2), ("cos", 3), ("sin", 3), ("cos", 4), ("sin", 4)]
    models: list[tuple[str, Any, int]] = [
        (
            "closed form, 5 modes",
            ClosedFormModel(cfg.mass, cfg.rho, cfg.eps, modes=modes),
            cfg.n_closed // 4,
        )
    ]
    if cfg.full:
        models.append(
            (
                "full radial, 5 modes (star Nyström)",
                Swimmer(RadialShape(modes, cfg.eps), cfg.mass, cfg.rho, solver="bie"),
                cfg.n_full // 2,
            )
        )
    c.evidence += _SCAN_HEAD
    ok, got = True, set()
    for label, model, n in models:
        m = model.n_params
        dim = m + (6 if free else 3)
        lo, hi = _box(dim, impulse)
        hi[-m:], lo[-m:] = 1.5, -1.5
        res = control.rank_scan(
            model, n, lo, hi, depth=2 if free else 1, impulse=impulse, seed=cfg.seed, progress=False
        )
        want = m + (6 if free else 3)
        ok &= set(res.histogram) == {want}
        got |= {r - m for r in res.histogram}
        c.evidence.append(_scan_line(label, res))
    c.verdict = verdict(ok)
    if not ok:
        c.instead = (
            f"The computed rank is m + {sorted(got)}: as for m = 3 the three components of the "
            "spatial impulse are conserved, so the rank is m + 3 = dim - 3."
        )
    return c


def scallop(cfg: Settings) -> Claim:
    c = Claim(
        "scallop",
        "Scallop theorem: one shape parameter and p* = 0 give no net motion",
        "remark Scallop Theorem",
        "",
    )
    models: list[tuple[str, Any]] = [
        ("closed form, mode cos 2", ClosedFormModel(cfg.mass, cfg.rho, cfg.eps, modes=[("cos", 2)]))
    ]
    if cfg.full:
        models.append(
            (
                "full radial cos 2 (star Nyström)",
                Swimmer(RadialShape([("cos", 2)], cfg.eps), cfg.mass, cfg.rho, solver="bie"),
            )
        )
    c.evidence.append("| model | Lie rank (depth 2) / dim | net motion of a reciprocal stroke |")
    c.evidence.append("|---|---|---|")
    ok = True
    gait = Fourier(2 * np.pi, [0.3], [[0.0], [0.4]], [[1.2], [0.0]])
    for label, model in models:
        r = control.lie_rank(model, np.r_[0.1, -0.2, 0.3, 0.5], depth=2, impulse="zero")
        net = np.abs(model.holonomy(gait)).max()
        ok &= r.rank == 1 and net < 1e-9
        c.evidence.append(f"| {label} | {r.rank} / {r.dim} | {net:.1e} |")
    c.verdict = verdict(ok)
    return c
