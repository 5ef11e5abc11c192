"""Declarative schemas for the command line's TOML configurations.

A command's configuration is one :class:`Schema`: a tree of :class:`Table` objects whose
:class:`Key` entries give each key's type (:class:`Int`, :class:`Float`, :class:`Bool`,
:class:`Choice`, :class:`Text`, :class:`Numbers` arrays with a shape, :class:`ListOf` and
:class:`Tuple` for structured arrays, nested tables), its default (or that it is required), and a
help text. A table may be *tagged*: one of its keys (``gait.type``) selects a variant that adds
its own keys, so keys of another variant are refused by name. Checks that involve several keys
are plain functions attached to a table or to the schema.

:meth:`Schema.validate` checks a parsed configuration before any work is done and returns it with
every default filled in; every defect is a :class:`ConfigError` whose message names the key by
its dotted path (``gait.radius = "x" must be a number``), unknown keys with a did-you-mean
suggestion. :meth:`Schema.example` gives a minimal valid configuration and :meth:`Schema.walk`
every key, for documentation and for generated configurations in tests.
"""

from __future__ import annotations

import copy
import difflib
import json
import math
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from ._core import InputError


class ConfigError(InputError):
    """A configuration that does not fit its command's schema (the message names the key)."""


#: Marks a key without a default.
REQUIRED: Any = type("Required", (), {"__repr__": lambda self: "REQUIRED"})()


def show(v: Any) -> str:
    """A value as TOML would spell it, shortened."""
    if isinstance(v, bool):
        text = "true" if v else "false"
    elif isinstance(v, str):
        text = json.dumps(v)
    elif isinstance(v, dict):
        text = "a table"
    elif isinstance(v, list):
        text = "[" + ", ".join(show(x) for x in v[:8]) + (", ..." if len(v) > 8 else "") + "]"
    else:
        text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _bad(path: str, v: Any, what: str) -> ConfigError:
    if isinstance(v, dict):
        return ConfigError(f"{path} must be {what}, not a table")
    return ConfigError(f"{path} = {show(v)} must be {what}")


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


# --- value types -------------------------------------------------------------------------
@dataclass(frozen=True)
class Int:
    """An integer in ``lo..hi`` (either bound optional)."""

    lo: int | None = None
    hi: int | None = None

    def describe(self) -> str:
        if self.lo is not None and self.hi is not None:
            return f"integer in {self.lo}..{self.hi}"
        if self.lo is not None:
            return f"integer >= {self.lo}"
        return "integer" if self.hi is None else f"integer <= {self.hi}"

    def check(self, v: Any, path: str) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise _bad(path, v, "an integer")
        if (self.lo is not None and v < self.lo) or (self.hi is not None and v > self.hi):
            raise ConfigError(f"{path} = {show(v)} is out of range: {self.describe()}")
        return v


@dataclass(frozen=True)
class Float:
    """A finite number, optionally bounded; ``open`` bounds are excluded."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False

    def describe(self) -> str:
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {self.lo:g}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {self.hi:g}")
        return "number" + (" " + " and ".join(parts) if parts else "")

    def check(self, v: Any, path: str) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise _bad(path, v, "a number")
        if isinstance(v, int) and abs(v) > 2**1023:
            raise ConfigError(f"{path} = {show(v)} must be a finite number")
        x = float(v)
        if not math.isfinite(x):
            raise ConfigError(f"{path} = {show(v)} must be a finite number")
        lo, hi = self.lo, self.hi
        if (lo is not None and (x < lo or (self.lo_open and x == lo))) or (
            hi is not None and (x > hi or (self.hi_open and x == hi))
        ):
            raise ConfigError(f"{path} = {show(v)} is out of range: {self.describe()}")
        return x


@dataclass(frozen=True)
class Bool:
    """``true`` or ``false``."""

    def describe(self) -> str:
        return "true or false"

    def check(self, v: Any, path: str) -> bool:
        if not isinstance(v, bool):
            raise _bad(path, v, "true or false")
        return v


@dataclass(frozen=True)
class Choice:
    """One of a fixed set of strings."""

    values: tuple[str, ...]

    def describe(self) -> str:
        return "one of " + ", ".join(json.dumps(c) for c in self.values)

    def check(self, v: Any, path: str) -> str:
        if v not in self.values or not isinstance(v, str):
            hint = ""
            if isinstance(v, str):
                close = difflib.get_close_matches(v, self.values, n=1)
                hint = f" (did you mean {json.dumps(close[0])}?)" if close else ""
            raise _bad(path, v, self.describe() + hint)
        return v


@dataclass(frozen=True)
class Text:
    """A non-empty string (a file or folder name)."""

    def describe(self) -> str:
        return "string"

    def check(self, v: Any, path: str) -> str:
        if not isinstance(v, str) or not v.strip() or "\0" in v:
            raise _bad(path, v, "a non-empty string")
        return v


@dataclass(frozen=True)
class Numbers:
    """A (nested) array of numbers; ``shape`` gives each axis' length, or a name for "any
    length >= 1" (the name is for the help text: ``("h", "n")``)."""

    item: Int | Float
    shape: tuple[int | str, ...]

    def describe(self) -> str:
        dims = ", ".join(str(n) for n in self.shape)
        return f"array of shape ({dims}), each {self.item.describe()}"

    def check(self, v: Any, path: str) -> list[Any]:
        out: list[Any] = self._check(v, path, path, 0)
        return out

    def _check(self, v: Any, path: str, top: str, axis: int) -> Any:
        if axis == len(self.shape):
            return self.item.check(v, path)
        want = self.shape[axis]
        if not isinstance(v, list):
            what = "an array" if axis == 0 else "a row (an array)"
            raise _bad(path, v, f"{what}: {self.describe()}")
        if (isinstance(want, str) and not v) or (isinstance(want, int) and len(v) != want):
            n = "at least 1" if isinstance(want, str) else str(want)
            raise ConfigError(f"{path} must have {n} entries, got {len(v)}")
        out = [self._check(x, f"{path}[{i}]", top, axis + 1) for i, x in enumerate(v)]
        if axis + 1 < len(self.shape) and len({len(r) for r in out}) > 1:
            lens = [len(r) for r in out]
            raise ConfigError(f"{top}: the rows must have equal lengths, got {lens}")
        return out


@dataclass(frozen=True)
class Tuple:
    """A fixed-length array with one type per position (``["cos", 2]``)."""

    items: tuple[Any, ...]

    def describe(self) -> str:
        return "[" + ", ".join(t.describe() for t in self.items) + "]"

    def check(self, v: Any, path: str) -> list[Any]:
        if not isinstance(v, list) or len(v) != len(self.items):
            raise _bad(path, v, f"an array {self.describe()}")
        pairs = enumerate(zip(self.items, v, strict=True))
        return [t.check(x, f"{path}[{i}]") for i, (t, x) in pairs]


@dataclass(frozen=True)
class ListOf:
    """An array of ``min_len`` or more items of one type."""

    item: Any
    min_len: int = 1

    def describe(self) -> str:
        return f"array of {self.item.describe()}"

    def check(self, v: Any, path: str) -> list[Any]:
        if not isinstance(v, list):
            raise _bad(path, v, f"an {self.describe()}")
        if len(v) < self.min_len:
            raise ConfigError(f"{path} must have at least {self.min_len} entries, got {len(v)}")
        return [self.item.check(x, f"{path}[{i}]") for i, x in enumerate(v)]


# --- tables ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Key:
    """One key: its type, its default (a value, ``None`` for "absent", a function of the raw
    table, or :data:`REQUIRED`), a help text, the default in words when it is computed, and an
    example value for required keys."""

    type: Any
    help: str
    default: Any = REQUIRED
    default_doc: str | None = None
    example: Any = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


#: A check of several keys: ``(raw table, validated table, dotted path)``; raises ConfigError.
Check = Callable[[dict[str, Any], dict[str, Any], str], None]


@dataclass(frozen=True)
class Table:
    """A TOML table. With ``tag``, the value of that key picks one of ``variants``, whose keys
    are added to the common ``keys``."""

    keys: dict[str, Key]
    tag: str | None = None
    variants: dict[str, dict[str, Key]] = field(default_factory=dict)
    checks: tuple[Check, ...] = ()

    def describe(self) -> str:
        return "table"

    def allowed(self, variant: str | None) -> dict[str, Key]:
        return {**self.keys, **(self.variants.get(variant, {}) if variant else {})}

    def check(self, v: Any, path: str) -> dict[str, Any]:
        if not isinstance(v, dict):
            raise ConfigError(f"{path or 'the configuration'} must be a table, got {show(v)}")
        variant = None
        if self.tag is not None:
            k = self.keys[self.tag]
            variant = (
                k.type.check(v[self.tag], _join(path, self.tag)) if self.tag in v else k.default
            )
        allowed = self.allowed(variant)
        for name in v:
            if name not in allowed:
                raise self._unknown(name, path, variant, allowed)
        # what was written first, then what is missing: a typo deep inside [gait] is the
        # message, not the absent [swimmer] table
        present = {k: t.type.check(v[k], _join(path, k)) for k, t in allowed.items() if k in v}
        out: dict[str, Any] = {}
        for name, key in allowed.items():
            where = _join(path, name)
            if name in v:
                out[name] = present[name]
            elif key.required:
                kind = "table" if isinstance(key.type, Table) else "key"
                shown = f"[{where}]" if kind == "table" else where
                raise ConfigError(f"missing {kind} {shown} ({key.help})")
            elif isinstance(key.type, Table):
                out[name] = key.type.check({}, where)
            elif callable(key.default):
                out[name] = key.default(v)
            else:
                out[name] = copy.deepcopy(key.default)
        for chk in self.checks:
            chk(v, out, path)
        return out

    def _unknown(
        self, name: str, path: str, variant: str | None, allowed: dict[str, Key]
    ) -> ConfigError:
        where = _join(path, name)
        if self.tag is not None:
            owners = [t for t, ks in self.variants.items() if name in ks]
            if owners:
                tag = _join(path, self.tag)
                tags = " or ".join(f"{tag} = {json.dumps(t)}" for t in owners)
                return ConfigError(
                    f"{where} does not apply to {tag} = {json.dumps(variant)} (only to {tags})"
                )
        close = difflib.get_close_matches(name, list(allowed), n=1, cutoff=0.6)
        if close:
            return ConfigError(f"unknown key {where}; did you mean {_join(path, close[0])}?")
        names = ", ".join(allowed)
        return ConfigError(f"unknown key {where}; {path or 'the configuration'} takes {names}")

    def example(self, path: str = "", variants: dict[str, str] | None = None) -> dict[str, Any]:
        """The required keys (recursively) with their example values; ``variants`` picks a
        variant by the dotted path of its tag (``{"gait.type": "ellipse"}``)."""
        chosen = variants or {}
        out: dict[str, Any] = {}
        keys = dict(self.keys)
        if self.tag is not None and _join(path, self.tag) in chosen:
            out[self.tag] = chosen[_join(path, self.tag)]
            keys.update(self.variants[out[self.tag]])
        for name, key in keys.items():
            where = _join(path, name)
            if isinstance(key.type, Table) and (
                key.required or any(_under(c, where) for c in chosen)
            ):
                out[name] = key.type.example(where, chosen)
            elif key.required:
                out[name] = copy.deepcopy(key.example)
        return out


def _under(path: str, table: str) -> bool:
    return path.startswith(table + ".")


class Entry(NamedTuple):
    """One key of a schema: its dotted path and :class:`Key`, and, for a key of some variants
    only, the dotted path of the tag and the values that admit it."""

    path: str
    key: Key
    tag: str | None = None
    values: tuple[str, ...] = ()


@dataclass(frozen=True)
class Schema:
    """The configuration of one command: a root :class:`Table`, its help, and checks of keys in
    different tables."""

    command: str
    root: Table
    help: str = ""

    def validate(self, cfg: Any) -> dict[str, Any]:
        """``cfg`` checked, with every default filled in; raises :class:`ConfigError`."""
        return self.root.check(cfg, "")

    def load(self, path: str | Path) -> dict[str, Any]:
        """Reads, parses and validates a TOML file; every failure names the file."""
        p = Path(path)
        try:
            text = p.read_text()
        except (OSError, UnicodeDecodeError) as e:
            why = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
            raise ConfigError(f"cannot read the configuration {p}: {why}") from None
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{p} is not valid TOML: {e}") from None
        if not raw:
            raise ConfigError(f"{p} is empty; see `swimrs {self.command} --help` for its keys")
        try:
            return self.validate(raw)
        except ConfigError as e:
            raise ConfigError(f"{p}: {e}") from None

    def example(self, variants: dict[str, str] | None = None) -> dict[str, Any]:
        """A minimal valid configuration: the required tables and keys only, with the variants
        picked by ``variants`` (``{"gait.type": "samples"}``) and their required keys."""
        return self.root.example("", variants)

    def walk(self) -> Iterator[Entry]:
        """Every key, tables included, depth first."""
        yield from _walk(self.root, "")

    def tags(self) -> dict[str, tuple[str, ...]]:
        """The dotted path of every tag (``"gait.type"``) and the variants it picks, in the
        order of :meth:`walk`."""
        tables = [("", self.root)]
        tables += [(e.path, e.key.type) for e in self.walk() if isinstance(e.key.type, Table)]
        return {_join(p, t.tag): tuple(t.variants) for p, t in tables if t.tag is not None}

    def describe(self) -> str:
        """The keys, one line each, for ``--help``."""
        lines = []
        for e in self.walk():
            key = e.key
            if isinstance(key.type, Table):
                lines.append(f"[{e.path}]{'' if key.required else ' (optional)'}: {key.help}")
                continue
            if key.required:
                dflt = "required"
            elif key.default_doc is not None:
                dflt = f"default: {key.default_doc}"
            else:
                dflt = "optional" if key.default is None else f"default {show(key.default)}"
            when = f" (with {e.tag} = {' | '.join(map(json.dumps, e.values))})" if e.tag else ""
            lines.append(f"  {e.path}{when}: {key.help}; {key.type.describe()}, {dflt}")
        return "\n".join(lines)


def _walk(t: Table, path: str) -> Iterator[Entry]:
    entries = [Entry(_join(path, name), key) for name, key in t.keys.items()]
    shared: dict[tuple[str, int], tuple[Key, list[str]]] = {}
    for value, keys in t.variants.items():
        for name, key in keys.items():
            shared.setdefault((name, id(key)), (key, []))[1].append(value)
    tag = _join(path, t.tag or "")
    entries += [Entry(_join(path, n), k, tag, tuple(vs)) for (n, _), (k, vs) in shared.items()]
    for e in entries:
        yield e
        if isinstance(e.key.type, Table):
            yield from _walk(e.key.type, e.path)
