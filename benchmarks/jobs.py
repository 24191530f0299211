"""Running a benchmark's independent runs on a pool of processes."""

from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Iterator, Sequence

PROGRESS_S = 5.0
"""Seconds between progress lines on stderr."""


def iter_jobs(fn: Callable, jobs: Sequence, workers: int) -> Iterator:
    """``fn`` over ``jobs`` on ``workers`` processes (one: in this process), results in job order as they come."""
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            yield from pool.map(fn, jobs)
        return
    for job in jobs:
        yield fn(job)


def map_jobs(fn: Callable, jobs: Sequence, workers: int, desc: str | None = None) -> list:
    """``fn`` over ``jobs`` in order, on ``workers`` processes (one: in this process).

    With ``desc``, a line ``[elapsed] desc: k/N runs`` on stderr every :data:`PROGRESS_S` seconds and at the end.
    """
    out = []
    started = shown = time.perf_counter()
    for result in iter_jobs(fn, jobs, workers):
        out.append(result)
        now = time.perf_counter()
        if desc is not None and (now - shown >= PROGRESS_S or len(out) == len(jobs)):
            shown = now
            print(f"[{now - started:7.1f} s] {desc}: {len(out)}/{len(jobs)} runs", file=sys.stderr, flush=True)
    return out
