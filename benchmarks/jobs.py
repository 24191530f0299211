"""Running a benchmark's independent runs on a pool of processes."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Iterator, Sequence


def iter_jobs(fn: Callable, jobs: Sequence, workers: int) -> Iterator:
    """``fn`` over ``jobs`` on ``workers`` processes (one: in this process), results in job order as they come."""
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            yield from pool.map(fn, jobs)
        return
    for job in jobs:
        yield fn(job)


def map_jobs(fn: Callable, jobs: Sequence, workers: int) -> list:
    """``fn`` over ``jobs`` in order, on ``workers`` processes (one: in this process)."""
    return list(iter_jobs(fn, jobs, workers))
