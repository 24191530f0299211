"""Speeds as decisions on Raj & Murray's (2020) mFSTSP-VDS problems, beside their archived heuristic.

For each problem of ``mfstsp_vds/Problems`` in the data folder (``--data DIR``
or ``TRUCKDRONE_DATA``, :mod:`benchmarks.data`; ``--quick`` without it: the
packaged sample), vehicle type (maximum speeds 10–40 m/s), UAV count and speed
policy (``maximum``, ``maximum-range``, ``variable``): our makespan (every plan
checked by :func:`routing.evaluate.evaluate` at the speeds it names), the
archived objective of the same policy (``performance_summary_archive.csv``),
the gap, the run time, the energy and the mean leg speeds.  The runs go
through the sweep runner (:mod:`benchmarks.sweep`: resumable, a local pool or
Dask), which appends each to ``mfstsp_vds.csv`` as it ends; ``mfstsp_vds.md``
has one row per (customers, type, UAVs) with the three policies side by side.
The speed counterpart of ``model-routes`` is :mod:`benchmarks.speed_models`.

    python -m truckdrone.benchmarks.mfstsp_vds --quick
    python -m truckdrone.benchmarks.mfstsp_vds --data DIR --sizes 10,25,50,100 --problems 2
"""

from __future__ import annotations

import csv
import math
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import require
from truckdrone.benchmarks.mfstsp_archive import problems_by_size
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic

POLICIES = ("maximum", "maximum-range", "variable")
"""The archived speed policies."""

DEFAULT_TIME_LIMIT_S = {10: 3.0, 25: 20.0, 50: 40.0, 100: 45.0}
"""Search time per run by number of customers [s] (Raj & Murray's archived runs took on average 0.3, 3,
27–44 and 370–610 s)."""


@dataclass
class Run:
    """One benchmark run, with the archived run of the same problem, type, UAVs and policy."""

    problem: str
    customers: int
    vehicle: int
    uavs: int
    policy: str
    time_limit_s: float
    seed: int
    makespan_s: float
    feasible: bool
    archive_s: float | None
    archive_runtime_s: float | None
    gap_pct: float | None
    runtime_s: float
    drone_customers: int
    energy_j: float
    mean_speed_loaded_m_s: float | None
    mean_speed_empty_m_s: float | None


CSV_NAME = "mfstsp_vds.csv"
"""The sweep's table in the output folder: one row per run, appended as each run ends."""

RESULTS = ("makespan_s", "feasible", "runtime_s", "drone_customers", "energy_j", "mean_speed_loaded_m_s",
           "mean_speed_empty_m_s")
"""The columns :func:`task` adds to a case's parameters."""


def read_archive(path: Path) -> dict:
    """(problem, vehicle, uavs, policy) -> (ofv [s], run time [s]) from performance_summary_archive.csv."""
    out = {}
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = [h.strip() for h in next(reader)]
        col = {h: x for x, h in enumerate(header)}
        for row in reader:
            row = [x.strip() for x in row]
            if not row or not row[0]:
                continue
            key = (row[col["problemName"]], int(row[col["vehicleFileID"]]), int(row[col["numUAVs"]]),
                   row[col["UAVSpeedType"]])
            out[key] = (float(row[col["ofv"]]), float(row[col["totalTime"]]))
    return out


def case_table(jobs: list[tuple], time_limit_for, seed: int) -> pd.DataFrame:
    """One sweep case per (problem folder, customers, type, UAVs, policy); the id also names the time limit and
    the seed, so that a second run into the same folder skips what is done and runs anything new."""
    rows = []
    for folder, size, vehicle, uavs, policy in jobs:
        limit = float(time_limit_for(size))
        rows.append({"case_id": f"{folder.name}/{vehicle}/{uavs}/{policy}/seed={seed}/limit={limit:g}s",
                     "path": str(folder), "problem": folder.name, "customers": int(size), "vehicle": int(vehicle),
                     "uavs": int(uavs), "policy": policy, "time_limit_s": limit, "seed": int(seed)})
    return pd.DataFrame(rows, columns=["case_id", "path", "problem", "customers", "vehicle", "uavs", "policy",
                                       "time_limit_s", "seed"])


def task(params: dict) -> list[dict]:
    """Solve one case; the plan is re-checked by :func:`routing.evaluate.evaluate` at the speeds it names."""
    from truckdrone.instances.mfstsp_vds import read_problem
    from truckdrone.routing.evaluate import evaluate
    from truckdrone.routing.solve import solve
    from truckdrone.routing.stop import MaxRuntime

    started = time.perf_counter()
    problem = read_problem(Path(params["path"]), int(params["vehicle"]), int(params["uavs"]), speeds=params["policy"])
    res = solve(problem, stop=MaxRuntime(float(params["time_limit_s"])), seed=int(params["seed"]))
    runtime = time.perf_counter() - started
    ev = evaluate(problem, res.solution) if res.solution is not None else None
    sorties = ev.schedule.sorties if ev is not None and ev.schedule is not None else ()
    loaded = [t.speeds_m_s[0] for t in sorties]
    empty = [t.speeds_m_s[-1] for t in sorties]
    return [{"makespan_s": ev.makespan_s if ev is not None else math.inf,
             "feasible": bool(ev is not None and ev.feasible), "runtime_s": runtime,
             "drone_customers": len(sorties), "energy_j": float(ev.energy_j) if ev is not None else math.nan,
             "mean_speed_loaded_m_s": statistics.fmean(loaded) if loaded else None,
             "mean_speed_empty_m_s": statistics.fmean(empty) if empty else None}]


def validate(params: dict, rows: list[dict]) -> None:
    """The plan passed the independent evaluator."""
    if not all(str(r["feasible"]) == "True" for r in rows):
        raise AssertionError(f"{params['case_id']}: the evaluator rejected the plan")


_KINDS = {"problem": str, "policy": str, "customers": int, "vehicle": int, "uavs": int, "seed": int,
          "drone_customers": int, "feasible": lambda x: str(x) == "True"}
_OPTIONAL = ("mean_speed_loaded_m_s", "mean_speed_empty_m_s")


def paired_run(row: dict, archive: dict, source: Path | str = CSV_NAME) -> Run:
    """A row of the sweep's CSV as a :class:`Run`, paired with its archived run (:func:`read_archive`).

    Raises
    ------
    InputError
        A column is missing or holds no number, naming ``source``, the case and the column.
    """
    values = {}
    for name in ("problem", "customers", "vehicle", "uavs", "policy", "time_limit_s", "seed", *RESULTS):
        x = row.get(name)
        try:
            if name in _OPTIONAL:
                values[name] = None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)
            else:
                values[name] = _KINDS.get(name, float)(x)
        except (TypeError, ValueError):
            raise InputError(f"{source}: case {row.get('case_id')!r}: column {name!r}: "
                             f"{'missing' if x is None else f'not a number: {x!r}'}") from None
    ref = archive.get((values["problem"], values["vehicle"], values["uavs"], values["policy"]))
    ms = values["makespan_s"]
    gap = None if ref is None or not math.isfinite(ms) else 100.0 * (ms - ref[0]) / ref[0]
    return Run(**values, archive_s=ref[0] if ref else None, archive_runtime_s=ref[1] if ref else None, gap_pct=gap)


def run(out_dir="benchmarks/out/mfstsp-vds", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None, sizes=(10, 25, 50, 100), vehicles=(101, 102, 103, 104),
        uavs=(1, 2, 3, 4), policies=POLICIES, time_limit_s: float | None = None, seed: int = 0,
        max_problems: int | None = None) -> dict:
    """Run the benchmark through the sweep runner (resumable), write the CSV and the markdown table.

    Parameters
    ----------
    data : path, optional
        The folder holding ``mfstsp_vds/`` (default ``$TRUCKDRONE_DATA``; ``quick`` without it: the packaged
        sample).
    sizes, vehicles, uavs, policies : sequences
        The cells: customers, UAV types, UAVs per truck, speed policies of :data:`POLICIES`.
    time_limit_s : float, optional
        Search time per run [s] (default :data:`DEFAULT_TIME_LIMIT_S` by size).
    max_problems : int, optional
        At most this many problems per size.

    ``quick``: 2 problems per size, vehicles 102 and 104, 2 UAVs, time limits a fifth of the default.  An
    interrupted study keeps every run it finished, and running it again into the same folder runs only
    the others (same problem, type, UAVs, policy, time limit and seed).

    Returns
    -------
    dict
        Paths of the outputs, the number of runs and of feasible plans, and :func:`targets`.
    """
    for p in policies:
        if p not in POLICIES:
            raise InputError(f"--policies: unknown policy {p!r}; archived policies are {', '.join(POLICIES)}")
    folder = require("mfstsp_vds", data, quick)
    archive = read_archive(folder / "performance_summary_archive.csv")
    by_size = problems_by_size(folder / "Problems")
    if not any(size in by_size for size in sizes):
        raise InputError(f"{folder / 'Problems'}: no problem with {' or '.join(map(str, sizes))} customers")
    if quick:
        max_problems = max_problems or 2
        vehicles = [v for v in vehicles if v in (102, 104)] or list(vehicles)[:1]
        uavs = [k for k in uavs if k == 2] or list(uavs)[:1]
    jobs = [(f, size, v, k, policy) for size in sizes for f in by_size.get(size, [])[:max_problems]
            for v in vehicles for k in uavs for policy in policies]

    def limit(size: int) -> float:
        if time_limit_s is not None:
            return time_limit_s
        return DEFAULT_TIME_LIMIT_S.get(size, 10.0) / (5 if quick else 1)

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = run_sweep(case_table(jobs, limit, seed), task, out / CSV_NAME, validate=validate, workers=workers,
                      executor=executor, scheduler=scheduler, desc="mfstsp-vds")
    runs = [paired_run(row, archive, out / CSV_NAME) for row in table.to_dict("records")]
    write(runs, out)
    return {"csv": str(out / CSV_NAME), "report": str(out / "mfstsp_vds.md"), "runs": len(runs),
            "feasible": sum(r.feasible for r in runs), "targets": targets(runs)}


def cells(runs: list[Run]) -> list[dict]:
    """Per (customers, type, UAVs, policy): mean ours, mean archived, gap of the means, times, feasibility."""
    groups: dict[tuple, list[Run]] = {}
    for r in runs:
        groups.setdefault((r.customers, r.vehicle, r.uavs, r.policy), []).append(r)
    rows = []
    for key in sorted(groups, key=lambda k: (k[0], k[1], k[2], POLICIES.index(k[3]))):
        g = groups[key]
        paired = [r for r in g if r.archive_s is not None and math.isfinite(r.makespan_s)]
        ours = statistics.fmean(r.makespan_s for r in paired) if paired else None
        theirs = statistics.fmean(r.archive_s for r in paired) if paired else None
        rows.append({"customers": key[0], "vehicle": key[1], "uavs": key[2], "policy": key[3], "runs": len(g),
                     "feasible": sum(r.feasible for r in g), "mean_s": ours, "archive_mean_s": theirs,
                     "gap_pct": None if not paired else 100.0 * (ours - theirs) / theirs,
                     "worst_gap_pct": max(r.gap_pct for r in paired) if paired else None,
                     "mean_runtime_s": statistics.fmean(r.runtime_s for r in g),
                     "max_runtime_s": max(r.runtime_s for r in g),
                     "archive_runtime_s": statistics.fmean(r.archive_runtime_s for r in paired) if paired else None})
    return rows


def targets(runs: list[Run]) -> dict:
    """The issue's quality figures: cells below the archive per policy, and the 25–100-customer mean gap."""
    rows = cells(runs)
    out = {}
    for policy in POLICIES:
        mine = [c for c in rows if c["policy"] == policy and c["gap_pct"] is not None]
        big = [c["gap_pct"] for c in mine if c["customers"] >= 25]
        out[policy] = {"cells": len(mine), "cells_below_archive": sum(c["gap_pct"] < 0 for c in mine),
                       "mean_gap_pct_25_100": statistics.fmean(big) if big else None,
                       "max_runtime_100_s": max((c["max_runtime_s"] for c in mine if c["customers"] == 100),
                                                default=None)}
    return out


def _fmt(x, digits=2):
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def write(runs: list[Run], out: Path) -> None:
    """``mfstsp_vds.md`` in ``out``: the policies side by side per (customers, type, UAVs), and the targets."""
    by_cell: dict[tuple, dict] = {}
    for c in cells(runs):
        by_cell.setdefault((c["customers"], c["vehicle"], c["uavs"]), {})[c["policy"]] = c
    lines = ["# mFSTSP-VDS benchmark", "",
             "Mean makespan [s] per cell, ours / archived (Raj & Murray's heuristic), and the gap of the means "
             "(ours − archived) / archived in %; negative = we are better.  Every plan is checked by the "
             "evaluator at the speeds it names.", "",
             "| customers | type | UAVs | runs | " + " | ".join(f"{p} ours / archive | gap %" for p in POLICIES)
             + " | max time s |",
             "|---|---|---|---|" + "---|---|" * len(POLICIES) + "---|"]
    for key in sorted(by_cell):
        row = by_cell[key]
        parts = []
        for p in POLICIES:
            c = row.get(p)
            parts += ["–", "–"] if c is None else [f"{_fmt(c['mean_s'], 1)} / {_fmt(c['archive_mean_s'], 1)}",
                                                   _fmt(c["gap_pct"])]
        runs_n = max(c["runs"] for c in row.values())
        worst = max(c["max_runtime_s"] for c in row.values())
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {runs_n} | " + " | ".join(parts) + f" | {worst:.1f} |")
    t = targets(runs)
    lines += ["", "| policy | cells | cells below the archive | mean gap 25–100 customers % | max time at 100 s |",
              "|---|---|---|---|---|"]
    for p in POLICIES:
        x = t[p]
        lines.append(f"| {p} | {x['cells']} | {x['cells_below_archive']} | {_fmt(x['mean_gap_pct_25_100'])} | "
                     f"{_fmt(x['max_runtime_100_s'], 1)} |")
    infeasible = [r for r in runs if not r.feasible]
    lines += ["", f"Runs: {len(runs)}, infeasible plans: {len(infeasible)}."]
    write_text_atomic(out / "mfstsp_vds.md", "\n".join(lines) + "\n")


def _ints(text: str) -> list[int]:
    return [int(x) for x in text.split(",") if x.strip()]


def _extend(parser) -> None:
    parser.add_argument("--sizes", type=_ints, default=[10, 25, 50, 100], help="customers per problem")
    parser.add_argument("--vehicles", type=_ints, default=[101, 102, 103, 104], help="UAV types (vehicle files)")
    parser.add_argument("--uavs", type=_ints, default=[1, 2, 3, 4], help="UAVs on the truck")
    parser.add_argument("--policies", default=",".join(POLICIES), help="comma-separated archived speed policies")
    parser.add_argument("--time-limit", type=float, default=None, help="search time per run [s] (default by size)")
    parser.add_argument("--problems", type=int, default=None, help="at most this many problems per size")
    parser.add_argument("--seed", type=int, default=0)


def _extra(args) -> dict:
    return {"data": args.data, "sizes": tuple(args.sizes), "vehicles": tuple(args.vehicles), "uavs": tuple(args.uavs),
            "policies": tuple(x.strip() for x in args.policies.split(",") if x.strip()),
            "time_limit_s": args.time_limit, "seed": args.seed, "max_problems": args.problems}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.split("\n\n")[0], "benchmarks/out/mfstsp-vds", argv, _extend, _extra)


if __name__ == "__main__":
    sys.exit(main())
