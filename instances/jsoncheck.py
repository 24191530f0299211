"""Typed access to parsed JSON with errors that name the file and the key path (``nodes[3].parcel_kg``)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from truckdrone.instances.atomic import write_text_atomic
from truckdrone.instances.fields import read_text
from truckdrone.energy.errors import FormatError


def load_json(path) -> object:
    """Parse the JSON file ``path`` (read by :func:`instances.fields.read_text`: UTF-8, a byte-order mark dropped).

    Syntax errors name the line; ``NaN``, ``Infinity`` and a number too large
    for a double (``1e400``, which Python would read as infinity) are refused,
    the last naming its key path and line.
    """
    path = Path(path)
    text = read_text(path)
    overflowed: list[str] = []

    def parse_float(literal: str) -> float:
        value = float(literal)
        if math.isinf(value):
            overflowed.append(literal)
        return value

    try:
        doc = json.loads(text, parse_constant=_reject_constant, parse_float=parse_float)
    except json.JSONDecodeError as exc:
        raise FormatError(path, f"invalid JSON: {exc.msg} (column {exc.colno})", exc.lineno) from None
    except ValueError as exc:
        line = next((k for k, text in enumerate(text.splitlines(), 1) if _CONSTANT.search(text)), None)
        raise FormatError(path, str(exc), line) from None
    if overflowed:
        literal = overflowed[0]
        number = re.compile(rf"(?<![\w.+-]){re.escape(literal)}(?![\w.])")
        line = next((k for k, text in enumerate(text.splitlines(), 1) if number.search(text)), None)
        raise FormatError(path, f"{literal} is too large in magnitude for a number (at most about 1.8e308)", line,
                          _infinite_key(doc))
    return doc


def _infinite_key(doc) -> str:
    """Key path of the first infinite number of a parsed document, in document order."""
    stack = [("", doc)]
    while stack:
        key, value = stack.pop()
        if isinstance(value, float) and math.isinf(value):
            return key or "(document)"
        if isinstance(value, dict):
            stack.extend(reversed([(_join(key, str(k)), v) for k, v in value.items()]))
        elif isinstance(value, list):
            stack.extend(reversed([(f"{key}[{i}]", v) for i, v in enumerate(value)]))
    return "(document)"


_CONSTANT = re.compile(r'(?<![\w"])(NaN|-?Infinity)(?![\w"])')


def _reject_constant(name: str):
    raise ValueError(f"{name} is not valid JSON; write null for an unlimited value")


class Checker:
    """Reads values out of a parsed document; every failure is a :class:`FormatError` with the key path."""

    def __init__(self, path):
        self.path = Path(path)

    def fail(self, key: str, message: str):
        raise FormatError(self.path, message, field=key or "(document)")

    def header(self, doc, fmt: str, version: int) -> None:
        """``format`` and ``version`` of a document."""
        if not isinstance(doc, dict):
            self.fail("", f"must be a JSON object, got {_kind(doc)}")
        if doc.get("format") != fmt:
            self.fail("format", f"must be {fmt!r}, got {doc.get('format')!r}")
        given = doc.get("version")
        if isinstance(given, bool) or not isinstance(given, int):
            self.fail("version", f"must be an integer, got {given!r}")
        if given != version:
            self.fail("version", f"version {given} is not supported (this reader knows version {version})")

    def object(self, value, key: str, required=(), optional=()) -> dict:
        """A JSON object whose keys are all in ``required`` ∪ ``optional`` and include ``required``."""
        if not isinstance(value, dict):
            self.fail(key, f"must be an object, got {_kind(value)}")
        allowed = set(required) | set(optional)
        for k in value:
            if k not in allowed:
                self.fail(_join(key, k), f"unknown key; allowed here: {', '.join(sorted(allowed))}")
        for k in required:
            if k not in value:
                self.fail(_join(key, k), "missing required key")
        return value

    def list(self, value, key: str, min_len: int = 0) -> list:
        if not isinstance(value, list):
            self.fail(key, f"must be a list, got {_kind(value)}")
        if len(value) < min_len:
            self.fail(key, f"must hold at least {min_len} entries, got {len(value)}")
        return value

    def string(self, value, key: str, choices=None) -> str:
        if not isinstance(value, str):
            self.fail(key, f"must be a string, got {_kind(value)}")
        if choices is not None and value not in choices:
            self.fail(key, f"must be one of {', '.join(map(repr, choices))}, got {value!r}")
        return value

    def boolean(self, value, key: str) -> bool:
        if not isinstance(value, bool):
            self.fail(key, f"must be true or false, got {_kind(value)}")
        return value

    def integer(self, value, key: str, minimum: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"must be an integer, got {_kind(value)}")
        if minimum is not None and value < minimum:
            self.fail(key, f"must be at least {minimum}, got {value}")
        return value

    def number(self, value, key: str, minimum: float | None = 0.0, positive: bool = False,
               null_is_inf: bool = False) -> float:
        """A finite number, at least ``minimum`` (None: any); NaN and ±∞ are refused.

        With ``null_is_inf``, ``null`` (and +∞, as a default taken from a
        dataclass field) is ∞.
        """
        if value is None and null_is_inf:
            return math.inf
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, f"must be a number, got {_kind(value)}")
        try:
            value = float(value)
        except OverflowError:
            self.fail(key, "the integer is too large in magnitude for a number (at most about 1.8e308)")
        if not (math.isfinite(value) or (null_is_inf and value == math.inf)):
            self.fail(key, f"must be a finite number, got {value}")
        if minimum is not None and value < minimum:
            self.fail(key, f"must be at least {minimum:g}, got {value:g}")
        if positive and value <= 0:
            self.fail(key, f"must be positive, got {value:g}")
        return value

    def matrix(self, value, key: str, sizes: tuple[int, ...]) -> np.ndarray:
        """A square matrix of finite non-negative numbers whose size is one of ``sizes``."""
        rows = self.list(value, key)
        n = len(rows)
        if n not in sizes:
            self.fail(key, f"must have {' or '.join(map(str, sizes))} rows, got {n}")
        out = np.empty((n, n))
        for i, row in enumerate(rows):
            self.list(row, f"{key}[{i}]")
            if len(row) != n:
                self.fail(f"{key}[{i}]", f"must have {n} entries, got {len(row)}")
            for j, v in enumerate(row):
                out[i, j] = self.number(v, f"{key}[{i}][{j}]")
        return out


def _join(key: str, sub: str) -> str:
    return f"{key}.{sub}" if key else sub


def _kind(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return f"the number {value}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, list):
        return "a list"
    return "an object"


def to_json_value(x, all_non_finite_null: bool = False):
    """Plain JSON values: numpy scalars and arrays to Python, +∞ to ``null``.

    The one JSON sanitiser of the package.  Files keep NaN and −∞ out
    (``ValueError``); reports (``all_non_finite_null``, the command line's
    ``--json``) write every non-finite number as ``null``.
    """
    if isinstance(x, np.ndarray):
        x = x.tolist()
    if isinstance(x, (list, tuple)):
        return [to_json_value(v, all_non_finite_null) for v in x]
    if isinstance(x, dict):
        return {str(k): to_json_value(v, all_non_finite_null) for k, v in x.items()}
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        if math.isfinite(x):
            return x
        if all_non_finite_null or (math.isinf(x) and x > 0):
            return None
        raise ValueError(f"cannot write {x} as JSON")
    if isinstance(x, np.generic):
        return x.item()
    return x


def dumps(doc, indent: int = 0) -> str:
    """JSON text with one key per line; lists of numbers and small flat objects stay on one line."""
    pad, inner = "  " * indent, "  " * (indent + 1)
    if isinstance(doc, dict):
        if not doc:
            return "{}"
        flat = all(not isinstance(v, (dict, list)) or not v for v in doc.values())
        if flat:
            one = json.dumps(doc, allow_nan=False)
            if len(one) <= 100:
                return one
        items = [f"{inner}{json.dumps(str(k))}: {dumps(v, indent + 1)}" for k, v in doc.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(doc, list):
        if all(not isinstance(v, (dict, list)) for v in doc):
            return json.dumps(doc, allow_nan=False)
        return "[\n" + ",\n".join(inner + dumps(v, indent + 1) for v in doc) + "\n" + pad + "]"
    return json.dumps(doc, allow_nan=False)


def write_json(path, doc) -> Path:
    """Write ``doc`` to ``path`` atomically: on any error no partial file is left behind."""
    path = Path(path)
    text = dumps(doc) + "\n"
    return write_text_atomic(path, text)
