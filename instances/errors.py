"""Errors raised by the readers: each names the file, the line and the field."""

from __future__ import annotations

from pathlib import Path

from truckdrone.energy.errors import InputError


class FormatError(InputError):
    """A file does not follow its format.

    Parameters
    ----------
    path : str or Path
        The file.
    message : str
        What is wrong.
    line : int, optional
        1-based line number.
    field : str, optional
        Column or key name.
    """

    def __init__(self, path, message: str, line: int | None = None, field: str | None = None):
        self.path = str(path)
        self.line = line
        self.field = field
        where = self.path + (f", line {line}" if line is not None else "") + (f", field {field!r}" if field else "")
        super().__init__(f"{where}: {message}")


class SolutionError(FormatError):
    """A solution file is well formed but names nodes, drones or sorties that cannot exist."""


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
