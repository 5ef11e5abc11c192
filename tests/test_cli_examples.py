"""Every example a newcomer is pointed to runs: each CLI command with each example configuration
(examples/*.toml, the animate one included) and each gallery script (examples/plot_*.py), as
written, in a scratch folder. Their numbers are checked where they are computed (the CLI and
gallery tests of each module); here a failure is an example that no longer runs."""

from __future__ import annotations

import os
import runpy
import sys
from pathlib import Path

import pytest

from swimrs import cli

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: The command each example configuration is written for.
CONFIG_COMMAND = {
    "config.toml": "simulate",
    "scan.toml": "scan",
    "animate.toml": "animate",
    "optimize.toml": "optimize",
    "plan.toml": "plan",
}


def test_every_example_configuration_has_its_command():
    assert {p.name for p in EXAMPLES.glob("*.toml")} == set(CONFIG_COMMAND)
    assert set(CONFIG_COMMAND.values()) == set(cli.SCHEMAS)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CONFIG_COMMAND))
def test_each_example_configuration_runs_with_its_command(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # animate and scan write one file, the others a folder
    out = tmp_path / {"animate.toml": "swim.gif", "scan.toml": "scan.npz"}.get(name, "out")
    assert cli.main([CONFIG_COMMAND[name], str(EXAMPLES / name), "--out", str(out)]) == 0
    assert out.exists()
    if out.is_dir():
        assert any(out.iterdir())


@pytest.mark.slow
@pytest.mark.parametrize("script", sorted(p.name for p in EXAMPLES.glob("plot_*.py")))
def test_each_gallery_example_runs(script, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", [script])
    monkeypatch.setenv("MPLBACKEND", "Agg")
    try:
        runpy.run_path(os.fspath(EXAMPLES / script), run_name="__main__")
        # every example but the paper-claims table draws at least one figure
        assert plt.get_fignums() or script == "plot_09_paper_claims.py"
    finally:
        plt.close("all")
