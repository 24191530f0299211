"""Checks the readers share; their errors (:class:`FormatError`) name the file, the line and the field."""

from __future__ import annotations

import math
from pathlib import Path

from truckdrone.energy.errors import FormatError

BOM = "\ufeff"
"""The UTF-8 byte-order mark some editors put at the start of a file; every reader drops it."""


def require_file(path: Path, what: str) -> Path:
    """``path`` if it is a file, else a :class:`FormatError` naming what was expected."""
    if not path.is_file():
        raise FormatError(path, f"missing {what}")
    return path


def read_text(path) -> str:
    """The text of ``path`` decoded as UTF-8, a leading byte-order mark dropped.

    The one place every text reader decodes its file, so that all of them
    accept the same bytes.  A file that is missing, a folder or unreadable,
    and a byte that is not UTF-8 (naming its line) raise :class:`FormatError`.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise FormatError(path, "no such file") from None
    except IsADirectoryError:
        raise FormatError(path, "is a folder, not a file") from None
    except OSError as exc:
        raise FormatError(path, f"cannot be read ({exc.strerror or exc})") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise FormatError(path, f"not UTF-8 text (byte 0x{data[exc.start]:02x}: {exc.reason})", line) from None


def parse_number(path, line: int, field: str, text: str, kind=float, allow_infinity: bool = False):
    """``kind(text)``, a finite number, or a :class:`FormatError` naming file, line and field.

    ``inf``, ``nan`` and literals beyond the largest double (``1e400``) are
    refused; ``allow_infinity`` admits ±∞ (written ``inf``, ``Infinity`` or
    too large) for a field where it means "no limit".
    """
    try:
        value = kind(text)
    except ValueError:
        raise FormatError(path, f"{text!r} is not {'an integer' if kind is int else 'a number'}", line, field) from None
    if kind is float and not math.isfinite(value) and not (allow_infinity and math.isinf(value)):
        raise FormatError(path, f"{text!r} is not a finite number", line, field)
    return value
