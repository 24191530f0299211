"""Checks the readers share; their errors (:class:`FormatError`) name the file, the line and the field."""

from __future__ import annotations

from pathlib import Path

from truckdrone.energy.errors import FormatError


def require_file(path: Path, what: str) -> Path:
    """``path`` if it is a file, else a :class:`FormatError` naming what was expected."""
    if not path.is_file():
        raise FormatError(path, f"missing {what}")
    return path


def parse_number(path, line: int, field: str, text: str, kind=float):
    """``kind(text)`` or a :class:`FormatError` naming file, line and field."""
    try:
        value = kind(text)
    except ValueError:
        raise FormatError(path, f"{text!r} is not {'an integer' if kind is int else 'a number'}", line, field) from None
    if kind is float and value != value:
        raise FormatError(path, "NaN is not allowed", line, field)
    return value
