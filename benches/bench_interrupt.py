"""Reliability figures: how long Ctrl-C takes to stop each kind of long work.

Run:  python benches/bench_interrupt.py [--repeat 3]

Runs the cases of tests/test_core_interrupt.py in child interpreters, sends SIGINT 1.5 s into
the work (5 s for the later solve case) and prints a Markdown table of the time from the signal
to the child's exit (median and largest of ``--repeat`` runs). The test asserts a generous
bound; this prints the measured figures the README reports. (The fuzz suite's outcome counts
come from ``SWIMRS_FUZZ_TALLY=tally.json pytest tests/test_fuzz.py``.)
"""

from __future__ import annotations

import argparse
import importlib.util
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
spec = importlib.util.spec_from_file_location(
    "ti", HERE.parent / "tests" / "test_core_interrupt.py"
)
assert spec is not None and spec.loader is not None
ti = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ti)


def latency(case: str) -> float:
    p = subprocess.Popen([sys.executable, "-c", ti.SCRIPT, case], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None and p.stdout.readline().strip() == "ready"
    time.sleep(ti.DELAY.get(case, 1.5))
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    waited = time.perf_counter() - sent
    if p.returncode != 3:
        raise RuntimeError(f"{case}: exit {p.returncode}, output {out!r}")
    return waited


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print("| long work | Ctrl-C to exit, median | largest |")
    print("|---|---|---|")
    for case in ti.CASES:
        t = [latency(case) for _ in range(args.repeat)]
        print(f"| {case.replace('_', ' ')} | {statistics.median(t):.2f} s | {max(t):.2f} s |")


if __name__ == "__main__":
    main()
