"""The documentation: every public name has a runnable example that runs, appears in
the API reference, and every code block of the README runs."""

from __future__ import annotations

import doctest
import importlib
import inspect
import re
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")


ROOT = Path(__file__).resolve().parent.parent
#: The modules whose ``__all__`` is public API (besides ``swimrs`` itself).
MODULES = [
    "swimrs.control",
    "swimrs.design",
    "swimrs.fluid",
    "swimrs.gaits",
    "swimrs.geometry",
    "swimrs.geometry.analysis",
    "swimrs.geometry.expansion",
    "swimrs.geometry.gauge",
    "swimrs.geometry.phases",
    "swimrs.paper",
    "swimrs.plotting",
    "swimrs.report",
    "swimrs.spatial",
    "swimrs.testing",
]


def _public() -> list[tuple[str, object]]:
    out = []
    for m in ["swimrs", *MODULES]:
        mod = importlib.import_module(m)
        for n in mod.__all__:
            obj = getattr(mod, n)
            # constants and type aliases document themselves in the module notes
            if inspect.isfunction(obj) or inspect.isclass(obj) or inspect.ismodule(obj):
                out.append((f"{m}.{n}", obj))
    return out


PUBLIC = _public()


@pytest.mark.parametrize(("name", "obj"), PUBLIC, ids=[n for n, _ in PUBLIC])
def test_every_public_name_has_an_example_that_runs(name, obj):
    doc = inspect.getdoc(obj) or ""
    assert ">>>" in doc, f"{name} has no example in its docstring"
    finder = doctest.DocTestFinder(recurse=False, exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(obj, name, globs={})
    assert tests, name
    for t in tests:
        runner.run(t)
    res = runner.summarize(verbose=False)
    assert res.failed == 0, f"{name}: {res.failed} of {res.attempted} examples failed"


def test_every_public_name_is_in_the_api_reference():
    index = (ROOT / "docs" / "api" / "index.rst").read_text()
    listed = set(re.findall(r"^\s{3}([\w.]+)\s*$", index, flags=re.M))
    for name, obj in PUBLIC:
        mod, _, short = name.rpartition(".")
        if mod == "swimrs":
            target = f"swimrs.{short}" if inspect.ismodule(obj) else short
        else:
            target = mod  # the module's page documents its members
        assert target in listed, f"{name} is not in docs/api/index.rst"


def _docstrings():
    """Every docstring of the package: modules, classes, functions, methods and properties."""
    import pkgutil

    import swimrs

    seen: set[int] = set()
    for info in pkgutil.walk_packages(swimrs.__path__, "swimrs."):
        if info.name.startswith("swimrs._") or "._" in info.name:
            continue
        mod = importlib.import_module(info.name)
        yield info.name, mod.__doc__
        for name, obj in vars(mod).items():
            if getattr(obj, "__module__", None) != info.name or id(obj) in seen:
                continue
            seen.add(id(obj))
            yield f"{info.name}.{name}", getattr(obj, "__doc__", None)
            for attr, member in vars(obj).items() if inspect.isclass(obj) else ():
                if isinstance(member, (staticmethod, classmethod)):
                    member = member.__func__
                if callable(member) or isinstance(member, property):
                    yield f"{info.name}.{name}.{attr}", member.__doc__


def test_docstring_maths_survives_python_escapes():
    """TeX commands that start with t, f, b, r, a or v (tfrac, theta, frac, bigl, rho, varepsilon)
    turn into control characters in a docstring that is not raw: maths docstrings need r-strings.
    """
    control = {"\t": "\\t", "\f": "\\f", "\b": "\\b", "\r": "\\r", "\a": "\\a", "\v": "\\v"}
    bad = []
    count = 0
    for name, doc in _docstrings():
        if not doc:
            continue
        count += 1
        hits = [r for c, r in control.items() if c in doc]
        if hits:
            bad.append(f"{name}: {hits}")
    assert count > 300, count
    assert not bad, "docstrings with escape characters (make them raw): " + "; ".join(bad)


#: Pages whose ``>>>`` examples show their output: the recipes and the first stroke.
PAGES_WITH_OUTPUT = ["getting-started.rst", "howto.rst"]


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES_WITH_OUTPUT)
def test_the_pages_print_what_they_show(page, tmp_path, monkeypatch):
    """Every example of the page runs and prints the output the page shows (the figures of its
    ``.. plot::`` blocks are drawn by the docs build)."""
    monkeypatch.chdir(tmp_path)
    res = doctest.testfile(
        str(ROOT / "docs" / page),
        module_relative=False,
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
        verbose=False,
    )
    assert res.attempted >= 8, f"{page}: only {res.attempted} examples"
    assert res.failed == 0, f"{page}: {res.failed} of {res.attempted} examples failed"


def _python_blocks(rel: str) -> list[str]:
    text = (ROOT / rel).read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


@pytest.mark.slow
@pytest.mark.parametrize(("rel", "at_least"), [("README.md", 3), ("docs/overview.md", 2)])
def test_every_code_block_runs(rel, at_least, tmp_path, monkeypatch):
    """The README's blocks, and the API tour of the overview page, run in order in one
    namespace."""
    monkeypatch.chdir(tmp_path)
    blocks = _python_blocks(rel)
    assert len(blocks) >= at_least
    ns: dict[str, object] = {"__name__": "readme"}
    for i, code in enumerate(blocks):
        try:
            exec(compile(code, f"{rel} block {i + 1}", "exec"), ns)
        except Exception as e:  # pragma: no cover - the message is the point
            pytest.fail(f"{rel} code block {i + 1} raised {type(e).__name__}: {e}")
        finally:
            import matplotlib.pyplot as plt

            plt.close("all")


def test_readme_commands_are_the_ones_ci_runs():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    for cmd in (
        "pip install '.[test]' && pytest",
        "pip install '.[docs]' && sphinx-build -W -b html docs docs/_build/html",
    ):
        assert cmd in readme, cmd
        assert cmd in ci, cmd
    assert "pip install . && swimrs demo" in readme


def test_readme_is_short_and_shows_one_figure_of_the_package():
    readme = (ROOT / "README.md").read_bytes()
    assert len(readme) < 15_000, f"README.md is {len(readme)} bytes: move detail into docs/"
    figures = re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", readme.decode())
    assert len(figures) == 1, figures
    png = ROOT / figures[0]
    from matplotlib import image

    pixels = image.imread(str(png))
    assert pixels.shape[0] > 200 and pixels.shape[1] > 200, pixels.shape
    assert float(pixels[..., :3].std()) > 0.05, f"{figures[0]} is blank"


def test_readme_says_what_net_motion_returns():
    """``net_motion()`` is an (n_periods, 3) array, one row per period (the README once said it
    returned ``(dx, dy, dθ)``)."""
    import numpy as np

    from swimrs import gaits, paper

    cf = paper.ClosedFormModel()
    traj = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 4 * np.pi)
    assert traj.net_motion().shape == (2, 3)
    for rel in ("README.md", "docs/overview.md"):
        lines = [ln for ln in (ROOT / rel).read_text().splitlines() if "net_motion()" in ln]
        assert lines, rel
        for ln in lines:
            if "#" in ln:
                assert "(n_periods, 3)" in ln, f"{rel}: {ln.strip()}"


#: The paper as cited (year and venue; the arXiv identifier was checked against the preprint).
PAPER = ("Zoppello", "Swim-like motion of bodies immersed in an ideal fluid", "1502.06794", "2015")


CITING = ["README.md", "CITATION.cff", "docs/index.rst", "docs/references.md"]


@pytest.mark.parametrize("rel", CITING)
def test_the_paper_is_cited_with_year_and_venue(rel):
    text = " ".join((ROOT / rel).read_text().split())
    for part in PAPER:
        assert part in text, f"{rel} does not cite the paper with {part!r}"


def test_project_files_exist():
    for f in ("LICENSE", "CHANGELOG.md", "CITATION.cff"):
        assert (ROOT / f).stat().st_size > 200, f
    assert "MIT" in (ROOT / "LICENSE").read_text()


# --- the built site -------------------------------------------------------------------------
# The checks below read the HTML of ``sphinx-build -W -b html docs docs/_build/html`` (what CI
# builds), or build it into a temporary directory when that build is missing or older than the
# sources. They are slow: a build with the gallery takes about a minute on 2 cores.

DOCS = ROOT / "docs"
SOURCES = [DOCS, ROOT / "examples", ROOT / "python" / "swimrs", ROOT / "README.md"]
#: Generated while building: not sources of the build.
GENERATED = {"_build", "auto_examples", "api/generated"}


def _newest_source() -> float:
    newest = 0.0
    for src in SOURCES:
        files = [src] if src.is_file() else src.rglob("*")
        for f in files:
            rel = f.relative_to(DOCS).as_posix() if f.is_relative_to(DOCS) else ""
            if any(rel == g or rel.startswith(g + "/") for g in GENERATED) or "__pycache__" in str(
                f
            ):
                continue
            if f.is_file():
                newest = max(newest, f.stat().st_mtime)
    return newest


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The directory of the built HTML site."""
    import os
    import subprocess
    import sys

    if os.environ.get("SWIMRS_DOCS_HTML"):
        return Path(os.environ["SWIMRS_DOCS_HTML"])
    built = DOCS / "_build" / "html"
    index = built / "index.html"
    if index.is_file() and index.stat().st_mtime >= _newest_source():
        return built
    out = tmp_path_factory.mktemp("html")
    cmd = [sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html", str(DOCS), str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, f"the docs build failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return out


def _pages(site: Path) -> list[Path]:
    skip = ("_modules", "_sources", "_static", "_images", "_downloads")
    return [p for p in sorted(site.rglob("*.html")) if p.relative_to(site).parts[0] not in skip]


class _Page(HTMLParser):
    """The text of a page outside code, scripts and styles, and every URL it loads."""

    CODE = {"code", "pre", "script", "style", "kbd", "samp"}

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.depth = 0
        self.text: list[str] = []
        self.loads: list[str] = []
        self.ids: set[str] = set()
        self.hrefs: list[str] = []
        self._style: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in self.CODE:
            self.depth += 1
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("href"):
            self.hrefs.append(a["href"])
        if tag == "script" and a.get("src"):
            self.loads.append(a["src"])
        if tag == "link" and "stylesheet" in (a.get("rel") or "") and a.get("href"):
            self.loads.append(a["href"])
        if tag in ("img", "iframe") and a.get("src"):
            self.loads.append(a["src"])

    def handle_endtag(self, tag):
        if tag in self.CODE:
            self.depth = max(0, self.depth - 1)

    def handle_data(self, data):
        if self.depth == 0:
            self.text.append(data)
        if self.lasttag == "style":
            self._style.append(data)

    def imports(self) -> list[str]:
        css = "".join(self._style)
        return re.findall(r"""@import\s+(?:url\()?["']?([^"')\s]+)""", css) + re.findall(
            r"""url\(["']?(https?://[^"')]+)""", css
        )


def _parse(path: Path) -> _Page:
    p = _Page()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def _remote(url: str) -> bool:
    return url.startswith(("http://", "https://", "//"))


@pytest.mark.slow
def test_the_site_loads_no_script_style_or_image_from_the_network(site):
    """Offline: MathJax, the theme and the animation controls come with the site."""
    pages = _pages(site)
    assert len(pages) > 20, pages
    for page in pages:
        p = _parse(page)
        remote = [u for u in p.loads + p.imports() if _remote(u)]
        assert not remote, f"{page.relative_to(site)} loads {remote}"
    for css in (site / "_static").rglob("*.css"):
        remote = re.findall(r"""@import\s+(?:url\()?["']?(https?://[^"')\s]+)""", css.read_text())
        assert not remote, f"{css.relative_to(site)} imports {remote}"


@pytest.mark.slow
def test_mathjax_is_a_local_file(site):
    p = _parse(site / "physics.html")
    mathjax = [u for u in p.loads if "mathjax" in u.lower()]
    assert mathjax, p.loads
    for u in mathjax:
        assert (site / u.split("?")[0]).is_file(), u


@pytest.mark.slow
def test_the_physics_page_has_rendered_maths(site):
    html = (site / "physics.html").read_text(encoding="utf-8")
    n = len(re.findall(r'class="math notranslate nohighlight"', html))
    assert n >= 40, f"physics.html has {n} maths elements (is dollarmath enabled?)"
    text = "".join(_parse(site / "physics.html").text)
    # MyST without dollarmath leaves the dollars; its typography turns ' into ’ inside maths
    assert "$" not in text.replace("\\$", ""), "raw $ maths in physics.html"


@pytest.mark.slow
def test_no_page_has_raw_display_maths_or_double_backticks(site):
    for page in _pages(site):
        text = "".join(_parse(page).text)
        assert "$$" not in text, f"raw $$ maths in {page.relative_to(site)}"
        i = text.find("``")
        assert i < 0, (
            f"raw ``double backticks`` in {page.relative_to(site)}: {text[i - 80 : i + 80]!r}"
        )


@pytest.mark.slow
def test_every_public_method_of_swimmer_is_documented_and_linked(site):
    import swimrs

    page = site / "api" / "generated" / "swimrs.Swimmer.html"
    p = _parse(page)
    public = [n for n in dir(swimrs.Swimmer) if not n.startswith("_")]
    methods = [n for n in public if callable(getattr(swimrs.Swimmer, n))]
    assert {"simulate", "holonomy", "phases", "simulate_many", "mass_matrices"} <= set(methods)
    for n in public:
        anchor = f"swimrs.Swimmer.{n}"
        assert anchor in p.ids, f"Swimmer.{n} has no entry on its page"
        assert f"#{anchor}" in p.hrefs, f"Swimmer.{n} is not linked from the summary table"


@pytest.mark.slow
def test_gait_optimum_documents_its_fields(site):
    import dataclasses

    from swimrs import design

    p = _parse(site / "api" / "swimrs.design.html")
    for field in dataclasses.fields(design.GaitOptimum):
        assert f"swimrs.design.GaitOptimum.{field.name}" in p.ids, field.name


@pytest.mark.slow
def test_api_summaries_are_whole_sentences_and_types_are_words(site):
    for page in (site / "api").rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        for row in re.findall(r'<tr class="row-(?:odd|even)">(.*?)</tr>', html, flags=re.S):
            summary = " ".join(re.sub(r"<[^>]+>", "", row).split())
            assert not re.search(r"\beqs?\.$", summary), f"{page.name}: cut summary {summary!r}"
        text = "".join(_parse(page).text)
        assert "ndarray[tuple[" not in text, f"{page.name}: raw type hints"
        assert not re.search(r"\b_F\b", text), f"{page.name}: the private alias _F as a type"


def _chromium() -> str:
    import shutil

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("headless Chromium is not installed (Debian: apt-get install chromium)")
    return exe


def _browse(site: Path, page: str, *args: str) -> subprocess.CompletedProcess:
    cmd = [
        _chromium(),
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        # offline: any request to the network fails, so a remote script would show as raw maths
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--virtual-time-budget=10000",
        *args,
        (site / page).as_uri(),
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.mark.slow
def test_the_browser_typesets_the_maths(site):
    r = _browse(site, "physics.html", "--dump-dom")
    assert r.returncode == 0, r.stderr[-2000:]
    dom = r.stdout
    n = dom.count("<mjx-container")
    assert n >= 40, f"MathJax typeset {n} formulas in physics.html"
    p = _Page()
    p.feed(dom)
    text = "".join(p.text)
    for raw in ("\\(", "\\[", "$$"):
        assert raw not in text, f"raw {raw} left in the typeset physics page"


def _variance(png: Path) -> float:
    from matplotlib import image

    a = image.imread(str(png))
    return float(a[..., :3].std())


@pytest.mark.slow
@pytest.mark.parametrize("page", ["index.html", "physics.html", "auto_examples/plot_12_fluid.html"])
def test_screenshots_are_not_blank(site, page, tmp_path):
    shot = tmp_path / "shot.png"
    r = _browse(site, page, f"--screenshot={shot}", "--window-size=1280,2000")
    assert r.returncode == 0 and shot.is_file(), r.stderr[-2000:]
    assert _variance(shot) > 0.05, f"the screenshot of {page} is blank"
    # every figure the page shows has content (not one colour)
    p = _parse(site / page)
    figures = [u for u in p.loads if u.endswith(".png") and "thumb" not in u]
    if page.startswith("auto_examples"):
        assert figures, f"{page} shows no figure"
    for u in figures:
        assert _variance((site / page).parent / u) > 0.02, f"{page}: blank figure {u}"
