"""Ctrl-C stops long ensembles, batches, simulations and rank scans within a second."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

SCRIPT = r"""
import sys, numpy as np, swimrs
from swimrs import gaits
sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), n_boundary=128)
g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
print("ready", flush=True)
try:
    if sys.argv[1] == "ensemble":
        sw.simulate_many([g] * 400, 2 * np.pi, progress=False)
    elif sys.argv[1] == "single":
        sw.simulate(g, 400 * np.pi, progress=False)
    elif sys.argv[1] == "scan":
        from swimrs import control
        lo, hi = -np.ones(9), np.ones(9)
        control.rank_scan(sw, 10**6, lo, hi, depth=2, impulse="free", progress=False)
    else:
        sw.mass_matrices(np.zeros((200000, 3)), progress=False)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


@pytest.mark.parametrize("what", ["ensemble", "batch", "single", "scan"])
def test_ctrl_c_stops_within_a_second(what):
    p = subprocess.Popen([sys.executable, "-c", SCRIPT, what], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    waited = time.perf_counter() - sent
    assert p.returncode == 3 and "interrupted" in out
    assert waited < 1.0, waited
