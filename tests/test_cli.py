"""The command line: ``swimrs demo`` and ``swimrs simulate``."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swimrs
from swimrs import gaits
from swimrs.cli import DEMO_CONFIG, main, run_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "config.toml"


def _block(text: str, name: str, start: int) -> np.ndarray:
    i = text.index(name, start)
    lines = text[i:].splitlines()[:3]
    nums = [[float(v) for v in re.findall(r"-?\d\.\d+e[+-]\d+", ln)] for ln in lines]
    return np.array([r for r in nums if r])


@pytest.mark.slow
def test_demo_prints_tables_and_writes_figures(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(DEMO_CONFIG["eps"]))
    for s in DEMO_CONFIG["shapes"]:
        at = out.index(f"s = {s}")
        mr, n, _ = sw.mass_matrices(s)
        np.testing.assert_allclose(_block(out, "M_r", at), mr, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(_block(out, "N  ", at), n, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(_block(out, "A  ", at), sw.connection(s), rtol=1e-6, atol=1e-12)
    # the net-motion table: the full model's (s1, s2) stroke with p = 0
    row = re.search(r"s1-s2\s+\(0\.0, 0\.0, 0\.0\)\s+full\s+(\S+)\s+(\S+)\s+(\S+)", out)
    net = sw.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi).net_motion()[0]
    np.testing.assert_allclose([float(v) for v in row.groups()], net, rtol=1e-5, atol=1e-15)
    import matplotlib.image as mpimg

    pngs = sorted(tmp_path.glob("*.png"))
    assert len(pngs) >= 6
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
        img = mpimg.imread(p)
        assert img.shape[0] > 200 and img.shape[1] > 200 and img[..., :3].std() > 0.05


def test_simulate_round_trips_the_example_config(tmp_path):
    tr = run_config(str(EXAMPLE), str(tmp_path))
    back = swimrs.Trajectory.load(tmp_path / "trajectory.npz")
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
    direct = sw.simulate(g, 4 * np.pi, impulse=(0.2, 0.0, 0.0), rtol=1e-10)
    np.testing.assert_array_equal(back.state, direct.state)
    np.testing.assert_array_equal(tr.state, direct.state)
    for f in ("trajectory.csv", "path.png", "invariants.png"):
        assert (tmp_path / f).stat().st_size > 1000


def test_bad_config_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[gait]\ntype = "spiral"\n')
    assert main(["simulate", str(bad), "--out", str(tmp_path)]) == 2
    assert 'gait.type = "spiral" must be one of "circle"' in capsys.readouterr().err
    assert main(["simulate", str(tmp_path / "missing.toml")]) == 2


def test_console_script_and_module_entry_points(tmp_path):
    exe = shutil.which("swimrs")
    cmds = [[sys.executable, "-m", "swimrs", "--version"]] + ([[exe, "--version"]] if exe else [])
    for cmd in cmds:
        r = subprocess.run(cmd, capture_output=True, text=True, check=True)
        assert r.stdout.startswith("swimrs ")
    r = subprocess.run([sys.executable, "-m", "swimrs", "nonsense"], capture_output=True)
    assert r.returncode == 2


def test_every_example_config_the_docs_name_exists_and_validates():
    """Each ``swimrs <command> examples/<file>.toml`` in the README, and each example a
    command's help names, is a file that the command's schema accepts (``swimrs animate
    examples/config.toml`` was refused: there was no animate example)."""
    import re
    from pathlib import Path

    from swimrs import cli

    root = Path(__file__).resolve().parents[1]
    named = set(re.findall(r"swimrs (\w+) (examples/\w+\.toml)", (root / "README.md").read_text()))
    for command, schema in cli.SCHEMAS.items():
        named |= {(command, f) for f in re.findall(r"examples/\w+\.toml", schema.help)}
    assert ("animate", "examples/animate.toml") in named, named
    for command, rel in sorted(named):
        assert (root / rel).is_file(), rel
        cli.SCHEMAS[command].load(root / rel)
    # every command that reads a configuration has its example
    assert {c for c, _ in named} == set(cli.SCHEMAS), named


def test_the_animate_example_runs(tmp_path):
    from pathlib import Path

    from swimrs import cli

    root = Path(__file__).resolve().parents[1]
    text = (root / "examples" / "animate.toml").read_text().replace("frames = 40", "frames = 2")
    cfg = tmp_path / "a.toml"
    cfg.write_text(text.replace('fluid = "pressure"', 'fluid = "none"'))
    assert cli.main(["animate", str(cfg), "--out", str(tmp_path / "a.gif")]) == 0
    assert (tmp_path / "a.gif").stat().st_size > 0
