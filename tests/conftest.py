"""Shared helpers for the test suite."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, settings

import swimrs

#: Hypothesis profiles of the fuzz suite (tests/test_fuzz.py), chosen
#: with ``SWIMRS_FUZZ_PROFILE``: "ci" (default; fixed seed, a quick run) or "thorough". Tests that
#: set their own ``max_examples`` keep it; the fuzz suite scales its counts from the profile's.
settings.register_profile(
    "ci",
    max_examples=10,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    phases=[Phase.explicit, Phase.generate],  # no shrinking: failures print as found
    print_blob=True,
)
settings.register_profile(
    "thorough",
    max_examples=400,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    print_blob=True,
)
settings.load_profile(os.environ.get("SWIMRS_FUZZ_PROFILE", "ci"))
if os.environ.get("SWIMRS_FUZZ_EXAMPLES"):
    # the loaded profile with another base count (the README's reliability run uses 80)
    settings.register_profile(
        "custom", settings.default, max_examples=int(os.environ["SWIMRS_FUZZ_EXAMPLES"])
    )
    settings.load_profile("custom")


def ellipse(a: float, b: float, n: int, center: complex = 0.0) -> np.ndarray:
    """``n`` equispaced samples of the ellipse with semi-axes ``a`` (x), ``b`` (y)."""
    t = 2 * np.pi * np.arange(n) / n
    return a * np.cos(t) + 1j * b * np.sin(t) + center


def ellipse_added_mass(a: float, b: float, rho: float = 1.0) -> np.ndarray:
    """Closed-form added masses ``(m_x, m_y, m_theta)`` of an ellipse (Lamb, §72)."""
    return rho * np.pi * np.array([b * b, a * a, (a * a - b * b) ** 2 / 8])


def random_conformal(rng: np.random.Generator, m: int, t_max: float = 0.8) -> np.ndarray:
    """A random admissible ``s`` of the conformal family, T-norm at most ``t_max``."""
    c = rng.normal(size=m) + 1j * rng.normal(size=m)
    k = np.arange(1, m + 1)
    c *= t_max * rng.uniform(0.2, 1.0) / np.sum(k * np.abs(c))
    s = np.empty(2 * m)
    s[0::2], s[1::2] = c.real, c.imag
    return s


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture
def mason_burdick() -> swimrs.Swimmer:
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), mass=1.0, fluid_density=1.0)


# --- requests in a child interpreter: absurd sizes and extreme integers ------------------------
#
# Requests of absurd size (``test_absurd_request_is_refused`` in each module's file) and extreme
# integers (``test_extreme_integers``) run in a child interpreter under a 4 GiB address-space
# limit (so that a real over-allocation fails at once instead of swapping) and a 60 s timeout:
# an abort (SIGABRT on "memory allocation of ... bytes failed", a panic across the FFI boundary)
# or a segfault gives a negative return code instead of killing the test run.

MEMORY_LIMIT = 4 << 30
TIMEOUT = 60.0

CHILD = """
import sys
import numpy as np
import swimrs
from swimrs import control, gaits, paper

try:
{body}
except swimrs.SwimrsError as e:
    print(f"refused: {{type(e).__name__}}: {{str(e)[:300]}}")
    sys.exit(0)
except BaseException as e:
    print(f"not a swimrs error: {{type(e).__name__}}: {{str(e)[:300]}}")
    sys.exit(1)
print("accepted: the request returned")
sys.exit({returned})
"""


def limit_memory(limit: int = MEMORY_LIMIT) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def run_child(
    body: str, limit: int = MEMORY_LIMIT, returned: int = 1, timeout: float = TIMEOUT
) -> subprocess.CompletedProcess[str]:
    """Run ``body`` (statements) in a child interpreter under the address-space ``limit`` and
    ``timeout``.

    The child exits 0 when the request raises :class:`swimrs.SwimrsError`, 1 when it raises
    anything else, and ``returned`` when it returns."""
    code = CHILD.format(
        body=textwrap.indent(textwrap.dedent(body).strip(), "    "), returned=returned
    )
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=lambda: limit_memory(limit),
    )


def assert_refused(body: str) -> None:
    """The request ``body`` is refused with a swimrs error: no abort, no answer, no hang."""
    try:
        res = run_child(body)
    except subprocess.TimeoutExpired:
        pytest.fail(f"no answer within {TIMEOUT} s (the request was not refused up front)")
    tail = (res.stdout + res.stderr)[-1500:]
    assert res.returncode >= 0, f"the child died with signal {-res.returncode}:\n{tail}"
    assert res.returncode == 0, f"exit {res.returncode}, not refused with a SwimrsError:\n{tail}"
    assert "refused:" in res.stdout


def absurd_params(requests: dict[str, str]) -> list[object]:
    """The request names, ``slow`` where the child builds the closed-form model (about 3 s
    each, most of it sympy)."""
    return [
        pytest.param(n, marks=pytest.mark.slow) if "ClosedFormModel" in body else n
        for n, body in requests.items()
    ]


#: Extreme integers: ``0, -1, 2**31, 2**63 - 1, 2**64`` each reach a count, a size, an index, an
#: order or a seed (each module's ``EXTREME_CASES``: argument -> one call with the integer ``v``
#: in its place). Only a result, a :class:`swimrs.SwimrsError` or a ``TypeError`` naming the
#: argument may come out. Each argument's sweep runs in a child interpreter under the memory
#: limit, each value with a 5 s alarm: a value neither refused nor done by then counts as a
#: failure (work of that size must be refused up front). An abort or a segfault of the child
#: fails the value it was running.
EXTREME = [0, -1, 2**31, 2**63 - 1, 2**64]
ALARM = 5.0
#: the outcomes a value may have
ALLOWED = {"ok", "swimrs", "typeerror"}
#: integers that reach a size or an index, range-checked in Python (tests of the huge integers)
BIG = [2**63, 2**64, -(2**63) - 1]

EXTREME_SETUP = """
import json, signal, sys
import numpy as np
import swimrs
from swimrs import control, gaits, geometry

class Alarm(BaseException):
    pass

def _alarm(*_):
    raise Alarm()

signal.signal(signal.SIGALRM, _alarm)
C1 = swimrs.ConformalShape(1)
SW = swimrs.Swimmer(C1)
MB = swimrs.RadialShape.mason_burdick(0.1)
SW_MB = swimrs.Swimmer(MB)
CIRCLE = np.exp(2j * np.pi * np.arange(32) / 32)
G = gaits.Circle((0, 1), 0.1, 2 * np.pi, 2)
Q = np.zeros(5)
SCAN = control.rank_scan(SW, 20, -0.1 * np.ones(5), 0.1 * np.ones(5), depth=1, progress=False)
"""

EXTREME_LOOP = """
for v in {values!r}:
    signal.setitimer(signal.ITIMER_REAL, {alarm})
    try:
        try:
{call}
            out = "ok"
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    except swimrs.SwimrsError as e:
        out = "swimrs"
    except TypeError as e:
        out = "typeerror" if {arg!r} in str(e) else f"TypeError: {{str(e)[:200]}}"
    except Alarm:
        out = "not refused within {alarm} s"
    except BaseException as e:
        out = f"{{type(e).__name__}}: {{str(e)[:200]}}"
    print(json.dumps({{"value": str(v), "outcome": out}}), flush=True)
"""


def _extreme_script(call: str, arg: str) -> str:
    call = textwrap.indent(call, " " * 12)
    return EXTREME_SETUP + EXTREME_LOOP.format(values=EXTREME, alarm=ALARM, call=call, arg=arg)


def _extreme_sweep(call_arg: tuple[str, str]) -> dict[str, str]:
    """Outcome per value; values after a crash of the child report the crash."""
    try:
        res = subprocess.run(
            [sys.executable, "-c", _extreme_script(*call_arg)],
            capture_output=True,
            text=True,
            timeout=TIMEOUT,
            preexec_fn=limit_memory,
        )
        lines, rc, err = res.stdout.splitlines(), res.returncode, res.stderr
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        lines, rc, err = out.splitlines(), None, "timeout"
    got = {}
    for line in lines:
        if line.startswith("{"):
            d = json.loads(line)
            got[d["value"]] = d["outcome"]
    for v in EXTREME:
        if str(v) not in got:
            got[str(v)] = f"child ended (return code {rc}) here: {err.strip()[-300:]}"
            break
    return got


def extreme_params(cases: dict[str, str], fast: set[str]) -> list[object]:
    """The case names, ``slow`` unless in ``fast`` (the fast lane's cases)."""
    return [c if c in fast else pytest.param(c, marks=pytest.mark.slow) for c in cases]


@pytest.fixture(scope="session")
def extreme_sweeps(request: pytest.FixtureRequest) -> dict[str, dict[str, str]]:
    """The sweeps of every ``test_extreme_integers`` case this run selected, over all the
    modules' files, three children at a time. The TypeError of a case must name the last word
    of the case's name (or the module's ``EXTREME_ARG[case]``)."""
    chosen = {}
    for it in request.session.items:
        if isinstance(it, pytest.Function) and it.originalname == "test_extreme_integers":
            case = it.callspec.params["case"]
            arg = getattr(it.module, "EXTREME_ARG", {}).get(case)
            chosen[case] = (it.module.EXTREME_CASES[case], arg or case.split()[-1].split(".")[-1])
    with ThreadPoolExecutor(max_workers=3) as pool:
        return dict(zip(chosen, pool.map(_extreme_sweep, chosen.values()), strict=True))
