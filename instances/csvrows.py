"""Reading comma-separated rows with line numbers, comments and padded fields."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

from truckdrone.energy.errors import FormatError


def rows(path: Path, comment: str = "%") -> Iterator[tuple[int, list[str]]]:
    """Yield ``(line_number, fields)`` of each non-empty, non-comment line.

    Fields are stripped; trailing empty fields (from trailing commas) are
    dropped.  Undecodable bytes raise :class:`FormatError`.
    """
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise FormatError(path, f"not a text file ({exc.reason})") from None
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or (comment and stripped.startswith(comment)):
            continue
        fields = [f.strip() for f in stripped.split(",")]
        while fields and fields[-1] == "":
            fields.pop()
        yield number, fields
