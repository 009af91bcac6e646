"""The scene schema as data: every key of a scene file is a ``Key`` (name, type, default, allowed values or
range, unit, meaning), the keys of one table a ``Table``, and a table whose keys depend on its ``kind`` (or
``shape``) a ``Choice`` of tables. ``Reader`` reads a TOML table through them: the checks and the error
messages come from the declaration (``[material.E] must be > 0, got -1.0``), and ``ancfgen.scene.docs``
renders the same declarations into docs/scenes.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, NoReturn


class SceneError(ValueError):
    """A scene value is missing, unknown or impossible; the message names the file and the key."""


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()  # the default of a key that must be given

# key types: how the reader converts a TOML value, and the word the docs show
NUMBER, INTEGER, STRING, BOOL = "number", "integer", "string", "bool"
VECTOR = "list of numbers"
NUMBER_OR_VECTOR = "number or list of numbers"  # e.g. an angular velocity: planar a number, spatial a 3-vector
MATRIX = "list of lists of numbers"  # ``size`` rows of ``size`` numbers each
COUNTS = "integer, [n_x, n_y] or [n_x, n_y, n_z]"  # elements along a line, or per direction of a surface or solid
STRINGS = "list of strings"
TABLE = "table"
NODES = "nodes"  # "all" or a non-empty list of indices (of nodes, or of elements)
DIM = "as many as the element's dimension"  # the size of a vector that the element decides (Scene.validate)


def alternatives(values) -> str:
    """The values quoted and joined: 'a', 'b' or 'c'."""
    quoted = [repr(v) for v in values]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]


@dataclass(frozen=True)
class Key:
    """One key of a scene table. ``default``: REQUIRED, None (optional, no value) or the value taken when the
    key is absent. ``low``/``high``: the range (``closed``: which ends belong to it, e.g. "low" for >=);
    ``choices``: the allowed strings; ``size``: the number of components of a list (an int, checked when
    read, or words for a size that the element or another key decides, e.g. DIM, checked by Scene.validate)."""

    name: str
    type: str
    meaning: str
    default: Any = REQUIRED
    unit: str = ""
    choices: tuple[str, ...] = ()
    low: float | None = None
    high: float | None = None
    closed: tuple[str, ...] = ()  # "low" and/or "high"
    size: int | str | None = None
    choice: Choice | None = None  # a TABLE key whose table is one of these forms (e.g. a profile)

    @property
    def required(self) -> bool:
        """The key must be given (no default)."""
        return self.default is REQUIRED

    def allowed(self) -> str:
        """The allowed values in words: "> 0", "[0, 1]", "'full' or 'modified'", "2 components", ""."""
        if self.choices:
            return alternatives(self.choices)
        if self.low is not None and self.high is not None:
            lo, hi = ("[" if "low" in self.closed else "("), ("]" if "high" in self.closed else ")")
            return f"{lo}{self.low}, {self.high}{hi}"
        if self.low is not None:
            return f"{'>=' if 'low' in self.closed else '>'} {self.low}"
        if self.high is not None:
            return f"{'<=' if 'high' in self.closed else '<'} {self.high}"
        if isinstance(self.size, int):
            return f"{self.size} x {self.size}" if self.type == MATRIX else f"{self.size} components"
        return self.size or ""

    def violation(self, v) -> str | None:
        """Why the (well-typed) value ``v`` is not allowed, or None."""
        if self.choices and v not in self.choices:
            return f"must be one of {alternatives(self.choices)}, got {v!r}"
        low_ok = self.low is None or (v >= self.low if "low" in self.closed else v > self.low)
        high_ok = self.high is None or (v <= self.high if "high" in self.closed else v < self.high)
        if low_ok and high_ok:
            return None
        word = "lie in" if self.low is not None and self.high is not None else "be"
        return f"must {word} {self.allowed()}, got {v}"


@dataclass(frozen=True)
class Table:
    """The keys of one TOML table (or of one form of a Choice: ``when`` says which, e.g. 'kind = "line"')."""

    name: str
    keys: tuple[Key, ...]
    meaning: str = ""
    when: str = ""
    record: Callable[..., Any] | None = None  # what a read builds from the values (by key name)

    def key(self, name: str) -> Key:
        """The key called ``name``."""
        return next(k for k in self.keys if k.name == name)

    @property
    def names(self) -> set[str]:
        """The names of its keys."""
        return {k.name for k in self.keys}


@dataclass(frozen=True)
class Choice:
    """A table whose keys depend on the value of its ``by`` key (``kind``): one Table per value."""

    name: str
    forms: Mapping[str, Table]
    meaning: str = ""
    by: str = "kind"
    default: str | None = None  # the form when ``by`` is absent (None: it must be given)
    noun: str = ""  # an unknown value is "unknown <noun> 'x'; known: [...]" (default: "must be one of ...")


def keys_of(cls: type, notes: Mapping[str, Key] = {}) -> tuple[Key, ...]:
    """The rows of a settings dataclass, generated from its fields: name, type and default from the field,
    meaning, unit and range from ``notes`` (a Key per field name; a field without one is documented by
    its class). The reader reads such a table "by type"."""
    types = {"float": NUMBER, "int": INTEGER, "bool": BOOL, "str": STRING, "float | None": NUMBER}
    out = []
    for f in dataclasses.fields(cls):
        if f.default is dataclasses.MISSING and f.default_factory is not dataclasses.MISSING:
            continue  # a nested record, not a key
        note = notes.get(f.name, Key(f.name, "", f"see {cls.__module__}.{cls.__name__}"))
        default = REQUIRED if f.default is dataclasses.MISSING else f.default
        out.append(dataclasses.replace(note, name=f.name, type=types[str(f.type)], default=default))
    return tuple(out)


@dataclass(frozen=True)
class Reader:
    """Typed access to the TOML tables of one scene file, with errors that name the file and the key."""

    source: str

    def fail(self, key: str, why: str) -> NoReturn:
        """Raise the SceneError ``<file>: [<key>] <why>``."""
        raise SceneError(f"{self.source}: [{key}] {why}")

    def only(self, data: dict, where: str, allowed: set[str]) -> None:
        """Fail on a key of ``data`` not in ``allowed``, naming the allowed ones."""
        extra = set(data) - allowed
        if extra:
            self.fail(where, f"unknown key(s) {sorted(extra)}; allowed: {sorted(allowed)}")

    def table(self, data: dict, where: str, required: bool = True) -> dict:
        """The sub-table ``data[last part of where]`` ({} when absent and not required)."""
        value = data.get(where.rsplit(".", 1)[-1])
        if value is None:
            if required:
                self.fail(where, "missing table")
            return {}
        if not isinstance(value, dict):
            self.fail(where, "must be a table")
        return value

    def array(self, data: dict, name: str) -> list[dict]:
        """The array of tables ``data[name]`` ([] when absent)."""
        v = data.get(name, [])
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            self.fail(name, "must be an array of tables ([[" + name + "]])")
        return v

    def read(self, table: Table, data: dict, where: str, extra: Iterable[str] = ()) -> dict[str, Any]:
        """Every key of ``table`` from ``data`` (unknown keys refused; ``extra``: keys read elsewhere, e.g.
        the ``kind``), by name."""
        self.only(data, where, table.names | set(extra))
        return {k.name: self.value(data, k, f"{where}.{k.name}" if where != "scene" else k.name)
                for k in table.keys}

    def form(self, choice: Choice, data: dict, where: str) -> tuple[str, Table]:
        """The value of the choice's ``by`` key and its table."""
        by = Key(choice.by, STRING, "", default=REQUIRED if choice.default is None else choice.default)
        kind = self.value(data, by, f"{where}.{choice.by}")
        if kind not in choice.forms:
            self.fail(f"{where}.{choice.by}", f"unknown {choice.noun} {kind!r}; known: {sorted(choice.forms)}"
                      if choice.noun else f"must be one of {alternatives(choice.forms)}, got {kind!r}")
        return kind, choice.forms[kind]

    def record(self, choice: Choice, data: dict, where: str) -> Any:
        """The record of the form that ``data`` chooses, built from its keys."""
        _, form = self.form(choice, data, where)
        return self.build(form, data, where, {choice.by})

    def build(self, table: Table, data: dict, where: str, extra: Iterable[str] = ()) -> Any:
        """``table.record`` built from the keys of ``data`` (read as ``read`` does)."""
        assert table.record is not None, f"scene schema: [{where}] ({table.when or table.name}) builds no record"
        values = self.read(table, data, where, extra)
        try:
            return table.record(**values)
        except SceneError:
            raise
        except ValueError as why:  # a record that checks its values together (e.g. a profile's start and end)
            self.fail(where, str(why))

    def value(self, data: dict, key: Key, where: str) -> Any:
        """``data[key.name]`` converted and checked as the key says (its default when absent)."""
        if key.name not in data:
            if key.required:
                self.fail(where, "missing value")
            return key.default
        v = data[key.name]
        if key.type == NUMBER:
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                self.fail(where, f"must be a finite number, got {v!r}")
            out: Any = float(v)
        elif key.type == INTEGER:
            if isinstance(v, bool) or not isinstance(v, int):
                self.fail(where, f"must be an integer, got {v!r}")
            out = v
        elif key.type == STRING:
            if not isinstance(v, str):
                self.fail(where, f"must be a string, got {v!r}")
            out = v
        elif key.type == BOOL:
            if not isinstance(v, bool):
                self.fail(where, f"must be true or false, got {v!r}")
            out = v
        elif key.type == NUMBER_OR_VECTOR:
            if not isinstance(v, list):
                return self.value(data, dataclasses.replace(key, type=NUMBER), where)
            return self.value(data, dataclasses.replace(key, type=VECTOR), where)
        elif key.type == VECTOR:
            if not isinstance(v, list) or not v or not all(
                    isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in v):
                self.fail(where, f"must be a list of finite numbers, got {v!r}")
            if isinstance(key.size, int) and len(v) != key.size:
                self.fail(where, f"expected {key.size} components, got {len(v)}")
            return tuple(float(x) for x in v)
        elif key.type == MATRIX:
            n = key.size
            if not (isinstance(v, list) and len(v) == n and all(
                    isinstance(row, list) and len(row) == n and all(
                        isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in row)
                    for row in v)):
                self.fail(where, f"must be {n} lists of {n} finite numbers, got {v!r}")
            return tuple(tuple(float(x) for x in row) for row in v)
        elif key.type == COUNTS:
            counts = v if isinstance(v, list) else [v]
            if not (len(counts) in (1, 2, 3) and all(isinstance(n, int) and not isinstance(n, bool) for n in counts)
                    and (isinstance(v, int) or len(counts) > 1)):
                self.fail(where, f"must be an integer, two integers [n_x, n_y] for a surface or three [n_x, n_y, "
                          f"n_z] for a solid, got {v!r}")
            for n in counts:
                why = key.violation(n)
                if why:
                    self.fail(where, why)
            return v if isinstance(v, int) else tuple(v)
        elif key.type == STRINGS:
            if not isinstance(v, list) or not v or not all(isinstance(w, str) for w in v):
                self.fail(where, f"must be a non-empty list of strings, got {v!r}")
            out = tuple(v)
        elif key.type == TABLE:
            if not isinstance(v, dict):
                self.fail(where, "must be a table")
            return dict(v) if key.choice is None else self.record(key.choice, v, where)
        elif key.type == NODES:
            if v == "all":
                return None
            if not (isinstance(v, list) and v and all(isinstance(n, int) and not isinstance(n, bool) for n in v)):
                self.fail(where, f"must be 'all' or a non-empty list of indices, got {v!r}")
            return tuple(v)
        else:
            raise TypeError(f"scene schema: key {where} has no reader for type {key.type!r}")
        why = key.violation(out) if key.type != STRINGS else None
        if why:
            self.fail(where, why)
        return out
