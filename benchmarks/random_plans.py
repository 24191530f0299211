"""Random problems solved by every solver under every energy model, each plan re-checked and written back.

Run r draws, from seed r, a generated problem (:func:`instances.generate.generate`,
3–12 customers, uniform or clustered, central or corner depot) of one kind —
FSTSP (one carried drone), mFSTSP (two or three), TSP-D (Agatz et al.'s rules,
no handling times), TSP-D with chosen speeds, multi-trip (based drones, no
truck) or PDSTSP (truck and based drones) — an energy model of the registry, a
rule set and a method (heuristic, or exact for up to eight customers).  It is
solved by :func:`truckdrone.solve` (10 search iterations, or 0.3 s where the
solver needs a clock; 0.5 s for the exact method: the plans' correctness, not
their quality, is under test), and then:

* the plan is evaluated again by :func:`truckdrone.evaluate`: a plan the solver
  calls feasible (or optimal) that the evaluator does not accept is a *violation*;
  a makespan that differs from the solver's by more than 1e-6 s is a *mismatch*;
* the plan is written as truckdrone JSON, read back and evaluated: a different
  makespan or feasibility, or a file that does not read, is a *lost output*;
* an exception other than an input error is a *traceback* (its type and message
  are kept); an input error (a combination the library refuses, e.g. a speed
  policy under a model without a power curve) is counted as *refused*.

``random_plans.csv`` has one row per run, ``random_plans.md`` the counts per kind
and method and every traceback, violation, mismatch or lost output.

    truckdrone benchmark random-plans [--runs 10000] [--first 0] [--workers 2] [--quick] [--out DIR]

It reads no peer data (``--data`` is accepted and ignored, as by the other such benchmarks).
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
import traceback
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.data import add_data_argument
from truckdrone.benchmarks.index import write_index
from truckdrone.benchmarks.jobs import PROGRESS_S, iter_jobs
from truckdrone.energy.errors import InputError
from truckdrone.instances import read_solution, write_solution
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.instances.generate import generate
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.problem import Rules, Speeds
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxIterations, MaxRuntime

KINDS = ("fstsp", "mfstsp", "tspd", "tspd-speeds", "multitrip", "pdstsp")
ENERGY = ("mfstsp-nonlinear", "r3", "r2", "rh", "ld", "liu", "baek", "linear", "fixed-range", "fixed-time",
          "unlimited")
RULES = {"mfstsp": Rules(), "mc": Rules.murray_chu("mc"), "fm": Rules.murray_chu("fm"), "po": Rules.murray_chu("po"),
         "no-driver": Rules(require_driver=False), "launch-start": Rules(drone_departs_at="launch_start")}
MISMATCH_S = 1e-6


def draw(run: int):
    """The problem, method and description of run ``run``."""
    rng = np.random.default_rng(run)
    kind = KINDS[run % len(KINDS)]
    c = int(rng.integers(3, 13))
    energy = str(rng.choice(ENERGY))
    rules_name = str(rng.choice(list(RULES)))
    rules = RULES[rules_name]
    drones = {"mfstsp": int(rng.integers(2, 4)), "multitrip": int(rng.integers(1, 4)),
              "pdstsp": int(rng.integers(1, 3))}.get(kind, 1)
    handling = kind not in ("tspd", "tspd-speeds")
    if not handling:
        rules_name, rules = "tspd", Rules.tspd()
    if kind == "tspd-speeds":
        energy = str(rng.choice(["mfstsp-nonlinear", "r3", "r2", "liu"]))
    problem = generate(c, seed=run, layout=str(rng.choice(["uniform", "clustered"])),
                       depot=str(rng.choice(["central", "corner"])), area_m=float(rng.choice([3000.0, 8000.0])),
                       n_drones=drones, energy=energy, rules=rules,
                       truck_service_s=30.0 if handling else 0.0, launch_time_s=60.0 if handling else 0.0,
                       recovery_time_s=30.0 if handling else 0.0, drone_service_time_s=60.0 if handling else 0.0)
    if kind == "tspd-speeds":
        dtype = problem.uavs[0].type
        speeds = Speeds(1.0, float(dtype.model.drone.cruise_speed_m_s) * 1.2, str(rng.choice(["variable", "maximum-range"])))
        problem = problem.with_uavs([replace(u, type=replace(dtype, speeds=speeds)) for u in problem.uavs])
    if kind in ("multitrip", "pdstsp"):
        dtype = replace(problem.uavs[0].type, mode="based", max_parcels=int(rng.integers(1, 4)), turnaround_s=60.0)
        problem = problem.with_uavs([replace(u, type=dtype) for u in problem.uavs])
        if kind == "multitrip":
            problem = replace(problem, truck_time_s=None, truck_distance_m=None)
    method = "exact" if c <= 8 and rng.random() < 0.3 else "heuristic"
    return problem, method, {"run": run, "kind": kind, "customers": c, "drones": drones, "energy": energy,
                             "rules": rules_name, "method": method}


def _stop(problem, method):
    if method == "exact" or problem.kind in ("multitrip", "pdstsp"):
        return MaxRuntime(0.5 if method == "exact" else 0.3)
    return MaxIterations(10)


def one_run(run: int) -> dict:
    """Solve, re-check and write back run ``run``; the row of ``random_plans.csv`` (with its run time [s])."""
    t0 = time.perf_counter()
    row = _checked(run)
    row["runtime_s"] = time.perf_counter() - t0
    return row


def _checked(run: int) -> dict:
    row = {"run": run, "outcome": "ok", "detail": ""}
    try:
        problem, method, info = draw(run)
        row.update(info)
    except InputError as exc:
        return {**row, "outcome": "refused", "detail": f"generate: {exc}"}
    try:
        result = solve(problem, stop=_stop(problem, method), method=method, seed=run)
    except InputError as exc:
        return {**row, "outcome": "refused", "detail": str(exc)}
    except Exception as exc:  # noqa: BLE001 - the benchmark counts what escapes
        return {**row, "outcome": "traceback", "detail": f"{type(exc).__name__}: {exc} | "
                + traceback.format_exc(limit=-3).replace("\n", " ")}
    row.update(status=result.status, objective_s=result.objective_s)
    if result.solution is None:
        return {**row, "outcome": "no plan" if result.status in ("unknown", "infeasible") else "traceback",
                "detail": f"status {result.status} without a plan"}
    try:
        ev = evaluate(problem, result.solution)
        row.update(feasible=ev.feasible)
        if result.status in ("feasible", "optimal") and not ev.feasible:
            return {**row, "outcome": "violation", "detail": "; ".join(ev.violations[:3])}
        if ev.feasible and abs(ev.makespan_s - result.evaluation.makespan_s) > MISMATCH_S:
            return {**row, "outcome": "mismatch",
                    "detail": f"{ev.makespan_s} vs {result.evaluation.makespan_s}"}
        with tempfile.TemporaryDirectory() as tmp:
            path = write_solution(Path(tmp) / "plan.json", problem, result.solution, ev, format="json")
            again = evaluate(problem, read_solution(path, problem).solution)
        same = again.feasible == ev.feasible and (
            not ev.feasible or abs(again.makespan_s - ev.makespan_s) <= MISMATCH_S)
        if not same:
            return {**row, "outcome": "lost output", "detail": f"read back {again.makespan_s} vs {ev.makespan_s}"}
    except InputError as exc:
        return {**row, "outcome": "lost output", "detail": f"written plan does not read: {exc}"}
    except Exception as exc:  # noqa: BLE001
        return {**row, "outcome": "traceback", "detail": f"{type(exc).__name__}: {exc} | "
                + traceback.format_exc(limit=-3).replace("\n", " ")}
    return row


def summary(frame: pd.DataFrame) -> str:
    """Counts per kind and method, then every run that is not ok, refused or without a plan."""
    counts = frame.pivot_table(index=["kind", "method"], columns="outcome", values="run", aggfunc="count",
                               fill_value=0)
    for col in ("ok", "refused", "no plan", "violation", "mismatch", "lost output", "traceback"):
        if col not in counts:
            counts[col] = 0
    counts = counts[["ok", "refused", "no plan", "violation", "mismatch", "lost output", "traceback"]]
    lines = ["# Random plans: solve, re-check, write back", "",
             f"{len(frame)} runs; outcomes per kind and method:", "",
             "| kind | method | " + " | ".join(counts.columns) + " |",
             "|---|---|" + "---|" * len(counts.columns)]
    for (kind, method), r in counts.iterrows():
        lines.append(f"| {kind} | {method} | " + " | ".join(str(int(v)) for v in r) + " |")
    bad = frame[frame.outcome.isin(["violation", "mismatch", "lost output", "traceback"])]
    lines += ["", f"Violations, mismatches, lost outputs and tracebacks: {len(bad)}."]
    for r in bad.itertuples():
        lines.append(f"* run {r.run} ({r.kind}, {r.method}, {r.energy}, {r.rules}): {r.outcome}: {r.detail}")
    refused = frame[frame.outcome == "refused"].detail.str.slice(0, 90).value_counts()
    if len(refused):
        lines += ["", "Refused (input errors), by message:"]
        lines += [f"* {n} × {msg}" for msg, n in refused.items()]
    return "\n".join(lines) + "\n"


def run(runs: int, workers: int, out: Path, first: int = 0) -> pd.DataFrame:
    rows, bad = [], 0
    started = shown = time.perf_counter()
    for row in iter_jobs(one_run, range(first, first + runs), workers):
        rows.append(row)
        bad += row["outcome"] in ("violation", "mismatch", "lost output", "traceback")
        now = time.perf_counter()
        if now - shown >= PROGRESS_S or len(rows) == runs:
            shown = now
            print(f"[{now - started:7.1f} s] {len(rows)}/{runs} runs, {bad} violations, mismatches, lost outputs "
                  "or tracebacks so far", file=sys.stderr, flush=True)
    frame = pd.DataFrame(rows)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "random_plans.csv", frame.to_csv(index=False))
    write_text_atomic(out / "random_plans.md", summary(frame))
    return frame


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=f"python -m {__spec__.name}", description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10_000, help="number of random problems")
    ap.add_argument("--first", type=int, default=0, help="seed of the first run")
    ap.add_argument("--workers", type=int, default=2, help="processes")
    ap.add_argument("--quick", action="store_true", help="24 runs, four of each kind")
    add_data_argument(ap)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/random-plans"))
    args = ap.parse_args(argv)
    if args.runs < 1 or args.workers < 1:
        print("error: --runs and --workers must be at least 1", file=sys.stderr)
        return 2
    frame = run(24 if args.quick else args.runs, args.workers, args.out, args.first)
    print((args.out / "random_plans.md").read_text())
    write_index(args.out, {"runs": len(frame), "report": str(args.out / "random_plans.md")}, ap.description)
    bad = frame.outcome.isin(["violation", "mismatch", "lost output", "traceback"]).sum()
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
