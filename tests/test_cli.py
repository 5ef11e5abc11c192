"""The command line: ``swimrs demo`` prints what the library computes."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys

import numpy as np

import swimrs
from swimrs.cli import DEMO_CONFIG, main


def _block(text: str, name: str, start: int) -> np.ndarray:
    i = text.index(name, start)
    lines = text[i:].splitlines()[:3]
    nums = [[float(v) for v in re.findall(r"-?\d\.\d+e[+-]\d+", ln)] for ln in lines]
    return np.array([r for r in nums if r])


def test_demo_prints_the_mass_matrices_and_connection(capsys):
    assert main(["demo"]) == 0
    out = capsys.readouterr().out
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(DEMO_CONFIG["eps"]))
    for s in DEMO_CONFIG["shapes"]:
        at = out.index(f"s = {s}")
        mr, n, _ = sw.mass_matrices(s)
        np.testing.assert_allclose(_block(out, "M_r", at), mr, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(_block(out, "N  ", at), n, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(_block(out, "A  ", at), sw.connection(s), rtol=1e-6, atol=1e-12)


def test_console_script_and_module_entry_points():
    exe = shutil.which("swimrs")
    cmds = [[sys.executable, "-m", "swimrs", "demo"]] + ([[exe, "demo"]] if exe else [])
    for cmd in cmds:
        r = subprocess.run(cmd, capture_output=True, text=True, check=True)
        assert "Mason-Burdick swimmer" in r.stdout and r.stdout.count("M_r =") == 4
    r = subprocess.run([sys.executable, "-m", "swimrs", "nonsense"], capture_output=True)
    assert r.returncode == 2
