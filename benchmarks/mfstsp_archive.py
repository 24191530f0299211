"""Our FSTSP/mFSTSP solver on Murray & Raj's (2020) problems against their archived results.

For each problem of ``mfstsp/Problems`` in the data folder (``--data DIR`` or
``TRUCKDRONE_DATA``, :mod:`benchmarks.data`; ``--quick`` without it: the
packaged sample), vehicle type and UAV count: our makespan (checked by :func:`routing.evaluate.evaluate`), the
archived IP objective (8 customers; Gurobi, 3600 s) and heuristic objective
(``performance_summary_archive.csv``), the gaps, our run time and the number
of drone customers.  Writes ``mfstsp_archive.csv`` and ``mfstsp_archive.md``
(per-run table and per-(size, vehicle, UAVs) summary) into ``--out``.  A size
with no problem in the data is left out with a note on stderr.

    python -m truckdrone.benchmarks.mfstsp_archive --quick
    python -m truckdrone.benchmarks.mfstsp_archive --data DIR --sizes 25,50,100 --vehicles 101,104 --time-limit 30
    python -m truckdrone.benchmarks.mfstsp_archive --data DIR --sizes 25,50,100 --bound 60

``--bound S`` adds the lower bound of :func:`routing.fstsp.bound.truck_work_bound`
to each run: how far below the archived heuristic any plan can be at all.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import statistics
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from truckdrone.benchmarks.data import add_data_argument, note, require
from truckdrone.benchmarks.index import write_index
from truckdrone.benchmarks.jobs import map_jobs
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic

DEFAULT_TIME_LIMIT_S = {8: 2.0, 10: 2.0, 25: 10.0, 50: 25.0, 100: 45.0}
"""Search time per run by number of customers [s] (model building and the final evaluation come on top)."""


@dataclass
class Run:
    """One benchmark run."""

    problem: str
    customers: int
    vehicle: int
    uavs: int
    makespan_s: float
    feasible: bool
    ip_s: float | None
    ip_optimal: bool | None
    heuristic_s: float | None
    gap_ip_pct: float | None
    gap_heuristic_pct: float | None
    runtime_s: float
    drone_customers: int
    iterations: int
    bound_s: float | None = None
    bound_optimal: bool | None = None
    attainable_pct: float | None = None
    gap_bound_pct: float | None = None


def read_archive(path: Path) -> dict:
    """(problem, vehicle, uavs, "IP"/"Heuristic") -> (ofv, isOptimal) from performance_summary_archive.csv."""
    out = {}
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = [h.strip() for h in next(reader)]
        col = {h: x for x, h in enumerate(header)}
        for row in reader:
            row = [x.strip() for x in row]
            if not row or not row[0]:
                continue
            kind = "IP" if row[col["problemType"]] == "1" else "Heuristic"
            key = (row[col["problemName"]], int(row[col["vehicleFileID"]]), int(row[col["numUAVs"]]), kind)
            out[key] = (float(row[col["ofv"]]), row[col["isOptimal"]] == "True")
    return out


def problems_by_size(root: Path) -> dict[int, list[Path]]:
    """Problem folders by number of customers (rows of tbl_locations.csv with nodeType 1)."""
    out: dict[int, list[Path]] = {}
    for loc in sorted(root.glob("*/tbl_locations.csv")):
        with open(loc) as fh:
            n = sum(1 for line in fh if line.strip() and not line.startswith("%") and line.split(",")[1].strip() == "1")
        out.setdefault(n, []).append(loc.parent)
    return out


def _solve_one(args) -> Run:
    folder, size, vehicle, uavs, time_limit, seed, archive, bound_limit = args
    from truckdrone.instances.mfstsp import read_problem
    from truckdrone.routing.fstsp import solve
    from truckdrone.routing.fstsp.bound import truck_work_bound
    from truckdrone.routing.stop import MaxRuntime

    started = time.perf_counter()
    problem = read_problem(folder, vehicle, uavs)
    res = solve(problem, stop=MaxRuntime(time_limit), seed=seed)
    runtime = time.perf_counter() - started
    ip = archive.get((folder.name, vehicle, uavs, "IP"))
    heur = archive.get((folder.name, vehicle, uavs, "Heuristic"))
    ms = res.objective_s

    def gap(ref):
        return None if ref is None or not math.isfinite(ms) else 100.0 * (ms - ref[0]) / ref[0]

    run = Run(folder.name, size, vehicle, uavs, ms, res.evaluation.feasible, ip[0] if ip else None,
              ip[1] if ip else None, heur[0] if heur else None, gap(ip), gap(heur), runtime,
              len(res.solution.sorties), res.statistics.iterations)
    if bound_limit:
        b = truck_work_bound(problem, bound_limit)
        run.bound_s, run.bound_optimal = b.bound_s, b.optimal
        run.gap_bound_pct = 100.0 * (ms - b.bound_s) / b.bound_s
        if heur:
            run.attainable_pct = 100.0 * (b.bound_s - heur[0]) / heur[0]
    return run


def run(sizes=(8, 10, 25, 50, 100), vehicles=(101, 102, 103, 104), uavs=(1, 2, 3, 4), time_limit_s=None,
        out: Path | None = None, quick: bool = False, data=None, workers: int = 2, seed: int = 0,
        max_problems: int | None = None, bound_time_limit_s: float = 0.0) -> list[Run]:
    """Run the benchmark; returns the runs and writes the CSV and markdown files to ``out`` (if given).

    ``data``: the data folder holding ``mfstsp/`` (:func:`benchmarks.data.require`).
    ``quick``: 3 problems per size, vehicles 101 and 104, time limits a fifth of the default.
    ``time_limit_s``: search time of every run [s] (default :data:`DEFAULT_TIME_LIMIT_S` by size).
    ``bound_time_limit_s``: if positive, each run also gets the lower bound of
    :func:`routing.fstsp.bound.truck_work_bound` (CP-SAT limited to this many
    seconds, not counted in the run time): ``attainable_pct`` is the bound's
    gap to the archived heuristic, the best gap any plan can have.
    """
    if workers < 1:
        raise InputError(f"--workers: expected a positive integer, got {workers}")
    folder = require("mfstsp", data, quick)
    archive = read_archive(folder / "performance_summary_archive.csv")
    by_size = problems_by_size(folder / "Problems")
    absent = [size for size in sizes if size not in by_size]
    if len(absent) == len(sizes):
        raise InputError(f"{folder / 'Problems'}: no problem with {' or '.join(map(str, sizes))} customers")
    if absent:
        note(f"{folder / 'Problems'}: no problem with {' or '.join(map(str, absent))} customers; "
             "those sizes are left out")
    if quick:
        max_problems = max_problems or 3
        vehicles = [v for v in vehicles if v in (101, 104)] or list(vehicles)[:1]
    jobs = []
    for size in sizes:
        folders = by_size.get(size, [])[:max_problems]
        limit = time_limit_s if time_limit_s is not None else DEFAULT_TIME_LIMIT_S.get(size, 10.0) / (5 if quick else 1)
        for folder in folders:
            for v in vehicles:
                for k in uavs:
                    jobs.append((folder, size, v, k, limit, seed, archive, bound_time_limit_s))
    runs = map_jobs(_solve_one, jobs, workers, desc="mfstsp-archive")
    if out is not None:
        write(runs, Path(out))
    return runs


def summary(runs: list[Run]) -> list[dict]:
    """Per (customers, vehicle, UAVs): mean gaps, optimum hits, worst run, times."""
    groups: dict[tuple, list[Run]] = {}
    for r in runs:
        groups.setdefault((r.customers, r.vehicle, r.uavs), []).append(r)
    rows = []
    for key in sorted(groups):
        g = groups[key]
        ip = [r for r in g if r.gap_ip_pct is not None]
        proven = [r for r in ip if r.ip_optimal]
        heur = [r for r in g if r.gap_heuristic_pct is not None]
        rows.append({
            "customers": key[0], "vehicle": key[1], "uavs": key[2], "runs": len(g),
            "feasible": sum(r.feasible for r in g),
            "mean_gap_ip_pct": statistics.fmean(r.gap_ip_pct for r in ip) if ip else None,
            "optimum_found": f"{sum(r.gap_ip_pct <= 1e-4 for r in proven)}/{len(proven)}" if proven else None,
            "mean_gap_heuristic_pct": statistics.fmean(r.gap_heuristic_pct for r in heur) if heur else None,
            "worst_gap_heuristic_pct": max(r.gap_heuristic_pct for r in heur) if heur else None,
            "mean_runtime_s": statistics.fmean(r.runtime_s for r in g),
            "max_runtime_s": max(r.runtime_s for r in g),
            "mean_drone_customers": statistics.fmean(r.drone_customers for r in g),
            "mean_attainable_pct": _mean_of(g, "attainable_pct"),
            "mean_gap_bound_pct": _mean_of(g, "gap_bound_pct"),
        })
    return rows


def _mean_of(runs: list[Run], field: str) -> float | None:
    values = [getattr(r, field) for r in runs]
    return statistics.fmean(values) if values and all(v is not None for v in values) else None


def _fmt(x, digits=2):
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def write(runs: list[Run], out: Path) -> None:
    """``mfstsp_archive.csv`` (one row per run) and ``mfstsp_archive.md`` (summary and runs)."""
    out.mkdir(parents=True, exist_ok=True)
    fields = list(asdict(runs[0]).keys()) if runs else list(Run.__dataclass_fields__)
    with open_output(out / "mfstsp_archive.csv", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        for r in runs:
            w.writerow(asdict(r))
    lines = ["# mFSTSP archive benchmark", "",
             "Gaps are (ours − archived) / archived in %; negative = we are better. "
             "Optimum found counts runs within 1e-4 % of a proven IP optimum. "
             "Attainable: (lower bound − archived heuristic) / archived heuristic in %, the best gap any plan "
             "can reach (routing.fstsp.bound); gap to bound: (ours − bound) / bound in %.", "",
             "| customers | vehicle | UAVs | runs | feasible | mean gap to IP % | optimum found | "
             "mean gap to heuristic % | worst gap to heuristic % | attainable % | gap to bound % | "
             "mean time s | max time s | drone customers |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summary(runs):
        lines.append("| " + " | ".join(_fmt(s[k]) for k in ("customers", "vehicle", "uavs", "runs", "feasible",
                     "mean_gap_ip_pct", "optimum_found", "mean_gap_heuristic_pct", "worst_gap_heuristic_pct",
                     "mean_attainable_pct", "mean_gap_bound_pct", "mean_runtime_s", "max_runtime_s",
                     "mean_drone_customers")) + " |")
    lines += ["", "## Runs", "", "| problem | customers | vehicle | UAVs | ours s | IP s | heuristic s | bound s | "
              "gap IP % | gap heuristic % | attainable % | time s | drone customers |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        lines.append("| " + " | ".join(_fmt(x) for x in (r.problem, r.customers, r.vehicle, r.uavs, r.makespan_s,
                     r.ip_s, r.heuristic_s, r.bound_s, r.gap_ip_pct, r.gap_heuristic_pct, r.attainable_pct,
                     r.runtime_s, r.drone_customers)) + " |")
    write_text_atomic(out / "mfstsp_archive.md", "\n".join(lines) + "\n")


def _ints(text: str) -> list[int]:
    return [int(x) for x in text.split(",") if x.strip()]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=f"python -m {__spec__.name}", description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="3 problems per size, vehicles 101 and 104, short runs")
    ap.add_argument("--sizes", type=_ints, default=[8, 10, 25, 50, 100])
    ap.add_argument("--vehicles", type=_ints, default=[101, 102, 103, 104])
    ap.add_argument("--uavs", type=_ints, default=[1, 2, 3, 4])
    ap.add_argument("--time-limit", type=float, default=None, help="search time per run [s] (default by size)")
    ap.add_argument("--problems", type=int, default=None, help="at most this many problems per size")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--seed", type=int, default=0)
    add_data_argument(ap)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/mfstsp-archive"))
    ap.add_argument("--bound", type=float, default=0.0, metavar="S",
                    help="also compute the lower bound of routing.fstsp.bound per run, CP-SAT limited to S seconds")
    args = ap.parse_args(argv)
    try:
        runs = run(args.sizes, args.vehicles, args.uavs, args.time_limit, args.out, args.quick, args.data,
                   args.workers, args.seed, args.problems, args.bound)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print((args.out / "mfstsp_archive.md").read_text().split("## Runs")[0])
    write_index(args.out, {"runs": len(runs), "report": str(args.out / "mfstsp_archive.md")}, ap.description)
    return 0


if __name__ == "__main__":
    sys.exit(main())
