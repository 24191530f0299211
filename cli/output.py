"""Printing results: JSON documents or readable text."""

from __future__ import annotations

import json
import math
import sys

import numpy as np


def to_jsonable(obj):
    """Convert numpy scalars/arrays and non-finite floats into JSON-safe values."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit(result, as_json: bool) -> None:
    """Print ``result``: one JSON document with ``as_json``, else readable text.

    ``result`` may carry a ``"_text"`` key (the readable form); it is never
    part of the JSON document.
    """
    if isinstance(result, dict) and "_text" in result:
        text = result["_text"]
        result = {k: v for k, v in result.items() if k != "_text"}
    else:
        text = None
    if as_json:
        json.dump(to_jsonable(result), sys.stdout, indent=2)
        sys.stdout.write("\n")
        return
    if text is not None:
        print(text)
    elif isinstance(result, list):
        for row in result:
            print(_line(row))
    elif isinstance(result, dict):
        width = max((len(str(k)) for k in result), default=0)
        for k, v in result.items():
            print(f"{str(k):<{width}}  {_fmt(v)}")
    else:
        print(result)


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _line(row):
    if isinstance(row, dict):
        return "  ".join(f"{k}={_fmt(v)}" for k, v in row.items())
    return str(row)
