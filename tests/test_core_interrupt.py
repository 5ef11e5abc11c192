"""Ctrl-C stops every kind of long work within a second, inside long items too.

Each case runs in a child interpreter that prints ``ready``, starts the work and exits 3 on
``KeyboardInterrupt``; the parent sends SIGINT after 1.5 s (5 s for the later solve) and
measures how long the child takes to stop. The long single items (two 45 s strokes of an
ensemble, a depth-7 bracket rank, one boundary solve at N = 8192, a callable gait) check the
cancellation flag inside the item.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

SCRIPT = r"""
import sys, numpy as np, swimrs
from swimrs import control, gaits, paper
what = sys.argv[1]
mb = swimrs.RadialShape.mason_burdick(0.1)
sw = swimrs.Swimmer(mb, n_boundary=128)
g = gaits.Circle((0, 1), 1.0, 2 * np.pi, 3)
print("ready", flush=True)
try:
    if what == "ensemble":
        # the rows are tabulated along the one stroke: each item is an integration only
        sw.simulate_many([g] * 400, 400 * np.pi, progress=False, t_eval=[400 * np.pi],
                         dense_output=False)
    elif what == "ensemble_two_long_items":
        long = 4e4 * np.pi  # 2e4 periods of the tabulated stroke
        swimrs.Swimmer(mb).simulate_many([g, g], long, progress=False, t_eval=[long],
                                         dense_output=False)
    elif what == "single":
        long = 4e4 * np.pi  # 2e4 periods of the tabulated stroke
        sw.simulate(g, long, progress=False, t_eval=[long], dense_output=False)
    elif what == "callable_gait":
        cf = swimrs.Swimmer(swimrs.ConformalShape(2))
        f = lambda t: ([0.1 * np.cos(t), 0.1 * np.sin(t), 0, 0],
                       [-0.1 * np.sin(t), 0.1 * np.cos(t), 0, 0])
        cf.simulate(f, 1e6, progress=False, t_eval=[1e6])
    elif what == "scan":
        lo, hi = -np.ones(9), np.ones(9)
        control.rank_scan(sw, 10**6, lo, hi, depth=2, impulse="free", progress=False)
    elif what == "scan_summary":
        lo, hi = -0.5 * np.ones(6), 0.5 * np.ones(6)
        control.rank_scan(paper.ClosedFormModel(), 10**10, lo, hi, depth=1, keep="summary",
                          progress=False)
    elif what == "lie_rank_depth_7":
        control.lie_rank(paper.ClosedFormModel(), np.full(9, 0.1), depth=7, impulse="free")
    elif what.startswith("one_solve_n_8192"):
        swimrs.Swimmer(mb, solver="bie", n_boundary=8192).mass_matrices([0.1, 0.2, 0.0])
    elif what == "derivative_batch":
        sw.connection_derivatives(np.zeros((20000, 3)), order=2, progress=False)
    else:
        sw.mass_matrices(np.zeros((200000, 3)), progress=False)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""

CASES = [
    "ensemble",
    "ensemble_two_long_items",
    "batch",
    "derivative_batch",
    "single",
    "callable_gait",
    "scan",
    "scan_summary",
    "lie_rank_depth_7",
    "one_solve_n_8192",
    "one_solve_n_8192_later",
]

#: seconds from ``ready`` to the signal; the later solve case is signalled in its LU or its
#: equilibrium density (how far it has got depends on the machine: every phase checks)
DELAY = {"one_solve_n_8192_later": 5.0}


#: the fast lane keeps one long call and one batch; each case costs a child and 1.5 s of work
FAST_CASES = {"single", "batch"}


@pytest.mark.parametrize(
    "what", [w if w in FAST_CASES else pytest.param(w, marks=pytest.mark.slow) for w in CASES]
)
def test_ctrl_c_stops_within_a_second(what):
    p = subprocess.Popen([sys.executable, "-c", SCRIPT, what], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(DELAY.get(what, 1.5))
    assert p.poll() is None, "the work ended before the signal: make it longer"
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    waited = time.perf_counter() - sent
    assert p.returncode == 3 and "interrupted" in out, (p.returncode, out)
    # generous on a noisy 2-core machine; the README reports the measured times
    assert waited < 1.0, waited
