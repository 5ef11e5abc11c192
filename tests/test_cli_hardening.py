"""Hostile configurations for every command: one line ``swimrs: error: ...`` naming the key,
exit status 2, and no output left behind."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swimrs.paper.report
from swimrs import cli, report
from swimrs._schema import REQUIRED, Choice, ConfigError, Float, Int, Numbers, Table, Text

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

SIM = "[swimmer]\n[gait]\n[simulation]\nt_end = 0.1\n"
SCAN = "[model]\n[scan]\nn = 10\n"

# (command, configuration, words the error must contain)
BAD = [
    # missing keys and tables
    ("simulate", '[swimmer]\n[gait]\ntype = "ellipse"\n', ["missing key gait.radii"]),
    ("simulate", '[swimmer]\n[gait]\ntype = "fourier"\nmean = [0, 0, 0]\n', ["gait.cos"]),
    ("simulate", "[gait]\n", ["missing table [swimmer]"]),
    ("simulate", "[swimmer]\nmason_burdick = false\n[gait]\n", ["swimmer.modes"]),
    ("scan", "[model]\n", ["missing table [scan]"]),
    # typos: did you mean
    ("simulate", "[swimmer]\n[gait]\nradiuss = 2\n", ["gait.radiuss", "did you mean gait.radius"]),
    ("simulate", "[swimmer]\n[gait]\n[simulaton]\n", ["did you mean simulation"]),
    ("simulate", "[swimmer]\nepss = 0.1\n[gait]\n", ["did you mean swimmer.eps"]),
    ("scan", "[model]\n[scan]\ndepht = 2\n", ["did you mean scan.depth"]),
    ("scan", '[model]\nknd = "closed_form"\n[scan]\n', ["did you mean model.kind"]),
    # a key of another variant
    ("simulate", '[swimmer]\n[gait]\ntype = "fourier"\nradius = 1\n', ["gait.radius", "fourier"]),
    ("simulate", '[swimmer]\nfamily = "conformal"\neps = 0.2\n[gait]\n', ["swimmer.eps"]),
    # a table where a value belongs, and the reverse
    ("simulate", "[swimmer]\n[gait]\nradius = {a = 1}\n", ["gait.radius", "not a table"]),
    ("simulate", "[swimmer]\n[gait]\n[simulation]\nimpulse = {p1 = 1}\n", ["simulation.impulse"]),
    ("simulate", "swimmer = 1\n[gait]\n", ["swimmer must be a table"]),
    ("scan", "[model]\n[scan]\nn = {x = 1}\n", ["scan.n", "not a table"]),
    # wrong scalar types
    ("simulate", '[swimmer]\n[gait]\nradius = "x"\n', ['gait.radius = "x" must be a number']),
    ("simulate", "[swimmer]\n[gait]\nradius = true\n", ["gait.radius = true"]),
    ("simulate", "[swimmer]\nmason_burdick = 1\n[gait]\n", ["swimmer.mason_burdick"]),
    ("scan", "[model]\n[scan]\ndepth = 1.5\n", ["scan.depth", "integer"]),
    # strings in numeric arrays, ragged and mis-shaped arrays
    ("simulate", '[swimmer]\n[gait]\nplane = [0, "x"]\n', ["gait.plane[1]"]),
    ("simulate", '[swimmer]\n[gait]\n[simulation]\npose = [0, 0, "a"]\n', ["simulation.pose[2]"]),
    ("simulate", "[swimmer]\n[gait]\n[simulation]\nimpulse = [1, 2]\n", ["simulation.impulse"]),
    (
        "simulate",
        '[swimmer]\n[gait]\ntype = "fourier"\nmean = [0, 0, 0]\ncos = [[1, 0, 0], [1]]\n'
        "sin = [[0, 1, 0], [0, 0, 0]]\n",
        ["gait.cos", "equal lengths"],
    ),
    ("simulate", '[swimmer]\nmodes = [["cos", "two"]]\n[gait]\n', ["swimmer.modes[0][1]"]),
    ("scan", '[model]\n[scan]\nlow = [0, "a", 0, 0, 0, 0]\n', ["scan.low[1]"]),
    ("scan", "[model]\n[scan]\nlow = [0, 0, 0]\n", ["scan.low", "6"]),
    ("scan", "[model]\n[scan]\nlow = [2, 0, 0, 0, 0, 0]\n", ["scan.low[0]", "scan.high[0]"]),
    # absurd sizes and non-finite values
    ("simulate", "[swimmer]\n[gait]\n[simulation]\nt_end = 1e300\n", ["simulation.t_end"]),
    ("simulate", "[swimmer]\n[gait]\n[simulation]\nt_end = nan\n", ["simulation.t_end"]),
    ("simulate", "[swimmer]\n[gait]\nradius = inf\n", ["gait.radius", "finite"]),
    ("simulate", "[swimmer]\n[gait]\nradius = " + "9" * 400 + "\n", ["gait.radius"]),
    (
        "simulate",
        '[swimmer]\nfamily = "conformal"\nm = 100000000000000000000\n[gait]\n',
        ["swimmer.m", "1..64"],
    ),
    ("scan", "[model]\n[scan]\nn = 100000000000000000000\n", ["scan.n"]),
    ("scan", "[model]\n[scan]\ntol = 1e300\n", ["scan.tol"]),
    # negative counts and indices
    ("simulate", '[swimmer]\nfamily = "conformal"\nm = -3\n[gait]\n', ["swimmer.m = -3"]),
    ("simulate", '[swimmer]\nmodes = [["cos", -1]]\n[gait]\n', ["swimmer.modes[0][1]"]),
    ("simulate", "[swimmer]\n[gait]\nplane = [-1, 0]\n", ["gait.plane[0]"]),
    ("simulate", "[swimmer]\n[gait]\nplane = [0, 7]\n", ["gait.plane", "0..2"]),
    ("scan", "[model]\n[scan]\nn = -5\n", ["scan.n = -5"]),
    ("scan", "[model]\n[scan]\nn = 0\n", ["scan.n = 0"]),
    ("scan", "[model]\n[scan]\nseed = -1\n", ["scan.seed"]),
    ("scan", "[model]\n[scan]\ndepth = 0\n", ["scan.depth"]),
    # out-of-range values
    ("simulate", "[swimmer]\n[gait]\n[simulation]\natol = 0\n", ["simulation.atol"]),
    ("simulate", "[swimmer]\nmass = -1\n[gait]\n", ["swimmer.mass"]),
    # wrong enum strings
    ("simulate", '[swimmer]\n[gait]\ntype = "spiral"\n', ['gait.type = "spiral"']),
    ("simulate", '[swimmer]\n[gait]\n[simulation]\nmethod = "euler"\n', ["simulation.method"]),
    ("simulate", '[swimmer]\nfamily = "radiall"\n[gait]\n', ['did you mean "radial"']),
    ("simulate", "[swimmer]\nsolver = 3\n[gait]\n", ["swimmer.solver = 3"]),
    ("scan", '[model]\nkind = "closed"\n[scan]\n', ["model.kind"]),
    ("scan", '[model]\n[scan]\nimpulse = "fre"\n', ['did you mean "free"']),
    ("scan", '[model]\n[scan]\nalgebra = "weak"\n', ["scan.algebra"]),
    # combinations
    ("scan", "[model]\nprinted = true\n[scan]\n", ["model.printed"]),
    (
        "scan",
        '[model]\nkind = "closed_form"\n[swimmer]\nfamily = "conformal"\n[scan]\n',
        ["family"],
    ),
    ("scan", '[model]\nkind = "closed_form"\n[swimmer]\nsolver = "bie"\n[scan]\n', ["solver"]),
    ("simulate", '[swimmer]\nmodes = [["cos", 2]]\nmason_burdick = true\n[gait]\n', ["modes"]),
    ("simulate", "[swimmer]\n[gait]\n[output]\ndir = 3\n", ["output.dir"]),
    # not a configuration at all
    ("simulate", "", ["is empty"]),
    ("scan", "\n# nothing\n", ["is empty"]),
    ("simulate", "[swimmer\n", ["not valid TOML"]),
    ("scan", "n = = 3\n", ["not valid TOML"]),
    ("simulate", b"\xff\xfe[gait]", ["cannot read"]),
]


def _run(capsys, argv: list[str]) -> tuple[int, str]:
    code = cli.main(argv)
    err = capsys.readouterr().err
    return code, err


def _assert_one_error(err: str, words: list[str]) -> None:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("swimrs: error: "), err
    for w in words:
        assert w in lines[0], (w, lines[0])


@pytest.mark.parametrize(("command", "text", "words"), BAD)
def test_bad_config_is_one_line_exit_2_and_leaves_nothing(tmp_path, capsys, command, text, words):
    cfg = tmp_path / "bad.toml"
    if isinstance(text, bytes):
        cfg.write_bytes(text)
    else:
        cfg.write_text(text)
    out = tmp_path / "out" / ("run" if command == "simulate" else "scan.npz")
    code, err = _run(capsys, [command, str(cfg), "--out", str(out)])
    assert code == 2
    _assert_one_error(err, words)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", ["simulate", "scan"])
def test_missing_file(tmp_path, capsys, command):
    code, err = _run(capsys, [command, str(tmp_path / "nope.toml")])
    assert code == 2
    _assert_one_error(err, ["cannot read", "nope.toml"])


@pytest.mark.parametrize("command", ["simulate", "scan"])
def test_the_config_output_folder_is_not_created_either(tmp_path, capsys, command):
    key = "dir" if command == "simulate" else "file"
    target = tmp_path / "made" / ("run" if command == "simulate" else "s.npz")
    cfg = tmp_path / "bad.toml"
    cfg.write_text(f'[output]\n{key} = "{target}"\n[model]\n[swimmer]\n[gait]\n[scan]\nnn = 3\n')
    code, err = _run(capsys, [command, str(cfg)])
    assert code == 2 and err.startswith("swimrs: error:")
    assert not (tmp_path / "made").exists()


def test_a_library_error_during_the_run_is_one_line_and_leaves_nothing(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[swimmer]\n[gait]\nradius = 100.0\n")  # min F < 0 at t = 0
    code, err = _run(capsys, ["simulate", str(cfg), "--out", str(tmp_path / "out")])
    assert code == 2
    _assert_one_error(err, ["admissible"])
    assert not (tmp_path / "out").exists()


@pytest.fixture
def no_figures(monkeypatch):
    """Figures are another test's subject (test_cli.py); here they would cost a second."""
    from swimrs import plotting

    monkeypatch.setattr(plotting, "plot_path", lambda *a, **k: None)
    monkeypatch.setattr(plotting, "plot_invariants", lambda *a, **k: None)
    monkeypatch.setattr(cli.output, "savefig", lambda fig, path: path.write_bytes(b"png"))
    return plotting


def test_a_failure_while_writing_removes_what_the_run_created(tmp_path, capsys, no_figures):
    def broken(*a, **k):
        raise OSError(28, "No space left on device")

    no_figures.plot_invariants = broken
    cfg = tmp_path / "c.toml"
    cfg.write_text(SIM)
    new = tmp_path / "a" / "b"
    code, err = _run(capsys, ["simulate", str(cfg), "--out", str(new)])
    assert code == 2
    _assert_one_error(err, ["No space left on device"])
    assert not (tmp_path / "a").exists()
    # an existing folder stays, with what was in it; only this run's files go
    old = tmp_path / "old"
    old.mkdir()
    (old / "keep.txt").write_text("mine")
    code, err = _run(capsys, ["simulate", str(cfg), "--out", str(old)])
    assert code == 2
    assert sorted(p.name for p in old.iterdir()) == ["keep.txt"]


def test_ctrl_c_while_writing_exits_130_and_removes_the_output(tmp_path, capsys, no_figures):
    def interrupted(*a, **k):
        raise KeyboardInterrupt

    no_figures.plot_path = interrupted
    cfg = tmp_path / "c.toml"
    cfg.write_text(SIM)
    code, err = _run(capsys, ["simulate", str(cfg), "--out", str(tmp_path / "out")])
    assert code == 130 and err == "swimrs: interrupted\n"
    assert not (tmp_path / "out").exists()


def test_an_output_path_blocked_by_a_file_is_refused_before_the_run(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text(SIM)
    (tmp_path / "f").write_text("")
    code, err = _run(capsys, ["simulate", str(cfg), "--out", str(tmp_path / "f" / "out")])
    assert code == 2
    _assert_one_error(err, ["is a file"])


def test_simulate_and_scan_still_run(tmp_path, capsys, no_figures):
    cfg = tmp_path / "c.toml"
    cfg.write_text(SIM)
    assert cli.main(["simulate", str(cfg), "--out", str(tmp_path / "sim")]) == 0
    assert (tmp_path / "sim" / "trajectory.npz").exists()
    cfg.write_text(SCAN)
    assert cli.main(["scan", str(cfg), "--out", str(tmp_path / "scan" / "s.npz")]) == 0
    summary = json.loads((tmp_path / "scan" / "s.json").read_text())
    assert summary["n"] == 10
    assert capsys.readouterr().err == ""


def test_closed_form_scan_gets_the_configured_constants(tmp_path, capsys, monkeypatch):
    import swimrs
    from swimrs import control, paper

    seen, scanned = [], []
    real_scan = control.rank_scan

    class Model:  # the real closed form derives with sympy: 3 s
        def __init__(self, mass, rho, eps, modes, printed=False):
            seen.append((mass, rho, eps, list(modes), printed))
            self.stand_in = swimrs.Swimmer(swimrs.RadialShape(list(modes), eps), mass, rho)
            self.n_params = len(modes)

    def scan(model, n, low, high, **kw):
        scanned.append((n, list(low), list(high), kw))
        return real_scan(model.stand_in, n, low, high, **kw)

    monkeypatch.setattr(paper, "ClosedFormModel", Model)
    monkeypatch.setattr(control, "rank_scan", scan)
    cfg = tmp_path / "c.toml"
    cfg.write_text(
        '[model]\nkind = "closed_form"\n[swimmer]\nmass = 2.0\nfluid_density = 0.5\neps = 0.2\n'
        'modes = [["cos", 2], ["sin", 2]]\n[scan]\nn = 4\nimpulse = "free"\nseed = 7\n'
        "high = [1, 1, 1, 1, 1, 1, 0.5, 0.5]\n"
    )
    assert cli.main(["scan", str(cfg), "--out", str(tmp_path / "s.npz")]) == 0
    assert seen == [(2.0, 0.5, 0.2, [("cos", 2), ("sin", 2)], False)]
    ((n, low, high, kw),) = scanned
    assert n == 4 and low == [-1, -1, -np.pi, -1, -1, -1, -1, -1]  # the default side
    assert high == [1, 1, 1, 1, 1, 1, 0.5, 0.5]  # as written: theta not forced to pi
    assert kw["impulse"] == "free" and kw["seed"] == 7 and kw["depth"] == 1
    assert kw["tol"] is None and kw["algebra"] == "strong"
    assert "dim 8" in capsys.readouterr().out  # 2 shape parameters + 6


def test_python_m_swimrs_bad_config_has_no_traceback(tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text('[swimmer]\n[gait]\nradius = "x"\n')
    r = subprocess.run(
        [sys.executable, "-m", "swimrs", "simulate", str(cfg), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.splitlines() == [f'swimrs: error: {cfg}: gait.radius = "x" must be a number']
    assert not (tmp_path / "o").exists() and not (tmp_path / "swimrs-out").exists()


def test_help_documents_exit_status_and_keys(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    assert "exit status" in capsys.readouterr().out
    for command, schema in cli.SCHEMAS.items():
        with pytest.raises(SystemExit):
            cli.main([command, "--help"])
        text = capsys.readouterr().out
        for e in schema.walk():
            assert (f"[{e.path}]" if isinstance(e.key.type, Table) else f"  {e.path}") in text


# --- the schemas themselves -------------------------------------------------------------
def test_the_examples_validate_with_their_values():
    sim = cli.SCHEMAS["simulate"].load(EXAMPLES / "config.toml")
    assert sim["gait"]["radius"] == 1.0 and sim["simulation"]["impulse"] == [0.2, 0.0, 0.0]
    assert sim["simulation"]["atol"] == 1e-12  # not in the file: the default
    scan = cli.SCHEMAS["scan"].load(EXAMPLES / "scan.toml")
    assert scan["scan"]["n"] == 200_000 and scan["model"]["kind"] == "closed_form"
    assert scan["scan"]["tol"] is None


def test_defaults_are_those_the_readers_had():
    sim = cli.SCHEMAS["simulate"].validate(cli.SCHEMAS["simulate"].example())
    assert sim["swimmer"] == {
        "family": "radial",
        "mass": 1.0,
        "fluid_density": 1.0,
        "body": "paper",
        "solver": "auto",
        "mason_burdick": True,
        "eps": 0.1,
        "modes": None,
    }
    assert sim["gait"]["plane"] == [0, 1] and sim["gait"]["period"] == pytest.approx(6.283185307)
    assert sim["simulation"]["rtol"] == 1e-10 and sim["simulation"]["method"] == "dopri5"
    assert sim["output"]["dir"] == "swimrs-out"
    scan = cli.SCHEMAS["scan"].validate(cli.SCHEMAS["scan"].example())
    assert scan["scan"]["n"] == 100_000 and scan["scan"]["depth"] == 1
    assert scan["model"] == {"kind": "swimmer", "printed": False}
    assert scan["output"]["file"] == "scan.npz"
    conf = cli.SCHEMAS["simulate"].validate({"swimmer": {"family": "conformal"}, "gait": {}})
    assert conf["swimmer"]["m"] == 2 and conf["swimmer"]["normalize_area"] is False


def _variant_example(schema, e):
    cfg = schema.example({e.tag: e.values[0]} if e.tag else None)
    *parents, last = e.path.split(".")
    table = cfg
    for p in parents:
        table = table.setdefault(p, {})
    return cfg, table, last


def _entries():
    return [
        (name, e)
        for name, schema in cli.SCHEMAS.items()
        for e in schema.walk()
        if not isinstance(e.key.type, Table)
    ]


@pytest.mark.parametrize(("command", "entry"), _entries(), ids=lambda x: getattr(x, "path", x))
def test_every_key_refuses_wrong_types_by_name(command, entry):
    schema = cli.SCHEMAS[command]
    scalar = {Text: 3, Choice: 3.5}.get(type(entry.key.type), "not-a-value")
    for bad in ({"x": 1}, scalar):
        cfg, table, last = _variant_example(schema, entry)
        table[last] = bad
        with pytest.raises(ConfigError, match=rf"^{entry.path}\b") as err:
            schema.validate(cfg)
        assert "\n" not in str(err.value)
    if isinstance(entry.key.type, (Int, Float)) and entry.key.type.lo is not None:
        cfg, table, last = _variant_example(schema, entry)
        table[last] = entry.key.type.lo - 1
        with pytest.raises(ConfigError, match=rf"^{entry.path} = .* out of range"):
            schema.validate(cfg)
    if isinstance(entry.key.type, Numbers):
        cfg, table, last = _variant_example(schema, entry)
        table[last] = [] if not entry.key.required else [["x"]]
        with pytest.raises(ConfigError, match=rf"^{entry.path}"):
            schema.validate(cfg)


@pytest.mark.parametrize("command", list(cli.SCHEMAS))
def test_every_variant_example_validates(command):
    schema = cli.SCHEMAS[command]
    tags = {(e.tag, v) for e in schema.walk() if e.tag for v in e.values}
    for tag, value in sorted(tags):
        cfg = schema.validate(schema.example({tag: value}))
        *parents, last = tag.split(".")
        node = cfg
        for p in parents:
            node = node[p]
        assert node[last] == value
    for e in schema.walk():
        assert e.key.help and (
            e.key.default is not REQUIRED
            or e.key.example is not None
            or isinstance(e.key.type, Table)
        )


def test_validation_does_not_share_mutable_defaults():
    schema = cli.SCHEMAS["simulate"]
    a = schema.validate(schema.example())
    a["simulation"]["impulse"][0] = 9.0
    assert schema.validate(schema.example())["simulation"]["impulse"] == [0.0, 0.0, 0.0]


# --- paper-report progress --------------------------------------------------------------
def test_paper_report_prints_a_line_per_check(tmp_path, capsys, monkeypatch):
    made = []

    def fake(i):
        def check(pp, cfg):
            made.append(i)
            return report.Claim(f"k{i}", f"claim {i}", "here", report.REPRODUCED, ["e"])

        return check

    # on the module that owns the list (swimrs.report re-exports it)
    monkeypatch.setattr(swimrs.paper.report, "CHECKS", [fake(i) for i in range(len(report.CHECKS))])
    out = tmp_path / "r.md"
    assert cli.main(["paper-report", "--quick", "--out", str(out)]) == 0
    cap = capsys.readouterr()
    total = len(report.CHECKS)
    lines = cap.err.splitlines()
    assert len(lines) == total and made == list(range(total))
    assert lines[0] == f"swimrs: paper-report [1/{total}] fields_p0"
    assert lines[-1] == f"swimrs: paper-report [{total}/{total}] scallop"
    claims = [fake(i)(None, None) for i in range(total)]
    assert out.read_text() == report.markdown(claims)
    assert cap.out.count("reproduced") == total


# --- generated configurations (swimrs.testing.cli_configs) ----------------------------
@pytest.mark.parametrize("command", list(cli.SCHEMAS))
def test_generated_configs_validate_and_reach_every_variant(command):
    """Drawn configurations of each command validate, defaults filled in: five for every
    combination of the variants (gait type, swimmer family), each with its variants, and 60
    free draws that reach both model kinds (a free draw alone missed a variant now and then:
    a derandomised draw depends on the test's source and on the tests run before it)."""
    from hypothesis import given, settings

    from swimrs import testing

    schema = cli.SCHEMAS[command]

    def value(cfg, path):
        for name in path.split("."):
            cfg = cfg[name]
        return cfg

    def checker(combo):
        @settings(max_examples=5, derandomize=True, database=None)
        @given(cfg=testing.cli_configs(command, variants=combo))
        def fixed(cfg):
            full = schema.validate(cfg)
            assert all(value(full, p) == v for p, v in combo.items())

        return fixed

    for combo in testing.cli_variants(command):
        checker(combo)()
    if command in ("scan", "optimize", "plan"):
        kinds: set[str] = set()

        @settings(max_examples=60, derandomize=True, database=None)
        @given(cfg=testing.cli_configs(command))
        def free(cfg):
            kinds.add(value(schema.validate(cfg), "model.kind"))

        free()
        assert kinds == {"swimmer", "closed_form"}
    # families x gait types; the scan's model kind is a choice, not a variant
    assert len(testing.cli_variants(command)) == {"simulate": 8, "animate": 8}.get(command, 2)


@pytest.mark.parametrize(
    "swimmer,match",
    [
        ('family = "conformal"\nm = 1\nmass = 1e-200', "swimmer.mass = 1e-200"),
        ('family = "conformal"\nm = 1\nfluid_density = 1e-200', "must be 0 or at least 1e-100"),
        ('family = "conformal"\nm = 1\nsolver = "star"', 'needs family = "radial"'),
        ('family = "radial"\nsolver = "spectral"', 'needs family = "conformal"'),
        ('family = "radial"\nbody = "transported"', '"transported" exists for family'),
    ],
)
def test_options_the_library_refuses_are_refused_by_the_schema(tmp_path, capsys, swimmer, match):
    from swimrs import cli

    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[swimmer]\n{swimmer}\n[gait]\ntype = "circle"\nradius = 0.1\n')
    assert cli.main(["simulate", str(cfg), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("swimrs: error:") and match in err[0], err
    assert not (tmp_path / "out").exists()


# --- outputs checked before any work; nothing left behind -------------------------------------


def test_demo_into_an_existing_file_is_refused_before_work(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("mine")
    assert cli.main(["demo", "--out", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("swimrs: error:") and "is a file" in err and err.count("\n") == 1
    assert f.read_text() == "mine"


def test_paper_report_into_a_directory_is_refused_at_once(tmp_path, capsys, monkeypatch):
    def no_work(*a, **k):
        raise AssertionError("the claims were checked before the output")

    monkeypatch.setattr(report, "check_claims", no_work)
    assert cli.main(["paper-report", "--quick", "--out", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["demo", "paper-report", "simulate"])
def test_an_empty_out_is_refused(command, tmp_path, capsys):
    argv = [command] + ([str(EXAMPLES / "config.toml")] if command == "simulate" else [])
    assert cli.main(argv + ["--out", ""]) == 2
    assert "--out '' is not a path" in capsys.readouterr().err


def test_a_huge_pose_is_refused_by_the_schema(tmp_path, capsys):
    text = (EXAMPLES / "config.toml").read_text()
    assert "pose = [0.0, 0.0, 0.0]" in text
    cfg = tmp_path / "c.toml"
    cfg.write_text(text.replace("pose = [0.0, 0.0, 0.0]", "pose = [1e308, 1e308, 0.0]"))
    assert cli.main(["simulate", str(cfg), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "pose" in err and "1e+100" in err and not (tmp_path / "o").exists()


@pytest.mark.slow
def test_ctrl_c_during_the_demo_leaves_nothing_behind(tmp_path, monkeypatch, capsys):
    from swimrs.cli import output

    real = output.savefig
    written = []

    def savefig(fig, path):
        real(fig, path)
        written.append(path)
        if len(written) == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(output, "savefig", savefig)
    out = tmp_path / "demo"
    assert cli.main(["demo", "--out", str(out)]) == 130
    assert len(written) == 3 and not out.exists()
    # a folder the user had keeps its own files, loses the demo's
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    written.clear()
    assert cli.main(["demo", "--out", str(out)]) == 130
    assert sorted(p.name for p in out.iterdir()) == ["mine.txt"]
