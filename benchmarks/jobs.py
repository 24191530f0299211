"""Running a benchmark's independent runs on a pool of processes."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Sequence


def map_jobs(fn: Callable, jobs: Sequence, workers: int) -> list:
    """``fn`` over ``jobs`` in order, on ``workers`` processes (one: in this process)."""
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            return list(pool.map(fn, jobs))
    return [fn(j) for j in jobs]
