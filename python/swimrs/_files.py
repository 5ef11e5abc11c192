"""Result files: ``.npz`` paths, atomic writes and checked reads, shared by every ``save``/``load``.

A write goes to a temporary file in the target's directory and is renamed over the target
(``os.replace``) only when complete, so a failure never leaves a partial file. A read that cannot
give what was asked (no file, not an ``.npz`` archive, entries missing) raises
:class:`swimrs.InputError` naming the path and what is wrong.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from ._core import InputError


def path_text(path: Any, what: str, file: bool = True) -> str:
    """``path`` as text, refused when it is no path at all: not a str or path, empty, with a
    NUL byte, or (``file``) naming a directory (``.``, ``..``, a trailing separator)."""
    try:
        text = os.fspath(path)
    except TypeError:
        raise InputError(f"{what} path must be a str or a path, got {path!r}") from None
    if not isinstance(text, str):
        text = os.fsdecode(text)
    if "\0" in text:
        raise InputError(f"{what} path {text!r} contains a NUL byte")
    if text.strip() == "":
        raise InputError(f"{what} path {text!r} is empty")
    if file and (Path(text).name in ("", ".", "..") or text.endswith(os.sep)):
        raise InputError(f"{what} path {text!r} names a directory, not a file")
    return text


def npz_path(path: str | os.PathLike[str], what: str) -> Path:
    """The path a ``.npz`` file is written to: ``path`` itself when it ends in ``.npz``,
    ``path`` + ``.npz`` when it has no suffix; any other suffix is refused."""
    p = Path(path_text(path, what))
    if p.suffix == "":
        return target(p.with_name(p.name + ".npz"), what)
    if p.suffix != ".npz":
        raise InputError(
            f"{what} path {str(p)!r} must end in .npz (or have no suffix, and .npz is added); "
            f"got the suffix {p.suffix!r}"
        )
    return target(p, what)


def target(path: str | os.PathLike[str], what: str = "output") -> Path:
    """The file a write to ``path`` goes to, checked before any work (:func:`path_text`); a
    symbolic link is followed (the write goes through it, as a plain ``open`` would); an
    existing target must be a regular file."""
    text = path_text(path, what)
    p = Path(text)
    if p.is_symlink():
        p = Path(os.path.realpath(p))
    if p.exists() and not p.is_file():
        kind = "a directory" if p.is_dir() else "not a regular file"
        raise InputError(f"cannot write {text!r}: it exists and is {kind}")
    return p


def _mode(path: Path) -> int:
    """The permission bits a plain ``open`` would give: an existing file's own, else
    ``0o666`` less the umask."""
    try:
        return path.stat().st_mode & 0o7777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def write_atomic(path: Path, write: Callable[[IO[bytes]], None]) -> None:
    """Call ``write`` on a temporary file beside ``path``, then rename it to ``path``: a
    failure leaves nothing behind and the old file intact. Symbolic links are written through,
    permissions follow the umask (or the replaced file's), non-regular targets are refused."""
    path = target(path)
    directory = path.parent if str(path.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    except OSError as e:
        raise InputError(f"cannot write {str(path)!r}: {e.strerror or e}") from None
    try:
        os.fchmod(fd, _mode(path))
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException as e:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(e, OSError):
            raise InputError(f"cannot write {str(path)!r}: {e.strerror or e}") from None
        raise


def write_json(path: Path, data: dict[str, Any]) -> None:
    """``data`` as indented JSON at ``path``, atomically (:func:`write_atomic`)."""

    def write(fh: Any) -> None:
        fh.write(json.dumps(json_safe(data), indent=2, allow_nan=False).encode())

    write_atomic(path, write)


def json_safe(v: Any) -> Any:
    """``v`` with every non-finite float replaced by ``None`` (JSON has no NaN or infinity)."""
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    if isinstance(v, float) and not np.isfinite(v):
        return None
    return v


def read_npz(path: str | os.PathLike[str], keys: Sequence[str], what: str) -> dict[str, Any]:
    """The entries ``keys`` (and any others) of a ``.npz`` file written by a ``save``; ``path``
    without a suffix also finds ``path.npz``."""
    try:
        p = Path(path)
    except TypeError:
        raise InputError(f"{what} path must be a str or a path, got {path!r}") from None
    if not p.exists() and p.suffix == "":
        p = p.with_name(p.name + ".npz")
    if not p.is_file():
        raise InputError(f"cannot read {what} {str(path)!r}: no such file")
    try:
        d = np.load(p, allow_pickle=False)
        if not isinstance(d, np.lib.npyio.NpzFile):
            raise ValueError("it holds a single .npy array, not an .npz archive")
        with d:
            data = {k: d[k] for k in d.files}
    except Exception as e:  # whatever the bytes are: OSError, BadZipFile, ValueError, zlib.error
        raise InputError(f"{str(p)!r} is not a readable .npz {what} file: {e}") from None
    missing = [k for k in keys if k not in data]
    if missing:
        raise InputError(
            f"{str(p)!r} is not a {what} file: it lacks the entries {missing} "
            f"(it has {sorted(data)})"
        )
    return data
