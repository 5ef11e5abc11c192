"""Where the commands write: an output folder refused before any work when a file blocks it, the
output of a failed or interrupted run removed, figures and the JSON of a gait.

Example
-------
>>> import pathlib, tempfile
>>> from swimrs.cli import output
>>> d = pathlib.Path(tempfile.mkdtemp()) / "run"
>>> output.check_folder(d)  # nothing there yet: it may be created
>>> with output.writing(d, [d / "a.txt"]):
...     _ = (d / "a.txt").write_text("done")
>>> sorted(p.name for p in d.iterdir())
['a.txt']
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .. import gaits
from .._core import SwimrsError
from .._schema import ConfigError


def out_path(out: str | None, default: str) -> Path:
    """The ``--out`` argument as a path (``default`` when it is not given); an empty string or
    one with a NUL byte is refused, not read as "not given"."""
    if out is None:
        return Path(default)
    if out.strip() == "" or "\0" in out:
        raise ConfigError(f"--out {out!r} is not a path; give a folder or file name")
    return Path(out)


def check_file(path: Path) -> None:
    """Refuses, before any work, an output file that is a directory or whose folder a file
    blocks."""
    if path.is_dir():
        raise ConfigError(f"cannot write {path}: it is a directory (give a file name)")
    if path.exists() and not path.is_file():
        raise ConfigError(f"cannot write {path}: it exists and is not a regular file")
    check_folder(path.parent)


def check_folder(folder: Path) -> None:
    """Refuses, before any work, an output folder that a file blocks (a ``ConfigError``, an
    :class:`swimrs.InputError`, naming the file)."""
    for q in (folder, *folder.parents):
        if q.exists():
            if not q.is_dir():
                raise ConfigError(f"cannot create the output folder {folder}: {q} is a file")
            return


@contextmanager
def writing(folder: Path, files: Sequence[Path] | None = None) -> Iterator[None]:
    """Creates ``folder``; if the work inside fails or is interrupted (Ctrl-C), removes what this
    run created: the folders it made, or else the ``files`` that did not exist before (with
    ``files=None``: every entry of ``folder`` that was not there before; a folder the user
    already had keeps its own files). An ``OSError`` is reported as a swimrs error."""
    missing = [q for q in (folder, *folder.parents) if not q.exists()]
    before = set(folder.iterdir()) if files is None and not missing else set()
    new = [] if files is None else [f for f in files if not f.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        yield
    except BaseException as e:
        if missing:
            shutil.rmtree(missing[-1], ignore_errors=True)
        else:
            extra = set(folder.iterdir()) - before if files is None else set(new)
            for f in extra:
                if f.is_dir():
                    shutil.rmtree(f, ignore_errors=True)
                else:
                    f.unlink(missing_ok=True)
        if isinstance(e, OSError):
            raise SwimrsError(f"cannot write the output in {folder}: {e}") from e
        raise


def savefig(fig: Any, path: Path) -> None:
    """Writes a matplotlib figure as the commands do (110 dpi, tight) and closes it."""
    fig.savefig(path, dpi=110, bbox_inches="tight")
    import matplotlib.pyplot as plt  # the figure exists: matplotlib is loaded already

    plt.close(fig)


def gait_json(g: gaits.Fourier) -> dict[str, Any]:
    """A Fourier gait's period and coefficients as JSON-ready lists."""
    return {
        "period": g.period,
        "mean": g.mean.tolist(),
        "cos": g.cos.tolist(),
        "sin": g.sin.tolist(),
    }
