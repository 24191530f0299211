"""Speeds as decisions on Raj & Murray's (2020) mFSTSP-VDS problems, beside their archived heuristic.

For each problem of ``mfstsp_vds/Problems`` in the data folder (``--data DIR``
or ``TRUCKDRONE_DATA``, :mod:`benchmarks.data`; ``--quick`` without it: the
packaged sample), vehicle type (maximum speeds 10–40 m/s), UAV count and speed
policy (``maximum``, ``maximum-range``, ``variable``): our makespan (every plan
checked by :func:`routing.evaluate.evaluate` at the speeds it names), the
archived objective of the same policy (``performance_summary_archive.csv``),
the gap, the run time, the energy and the mean leg speeds.  Writes
``mfstsp_vds.csv`` (one row per run) and ``mfstsp_vds.md`` (one row per
(customers, type, UAVs) with the three policies side by side) into ``--out``.

``--study`` adds the speed counterpart of ``model-routes``
(:mod:`benchmarks.speed_models`): plans under each energy model with a power
curve, their chosen speeds against payload and leg length, and how each
model judges the others' plans.

    python -m truckdrone.benchmarks.mfstsp_vds --quick
    python -m truckdrone.benchmarks.mfstsp_vds --data DIR --sizes 10,25,50,100 --problems 2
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

from truckdrone.benchmarks.data import add_data_argument, require
from truckdrone.benchmarks.index import write_index
from truckdrone.benchmarks.jobs import map_jobs
from truckdrone.benchmarks.mfstsp_archive import problems_by_size
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic

POLICIES = ("maximum", "maximum-range", "variable")
"""The archived speed policies."""

DEFAULT_TIME_LIMIT_S = {10: 3.0, 25: 20.0, 50: 40.0, 100: 45.0}
"""Search time per run by number of customers [s] (Raj & Murray's archived runs took on average 0.3, 3,
27–44 and 370–610 s)."""


@dataclass
class Run:
    """One benchmark run."""

    problem: str
    customers: int
    vehicle: int
    uavs: int
    policy: str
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
    time_limit_s: float
    seed: int

    def key(self) -> tuple:
        """What makes two runs the same run: problem, type, UAVs, policy, time limit, seed."""
        return (self.problem, self.vehicle, self.uavs, self.policy, self.time_limit_s, self.seed)


CSV_NAME = "mfstsp_vds.csv"
"""The per-run table in ``--out``; rewritten after every run, read back by ``--resume``."""


def _optional(text: str, kind):
    return None if text in ("", "None") else kind(text)


def read_runs(path: Path) -> list[Run]:
    """The runs of an earlier ``mfstsp_vds.csv`` (for ``--resume``).

    Raises
    ------
    InputError
        A column is missing or a value is not a number, naming the file and line.
    """
    kinds = {"problem": str, "policy": str, "feasible": lambda s: s == "True"}
    optional = {"archive_s", "archive_runtime_s", "gap_pct", "mean_speed_loaded_m_s", "mean_speed_empty_m_s"}
    fields = Run.__dataclass_fields__
    out = []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [f for f in fields if f not in (reader.fieldnames or ())]
        if missing:
            raise InputError(f"{path}: line 1: missing column {missing[0]!r} (written by an older version? "
                             f"run without --resume)")
        for row in reader:
            values = {}
            for name, field in fields.items():
                text = row[name]
                kind = kinds.get(name, int if field.type in ("int", int) else float)
                try:
                    values[name] = _optional(text, kind) if name in optional else kind(text)
                except (TypeError, ValueError):
                    raise InputError(f"{path}: line {reader.line_num}: column {name!r}: not a number: {text!r}") \
                        from None
            out.append(Run(**values))
    return out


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


def _solve_one(job) -> Run:
    folder, size, vehicle, uavs, policy, time_limit, seed, archive = job
    from truckdrone.instances.mfstsp_vds import read_problem
    from truckdrone.routing.solve import solve
    from truckdrone.routing.stop import MaxRuntime

    started = time.perf_counter()
    problem = read_problem(folder, vehicle, uavs, speeds=policy)
    res = solve(problem, stop=MaxRuntime(time_limit), seed=seed)
    runtime = time.perf_counter() - started
    ref = archive.get((folder.name, vehicle, uavs, policy))
    ms = res.objective_s
    ev = res.evaluation
    sorties = ev.schedule.sorties if ev is not None and ev.schedule is not None else ()
    loaded = [t.speeds_m_s[0] for t in sorties]
    empty = [t.speeds_m_s[-1] for t in sorties]
    gap = None if ref is None or not math.isfinite(ms) else 100.0 * (ms - ref[0]) / ref[0]
    return Run(folder.name, size, vehicle, uavs, policy, ms, bool(ev is not None and ev.feasible),
               ref[0] if ref else None, ref[1] if ref else None, gap, runtime, len(sorties),
               float(ev.energy_j) if ev is not None else math.nan,
               statistics.fmean(loaded) if loaded else None, statistics.fmean(empty) if empty else None,
               time_limit, seed)


def run(sizes=(10, 25, 50, 100), vehicles=(101, 102, 103, 104), uavs=(1, 2, 3, 4), policies=POLICIES,
        time_limit_s=None, out: Path | None = None, quick: bool = False, data=None, workers: int = 2, seed: int = 0,
        max_problems: int | None = None, resume: bool = False) -> list[Run]:
    """Run the benchmark; returns the runs and writes the CSV and markdown files to ``out`` (if given).

    ``quick``: 2 problems per size, vehicles 102 and 104, 2 UAVs, time limits a fifth of the default.
    The CSV in ``out`` is rewritten after every run, so an interrupted study keeps what it finished;
    ``resume`` reads it first and runs only the jobs it does not hold (same problem, type, UAVs, policy,
    time limit and seed).  The runs returned and tabulated are the jobs asked for, old and new.
    """
    if workers < 1:
        raise InputError(f"--workers: expected a positive integer, got {workers}")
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
    jobs = []
    for size in sizes:
        limit = time_limit_s if time_limit_s is not None else DEFAULT_TIME_LIMIT_S.get(size, 10.0) / (5 if quick else 1)
        for f in by_size.get(size, [])[:max_problems]:
            for v in vehicles:
                for k in uavs:
                    for policy in policies:
                        jobs.append((f, size, v, k, policy, limit, seed, archive))
    done: dict[tuple, Run] = {}
    if resume and out is not None and (Path(out) / CSV_NAME).exists():
        done = {r.key(): r for r in read_runs(Path(out) / CSV_NAME)}
    wanted = [(f.name, v, k, policy, limit, seed) for f, size, v, k, policy, limit, seed, _ in jobs]
    todo = [job for job, key in zip(jobs, wanted) if key not in done]
    finished = dict(done)

    def save(r: Run) -> None:
        finished[r.key()] = r
        if out is not None:
            write_csv(list(finished.values()), Path(out))

    if done:
        print(f"mfstsp-vds: {len(jobs) - len(todo)} of {len(jobs)} runs read from {Path(out) / CSV_NAME}",
              file=sys.stderr)
    map_jobs(_solve_one, todo, workers, desc="mfstsp-vds", each=save)
    runs = [finished[key] for key in wanted]
    if out is not None:
        write(runs, Path(out))
    return runs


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


def write_csv(runs: list[Run], out: Path) -> None:
    """``mfstsp_vds.csv`` in ``out``: one row per run."""
    out.mkdir(parents=True, exist_ok=True)
    with open_output(out / CSV_NAME, newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(Run.__dataclass_fields__))
        w.writeheader()
        for r in runs:
            w.writerow(asdict(r))


def write(runs: list[Run], out: Path) -> None:
    """``mfstsp_vds.csv`` (one row per run) and ``mfstsp_vds.md`` (policies side by side per cell)."""
    write_csv(runs, out)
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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=f"python -m {__spec__.name}", description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="2 problems per size, types 102 and 104, 2 UAVs, short runs")
    ap.add_argument("--sizes", type=_ints, default=[10, 25, 50, 100])
    ap.add_argument("--vehicles", type=_ints, default=[101, 102, 103, 104])
    ap.add_argument("--uavs", type=_ints, default=[1, 2, 3, 4])
    ap.add_argument("--policies", type=lambda s: [x.strip() for x in s.split(",") if x.strip()], default=list(POLICIES))
    ap.add_argument("--time-limit", type=float, default=None, help="search time per run [s] (default by size)")
    ap.add_argument("--problems", type=int, default=None, help="at most this many problems per size")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--resume", action="store_true",
                    help=f"keep the runs already in --out's {CSV_NAME} and run only the others")
    add_data_argument(ap)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/mfstsp-vds"))
    args = ap.parse_args(argv)
    try:
        runs = run(args.sizes, args.vehicles, args.uavs, args.policies, args.time_limit, args.out, args.quick,
                   args.data, args.workers, args.seed, args.problems, args.resume)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print((args.out / "mfstsp_vds.md").read_text())
    write_index(args.out, {"runs": len(runs), "report": str(args.out / "mfstsp_vds.md")}, ap.description)
    return 0


if __name__ == "__main__":
    sys.exit(main())
