"""The paper report: verdicts are computed, so changing a printed formula changes its verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import sympy as sp

from swimrs import cli, paper, printed, report
from swimrs.paper import eps
from swimrs.printed import MU, P, PrintedPaper, S, V

QUICK = report.Settings(n_closed=500, n_full=10)


def verdicts(pp: PrintedPaper, keys: list[str]) -> dict[str, str]:
    return {c.key: c.verdict for c in report.check_claims(pp, QUICK, only=keys)}


@pytest.mark.slow
def test_printed_formulas_get_the_verdicts_the_computation_gives():
    got = verdicts(PrintedPaper(), ["fields_p0", "fields_p", "brackets_p0", "brackets_p", "det_p0"])
    assert got == {
        "fields_p0": report.NOT_REPRODUCED,  # reference-circle translations
        "fields_p": report.NOT_REPRODUCED,  # three impulse rows contradict Ham_reconstr
        "brackets_p0": report.REPRODUCED,
        "brackets_p": report.NOT_REPRODUCED,
        "det_p0": report.REPRODUCED,  # up to the sign of the row order
    }


@pytest.mark.slow
def test_a_perturbed_bracket_or_determinant_is_caught():
    pp = PrintedPaper()
    b = dict(pp.brackets_p0)
    b["[g1,g2]"] = b["[g1,g2]"].copy()
    b["[g1,g2]"][2] = eps**4 * S[0] / 100  # a theta row the fields do not give
    det = pp.det_p0 * (1 + S[0] ** 2 / 7)
    got = verdicts(pp.with_(brackets_p0=b, det_p0=det), ["brackets_p0", "det_p0"])
    assert got == {"brackets_p0": report.NOT_REPRODUCED, "det_p0": report.NOT_REPRODUCED}


def test_corrected_fields_are_reproduced():
    pp = PrintedPaper()
    # the impulse rows Ham_reconstr implies
    fp = {k: v.copy() for k, v in pp.fields_p.items()}
    p1, p2, _ = P
    s1, s2, s3 = S
    fp["g1"][5] = eps**2 * (MU - 1) * (p1 * s3 - p2 * s2)
    fp["g3"][5] = -(eps**2) * p1 * s1
    drift = pp.drift_p.copy()
    drift[4] = -V[2] * p1
    # the translation rows of the centre of mass (the derived fields)
    derived = paper.ClosedFormModel().control_system("zero", symbolic=True).controls
    f0 = {
        k: sp.Matrix(list(derived[i][:3]) + [eps**2 * int(j == i) for j in range(3)])
        for i, k in enumerate(("g1", "g2", "g3"))
    }
    got = verdicts(pp.with_(fields_p=fp, drift_p=drift, fields_p0=f0), ["fields_p", "fields_p0"])
    assert got == {"fields_p": report.REPRODUCED, "fields_p0": report.REPRODUCED}


def test_rank_claims_follow_the_claimed_ranks():
    keys = ["theorem_drift", "theorem_p0"]
    base = verdicts(PrintedPaper(), keys)
    assert base == {"theorem_drift": report.NOT_REPRODUCED, "theorem_p0": report.REPRODUCED}
    # claim what the equations of motion give (9 - 3 conserved impulses) and it holds; claim
    # rank 5 for p* = 0 and it fails
    got = verdicts(PrintedPaper().with_(claimed_rank_p=6, claimed_rank_p0=5), keys)
    assert got == {"theorem_drift": report.REPRODUCED, "theorem_p0": report.NOT_REPRODUCED}


@pytest.mark.slow
def test_zero_set_and_drift_determinant_claims_are_decided():
    claims = {
        c.key: c for c in report.check_claims(settings=QUICK, only=["zero_set_p0", "det_drift"])
    }
    z = claims["zero_set_p0"]
    assert z.verdict == report.NOT_REPRODUCED
    # on each real circle the first brackets lose a direction and the second restore it
    assert "5 / 6" in "\n".join(z.evidence)
    assert claims["det_drift"].verdict == report.NOT_REPRODUCED
    assert "exactly zero" in claims["det_drift"].instead


@pytest.mark.slow
def test_paper_report_command_writes_markdown(tmp_path, capsys):
    out = tmp_path / "report.md"
    assert cli.main(["paper-report", "--quick", "--out", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("# Zoppello & Cardin")
    assert text.count("\n## ") == 14
    assert "**not reproduced**" in text and "**reproduced**" in text
    assert "reproduced" in capsys.readouterr().out
    # the committed copy in docs/ has the verdicts the code computes
    committed = (Path(__file__).parent.parent / "docs" / "paper-report.md").read_text()

    def table(t: str) -> list[str]:
        return [ln for ln in t.splitlines() if ln.startswith("| ") and "**" in ln]

    assert table(committed) == table(text)


def test_committed_report_has_the_verdicts_of_the_quick_claims(tmp_path):
    # the fast lane's check of docs/paper-report.md: eight quick claims (about 2 s in all)
    keys = ["fields_p", "brackets_p0", "theorem_p0", "det_drift", "theorem_drift"]
    keys += ["singular_sets_drift", "invariant_sets", "scallop"]
    out = tmp_path / "report.md"
    text = report.paper_report(str(out), QUICK, only=keys)
    assert out.read_text() == text and text.count("\n## ") == len(keys)
    committed = (Path(__file__).parent.parent / "docs" / "paper-report.md").read_text()

    def verdict_table(t: str) -> list[str]:
        return t.split("|---|---|---|\n")[1].split("\n\n")[0].splitlines()

    rows = verdict_table(text)
    assert len(rows) == len(keys)
    assert [r for r in verdict_table(committed) if r in rows] == rows


def test_scan_command_writes_npz_and_json(tmp_path):
    cfg = tmp_path / "scan.toml"
    cfg.write_text(
        '[model]\nkind = "closed_form"\n[scan]\nn = 300\nimpulse = "free"\ndepth = 2\n'
        f'[output]\nfile = "{tmp_path / "out" / "scan.npz"}"\n'
    )
    assert cli.main(["scan", str(cfg)]) == 0
    summary = json.loads((tmp_path / "out" / "scan.json").read_text())
    assert summary["rank_histogram"] == {"6": 300}
    assert summary["dim"] == 9
    assert cli.main(["scan", str(tmp_path / "missing.toml")]) == 2


def test_printed_module_keeps_mu_symbolic():
    assert MU in printed.PrintedPaper().det_p0.free_symbols


def test_the_drift_theorem_gains_the_full_models_depth_3_rank():
    # the closed form is a truncation at eps^2 that does not hold at depth 3
    # (docs/paper-findings.md); the full model's depth-3 brackets still give 9 - 3
    (c,) = report.check_claims(settings=QUICK, only=["theorem_drift"])
    rows = [r for r in c.evidence if "random states | 3 | 3 | strong" in r]
    assert len(rows) == 1 and "ranks [6]" in rows[0], c.evidence
    assert "depth 3 on the full model leave the rank at [6]" in c.instead
