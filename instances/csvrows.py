"""Reading comma-separated rows with line numbers, comments and padded fields."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

from truckdrone.instances.fields import read_text


def rows(path: Path, comment: str = "%") -> Iterator[tuple[int, list[str]]]:
    """Yield ``(line_number, fields)`` of each non-empty, non-comment line.

    Fields are stripped; trailing empty fields (from trailing commas) are
    dropped.  The text is read by :func:`instances.fields.read_text` (UTF-8,
    a byte-order mark dropped, undecodable bytes a :class:`FormatError`).
    """
    for number, line in enumerate(read_text(path).splitlines(), start=1):
        stripped = line.strip()
        if not stripped or (comment and stripped.startswith(comment)):
            continue
        fields = [f.strip() for f in stripped.split(",")]
        while fields and fields[-1] == "":
            fields.pop()
        yield number, fields
