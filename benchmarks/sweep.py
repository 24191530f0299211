"""The sweep runner every benchmark shares: a table of cases in, a validated CSV out.

A *sweep* is a :class:`pandas.DataFrame` of cases, one row per case, with a
unique ``case_id`` column and any parameter columns.  A *task* is a
module-level function ``task(params: dict) -> list[dict]`` that runs one case
and returns its result rows (one case may give several rows, e.g. one per
re-evaluation model).  A *validate* hook ``validate(params, rows) -> None``
re-checks the rows of a case (for routing benchmarks: the independent
evaluator :func:`routing.evaluate.evaluate` on the solution the rows describe)
and raises when they are wrong.

:func:`run_sweep` runs every case not yet in the output CSV, validates its
rows where they were produced and appends them, parameters first, to the CSV
in one write per case; a case that fails (task or validation) is not written,
so running the sweep again retries it and skips everything else (resumable).

Executors
---------
``"local"``
    ``workers = 1`` runs the cases in this process, in order; ``workers > 1``
    a :class:`concurrent.futures.ProcessPoolExecutor` (spawned processes).
``"dask"``
    The same cases on a Dask cluster: the scheduler at ``scheduler`` (e.g.
    ``tcp://10.0.0.5:8786``) or, when none is given, a
    :class:`distributed.LocalCluster` of ``workers`` single-threaded worker
    processes.  Needs the optional extra ``truckdrone[dask]``.

A case's rows depend only on its parameters (tasks take their seeds from the
case table), so both executors write the same rows; only the order of the
rows in the CSV follows completion.  :func:`run_sweep` returns the rows of the
requested cases in case order.

Progress goes to stderr: a :mod:`tqdm` bar when tqdm is installed, else a
one-line counter.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

import pandas as pd

from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output

CASE_ID = "case_id"
"""Name of the case identifier column."""

EXECUTORS = ("local", "dask")

Task = Callable[[dict], list]
Validate = Callable[[dict, list], None]


class SweepError(RuntimeError):
    """Some cases failed (task error or validation); the others were written."""

    def __init__(self, failures: dict[str, str]):
        self.failures = dict(failures)
        lines = [f"{len(failures)} case(s) failed and were not written:"]
        lines += [f"  {cid}: {msg.strip().splitlines()[-1] if msg.strip() else msg}" for cid, msg in failures.items()]
        super().__init__("\n".join(lines))


@dataclass(frozen=True)
class CaseOutcome:
    """What one case gave: its rows, or the error that stopped it."""

    case_id: str
    rows: list = field(default_factory=list)
    error: str | None = None
    runtime_s: float = 0.0


def check_cases(cases: pd.DataFrame) -> pd.DataFrame:
    """The case table with ``case_id`` as strings; :class:`InputError` if ids are missing or repeated."""
    if not isinstance(cases, pd.DataFrame):
        raise InputError(f"sweep cases: expected a pandas DataFrame, got {type(cases).__name__}")
    if CASE_ID not in cases.columns:
        raise InputError(f"sweep cases: no {CASE_ID!r} column (columns: {', '.join(map(str, cases.columns))})")
    out = cases.reset_index(drop=True).copy()
    out[CASE_ID] = out[CASE_ID].astype(str)
    dup = out[CASE_ID][out[CASE_ID].duplicated()]
    if len(dup):
        raise InputError(f"sweep cases: case id {dup.iloc[0]!r} appears more than once")
    return out


def run_case(task: Task, validate: Validate | None, params: dict) -> CaseOutcome:
    """Run one case and validate its rows (in the worker that ran it).

    Never raises: an exception becomes :attr:`CaseOutcome.error`.
    """
    cid = str(params[CASE_ID])
    start = time.perf_counter()
    try:
        rows = task(dict(params))
        if isinstance(rows, dict):
            rows = [rows]
        rows = [dict(r) for r in rows]
        for r in rows:
            clash = sorted(set(r) & set(params))
            if clash:
                raise ValueError(f"result column {clash[0]!r} repeats a case parameter")
        if validate is not None:
            validate(dict(params), rows)
    except Exception:  # noqa: BLE001  (reported per case, the sweep goes on)
        return CaseOutcome(cid, [], traceback.format_exc(), time.perf_counter() - start)
    return CaseOutcome(cid, rows, None, time.perf_counter() - start)


def done_case_ids(out_csv: Path) -> set[str]:
    """Case ids already in ``out_csv`` (empty if the file does not exist)."""
    out_csv = Path(out_csv)
    if not out_csv.is_file() or out_csv.stat().st_size == 0:
        return set()
    try:
        ids = pd.read_csv(out_csv, usecols=[CASE_ID], dtype={CASE_ID: str})[CASE_ID]
    except ValueError as exc:
        raise InputError(f"{out_csv}: not a sweep output (no {CASE_ID!r} column): {exc}") from None
    return set(ids.dropna())


class _CsvSink:
    """Appends the rows of one case at a time; widens the header when new columns appear."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.columns: list[str] | None = None
        if self.path.is_file() and self.path.stat().st_size > 0:
            self.columns = list(pd.read_csv(self.path, nrows=0).columns)

    def write(self, frame: pd.DataFrame) -> None:
        if self.columns is None:
            with open_output(self.path, newline="") as fh:
                frame.to_csv(fh, index=False)
            self.columns = list(frame.columns)
            return
        new = [c for c in frame.columns if c not in self.columns]
        if not new:
            with open_output(self.path, newline="", append=True) as fh:
                frame.reindex(columns=self.columns).to_csv(fh, header=False, index=False)
            return
        old = pd.read_csv(self.path, dtype={CASE_ID: str})
        merged = pd.concat([old, frame], ignore_index=True)
        with open_output(self.path, newline="") as fh:
            merged.to_csv(fh, index=False)
        self.columns = list(merged.columns)


class _Progress:
    """A tqdm bar on stderr when tqdm is installed, else a counter line."""

    def __init__(self, total: int, desc: str, enabled: bool):
        self.total, self.desc, self.enabled, self.count, self.failed = total, desc, enabled, 0, 0
        self.bar = None
        if enabled and total:
            try:
                from tqdm import tqdm
            except ImportError:
                self._print()
            else:
                self.bar = tqdm(total=total, desc=desc, unit="case", file=sys.stderr)

    def update(self, ok: bool) -> None:
        self.count += 1
        self.failed += not ok
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.update(1)
            if self.failed:
                self.bar.set_postfix(failed=self.failed)
        else:
            self._print()

    def _print(self) -> None:
        fail = f", {self.failed} failed" if self.failed else ""
        end = "\n" if self.count == self.total else ""
        print(f"\r{self.desc}: {self.count}/{self.total} cases{fail}", end=end, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _local_outcomes(task, validate, todo: list[dict], workers: int) -> Iterable[CaseOutcome]:
    if workers == 1:
        for params in todo:
            yield run_case(task, validate, params)
        return
    ctx = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        futures = [pool.submit(run_case, task, validate, params) for params in todo]
        for fut in cf.as_completed(futures):
            yield fut.result()


def _dask_outcomes(task, validate, todo: list[dict], workers: int, scheduler: str | None) -> Iterable[CaseOutcome]:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise InputError("executor dask needs dask.distributed: pip install 'truckdrone[dask]'") from None
    cluster = None
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise InputError(f"dask scheduler {scheduler}: cannot connect ({exc})") from None
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        futures = [client.submit(run_case, task, validate, params, pure=False, key=f"case-{params[CASE_ID]}-{k}")
                   for k, params in enumerate(todo)]
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_sweep(cases: pd.DataFrame, task: Task, out_csv, *, validate: Validate | None = None, workers: int = 1,
              executor: str = "local", scheduler: str | None = None, progress: bool = True,
              desc: str = "sweep", raise_on_failure: bool = True) -> pd.DataFrame:
    """Run every case of ``cases`` not yet in ``out_csv`` and return the rows of all of them.

    Parameters
    ----------
    cases : DataFrame
        One row per case, a unique ``case_id`` column, parameter columns
        (scalars: they are written to the CSV beside the results).
    task : callable
        ``task(params) -> list of dict`` (or one dict); a module-level
        function, so that worker processes can import it.
    out_csv : str or Path
        Output CSV; created if missing, appended to otherwise.
    validate : callable, optional
        ``validate(params, rows)``; raises when the rows are wrong.
    workers : int
        Worker processes (local pool or LocalCluster); 1 runs in this process.
    executor : {"local", "dask"}
    scheduler : str, optional
        Address of a running Dask scheduler (``executor="dask"`` only).
    progress : bool
        Show progress on stderr.
    desc : str
        Label of the progress bar.
    raise_on_failure : bool
        Raise :class:`SweepError` after the sweep if any case failed.

    Returns
    -------
    DataFrame
        The CSV rows of the requested cases, in case order (rows of one case
        in the order the task returned them).
    """
    cases = check_cases(cases)
    if executor not in EXECUTORS:
        raise InputError(f"executor: expected one of {', '.join(EXECUTORS)}, got {executor!r}")
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise InputError(f"workers: expected a positive integer, got {workers!r}")
    if scheduler and executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    out_csv = Path(out_csv)
    done = done_case_ids(out_csv)
    todo = [r for r in cases.to_dict("records") if r[CASE_ID] not in done]
    sink = _CsvSink(out_csv)
    bar = _Progress(len(todo), desc, progress)
    failures: dict[str, str] = {}
    by_id = {r[CASE_ID]: r for r in todo}
    outcomes = (_dask_outcomes(task, validate, todo, workers, scheduler) if executor == "dask"
                else _local_outcomes(task, validate, todo, workers))
    try:
        for outcome in outcomes:
            if outcome.error is None and outcome.rows:
                params = by_id[outcome.case_id]
                frame = pd.DataFrame([{**params, **row} for row in outcome.rows])
                sink.write(frame)
            elif outcome.error is None:
                failures[outcome.case_id] = "the task returned no rows"
            else:
                failures[outcome.case_id] = outcome.error
            bar.update(outcome.error is None and bool(outcome.rows))
    finally:
        bar.close()
    if failures and raise_on_failure:
        raise SweepError(failures)
    return load_results(out_csv, cases)


def load_results(out_csv, cases: pd.DataFrame | None = None) -> pd.DataFrame:
    """Rows of ``out_csv``; restricted to and ordered like ``cases`` when given."""
    out_csv = Path(out_csv)
    if not out_csv.is_file() or out_csv.stat().st_size == 0:
        return pd.DataFrame(columns=[CASE_ID])
    frame = pd.read_csv(out_csv, dtype={CASE_ID: str})
    if cases is None:
        return frame
    order = {cid: k for k, cid in enumerate(check_cases(cases)[CASE_ID])}
    frame = frame[frame[CASE_ID].isin(order)].copy()
    frame["_order"] = frame[CASE_ID].map(order)
    frame["_row"] = range(len(frame))
    return frame.sort_values(["_order", "_row"]).drop(columns=["_order", "_row"]).reset_index(drop=True)
