"""Sphinx configuration of the swimrs documentation.

Build: ``pip install '.[docs]' && sphinx-build -W -b html docs docs/_build/html``. The gallery
(``examples/plot_*.py``) runs when the docs are built.
"""

from __future__ import annotations

import os
import re
import socket
import sys

import matplotlib.animation
import sphinx.ext.autosummary

import swimrs

# autosummary's one-line summaries stop at the first ". "; the docstrings cite the paper as
# "eq. (3.38)" and "eqs. (3.44)", which are not ends of sentences (the list is read per call)
sphinx.ext.autosummary.WELL_KNOWN_ABBREVIATIONS = (
    *sphinx.ext.autosummary.WELL_KNOWN_ABBREVIATIONS,
    " eq.",
    " eqs.",
    "(eq.",
    "(eqs.",
)

project = "swimrs"
author = "the swimrs developers"
copyright = "2026, the swimrs developers"
release = version = swimrs.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    # MathJax 3 from a local copy in _static/mathjax: the site works offline (no CDN)
    "sphinx-mathjax-offline",
    "sphinx.ext.intersphinx",
    "sphinx.ext.viewcode",
    "myst_parser",
    # ".. plot::" in the pages: the recipes' figures, drawn when the docs are built
    "matplotlib.sphinxext.plot_directive",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = [
    "_build",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "**.zip",
    "sg_execution_times.rst",
    "auto_examples/sg_execution_times.rst",
]
templates_path = ["_templates"]
html_theme = "furo"
html_title = f"swimrs {release}"
html_static_path = ["_static"]
# the buttons of the gallery's animations without Font Awesome from a CDN (see below)
html_css_files = ["animation-controls.css"]
html_theme_options: dict[str, object] = {}


def _repository() -> str | None:
    """The repository address from ``[project.urls]`` of pyproject.toml, when it declares one."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    with open(os.path.join(os.path.dirname(__file__), "..", "pyproject.toml"), "rb") as f:
        urls = tomllib.load(f).get("project", {}).get("urls", {})
    for key in ("Repository", "Source", "Homepage"):
        if key in urls:
            return str(urls[key])
    return None


if _repository():
    html_theme_options["footer_icons"] = [
        {"name": "Repository", "url": _repository(), "html": "source", "class": ""}
    ]

autosummary_generate = True
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}
# the numpydoc sections carry the types in words and shapes ("(n,) or (k, n) float array"); the
# annotations would repeat them as raw ``ndarray[tuple[Any, ...], dtype[float64]]`` and private
# aliases such as ``_F``
autodoc_typehints = "none"
autodoc_member_order = "bysource"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False
napoleon_use_ivar = True  # "Attributes" as fields: no duplicates of the documented properties
myst_heading_anchors = 3
# the figures of the getting-started and how-to pages: code and figure, no links to formats
plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 90)]
plot_rcparams = {"figure.max_open_warning": 0, "savefig.bbox": "tight"}
# $...$ and $$...$$ maths (and amsmath environments) in the Markdown pages, rendered by MathJax
myst_enable_extensions = ["dollarmath", "amsmath"]
# the module notes use ``x`` for code and plain text for the rest; refs we cannot resolve
# (NDArray aliases in signatures) are not errors
nitpicky = False
# "more than one target" for words such as ``dim`` in numpydoc types, which name no object
suppress_warnings = ["myst.header", "autosummary.import_cycle", "config.cache", "ref.python"]


def _online(host: str = "numpy.org", timeout: float = 2.0) -> bool:
    """Whether the inventories of intersphinx can be fetched (CI has no general network)."""
    if os.environ.get("SWIMRS_DOCS_OFFLINE"):
        return False
    try:
        socket.create_connection((host, 443), timeout=timeout).close()
        return True
    except OSError:
        return False


intersphinx_mapping = (
    {
        "python": ("https://docs.python.org/3", None),
        "numpy": ("https://numpy.org/doc/stable", None),
        "scipy": ("https://docs.scipy.org/doc/scipy", None),
        "matplotlib": ("https://matplotlib.org/stable", None),
    }
    if _online()
    else {}
)
if not intersphinx_mapping:
    print("docs: no network, intersphinx links to NumPy/SciPy/Matplotlib left out", file=sys.stderr)

# matplotlib's jshtml animations link Font Awesome from a CDN for their buttons; the gallery
# runs in this process, so drop the link here (_static/animation-controls.css draws the buttons)
matplotlib.animation.JS_INCLUDE = re.sub(
    r'<link rel="stylesheet"\s+href="https?://[^"]*font-awesome[^"]*">\s*',
    "",
    matplotlib.animation.JS_INCLUDE,
)
assert "http" not in matplotlib.animation.JS_INCLUDE, "matplotlib's animation template changed"

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "matplotlib_animations": (True, "jshtml"),
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    # the timing table loads jQuery and DataTables from CDNs: the site must work offline
    "write_computation_times": False,
    "image_scrapers": ("matplotlib",),
}
