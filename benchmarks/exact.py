"""The exact FSTSP / mFSTSP solver against Murray & Raj's Gurobi runs and the Murray & Chu optima.

Cases
-----
* ``mfstsp``: every 8-customer IP run of ``performance_summary_archive.csv``
  whose problem folder is in ``mfstsp/Problems`` of the data folder (4 vehicle
  types × 1–4 UAVs; Etype 1, both rule flags True, as archived).  Compared
  with the archived Gurobi objective, bound, run time and ``isOptimal``, and
  with the archived solution re-timed by our evaluator.
* ``murray-chu``: every row of ``murray_chu_fstsp/reference_optima.csv``
  of the data folder (24 instances × endurance 20, 40 min × readings
  MC, FM, PO of :meth:`routing.problem.Rules.murray_chu`), compared with the
  listed optimum.

Each case runs :func:`routing.fstsp.exact.solve_exact` once (the heuristic
:func:`routing.fstsp.solve` is not used: the solver starts from the truck-only
tour).  The returned plan is re-evaluated by the validate hook.

Targets (``summary``): on runs the archive marks optimal, prove an objective
within 0.01 % of the archived one; on the others match or beat the archived
incumbent (within the 0.02 s by which archived schedules overlap serialised
operations, ``docs/rules.md`` §"Archived schedules and tolerances"); median of our time / Gurobi's ≤ 0.1.

The data folder (``--data DIR`` or ``TRUCKDRONE_DATA``, :mod:`benchmarks.data`)
holds ``mfstsp/`` and ``murray_chu_fstsp/``; a family whose set is missing
is left out with a note, both missing is an error; ``--quick`` takes a
missing set from the packaged sample.  Writes ``exact.csv`` (resumable) and
``exact.md`` into ``--out``.

    python -m truckdrone.benchmarks.exact --quick
    python -m truckdrone.benchmarks.exact --data DIR --time-limit 600 --out benchmarks/out/exact
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import locate, missing, note
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.instances import mfstsp, murray_chu
from truckdrone.instances.mfstsp_solution import read_solution
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.exact import solve_exact
from truckdrone.routing.solution import Solution, Sortie

ARCHIVE_TOL_S = 0.02
"""Archived schedules start some serialised operations up to 11 ms early (``docs/rules.md`` §"Archived schedules and tolerances")."""

PROOF_REL = 1e-4
"""Gurobi's default relative MIP gap: "optimal within 0.01 %"."""

QUICK_PROBLEMS = ("20170608T121355407419", "20170608T121944818056")
QUICK_MURRAY_CHU = ("20140810T123437v7", "20140810T123440v6")
FAMILIES = {"mfstsp": "mfstsp", "murray-chu": "murray_chu_fstsp"}
"""Case family → its set folder in the data folder (:data:`benchmarks.data.SETS`)."""


def _flag(text: str) -> bool:
    return text.strip() == "True"


def mfstsp_cases(folder, quick: bool = False, time_limit_s: float = 600.0) -> list[dict]:
    """One case per archived 8-customer IP run of the ``mfstsp/`` set ``folder``.

    Runs whose problem folder is absent are left out with a note on stderr.
    """
    root = Path(folder)
    present = {p.name for p in (root / "Problems").iterdir() if mfstsp.is_problem_folder(p)}
    out, absent = [], set()
    with open(root / "performance_summary_archive.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            row = {k.strip(): v.strip() for k, v in row.items()}
            if row["problemType"] != "1" or row["numCustomers"] != "8":
                continue
            if quick and (row["problemName"] not in QUICK_PROBLEMS or row["numUAVs"] not in ("1", "4")):
                continue
            if row["problemName"] not in present:
                absent.add(row["problemName"])
                continue
            name, veh, k = row["problemName"], int(row["vehicleFileID"]), int(row["numUAVs"])
            out.append({"case_id": f"mfstsp/{name}/{veh}/{k}", "family": "mfstsp", "instance": name,
                        "vehicle": veh, "uavs": k, "endurance_min": math.nan, "reading": "",
                        "time_limit_s": float(time_limit_s), "ref_objective_s": float(row["ofv"]),
                        "ref_bound_s": float(row["bestBound"]), "ref_time_s": float(row["totalTime"]),
                        "ref_optimal": _flag(row["isOptimal"]), "data": str(root)})
    if absent:
        note(f"{root / 'Problems'}: no folder of the archived problem(s) {', '.join(sorted(absent))}; "
             "their runs are left out")
    return out


def murray_chu_cases(folder, quick: bool = False, time_limit_s: float = 600.0) -> list[dict]:
    """One case per row of ``reference_optima.csv`` of the ``murray_chu_fstsp/`` set ``folder`` (minutes → s).

    Rows whose instance folder is absent are left out with a note on stderr.
    """
    root = Path(folder)
    out, absent = [], set()
    with open(root / "reference_optima.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if quick and row["instance"] not in QUICK_MURRAY_CHU:
                continue
            if not (root / row["instance"]).is_dir():
                absent.add(row["instance"])
                continue
            e = float(row["endurance_min"])
            out.append({"case_id": f"murray-chu/{row['instance']}/{e:g}/{row['rules']}", "family": "murray-chu",
                        "instance": row["instance"], "vehicle": 0, "uavs": 1, "endurance_min": e,
                        "reading": row["rules"], "time_limit_s": float(time_limit_s),
                        "ref_objective_s": float(row["objective_min"]) * 60.0,
                        "ref_bound_s": float(row["objective_min"]) * 60.0, "ref_time_s": math.nan,
                        "ref_optimal": True, "data": str(root)})
    if absent:
        note(f"{root}: no folder of the instance(s) {', '.join(sorted(absent))}; their rows are left out")
    return out


def problem_of(params: dict):
    """The :class:`routing.problem.Problem` of a case."""
    folder = Path(params["data"])
    if params["family"] == "mfstsp":
        return mfstsp.read_problem(folder / "Problems" / params["instance"], int(params["vehicle"]),
                                   int(params["uavs"]))
    return murray_chu.read_problem(folder / params["instance"], endurance_min=float(params["endurance_min"]),
                                   rules=params["reading"].lower())


def _archived_makespan(params: dict, problem) -> float:
    """The archived IP solution of an mFSTSP run, re-timed by our evaluator (NaN if absent or infeasible)."""
    path = Path(params["data"]) / "Problems" / params["instance"] / \
        f"tbl_solutions_{params['vehicle']}_{params['uavs']}_IP.csv"
    if not path.is_file():
        return math.nan
    ev = evaluate(problem, read_solution(path).solution)
    return ev.makespan_s if ev.feasible else math.nan


def plan_json(solution: Solution) -> str:
    """Route, sorties and operation orders as JSON."""
    return json.dumps({"route": [int(n) for n in solution.truck_route],
                       "sorties": [[int(s.drone), int(s.launch), [int(c) for c in s.customers], int(s.recovery)]
                                   for s in solution.sorties],
                       "orders": {str(n): list(o) for n, o in solution.operation_order.items()}})


def plan_from_json(text: str) -> Solution:
    """Inverse of :func:`plan_json`."""
    d = json.loads(text)
    return Solution(tuple(d["route"]), tuple(Sortie(v, i, tuple(c), k) for v, i, c, k in d["sorties"]),
                    {int(n): tuple(o) for n, o in d["orders"].items()})


def task(params: dict) -> list[dict]:
    """Solve one case and compare it with its reference."""
    problem = problem_of(params)
    result = solve_exact(problem, time_limit_s=float(params["time_limit_s"]))
    ref = float(params["ref_objective_s"])
    obj = result.objective_s
    proved = result.status == "optimal"
    if params["family"] == "mfstsp":
        archived = _archived_makespan(params, problem)
        matches = obj <= ref + ARCHIVE_TOL_S
        target = proved and obj <= ref * (1 + PROOF_REL) + ARCHIVE_TOL_S if params["ref_optimal"] else matches
    else:
        archived = math.nan
        matches = abs(obj - ref) <= 1e-3
        target = proved and matches
    ref_time = float(params["ref_time_s"])
    return [{"status": result.status, "objective_s": obj, "bound_s": result.bound_s, "gap": result.gap,
             "runtime_s": result.runtime_s, "delta_s": obj - ref, "archived_reevaluated_s": archived,
             "time_ratio": result.runtime_s / ref_time if ref_time > 0 else math.nan,
             "matches_reference": bool(matches), "target_met": bool(target),
             "drone_customers": len(result.solution.sorties), "branches": result.statistics.iterations,
             "plan": plan_json(result.solution)}]


def validate(params: dict, rows: list) -> None:
    """The plan, re-evaluated with its operation orders, is feasible and has the reported objective."""
    row = rows[0]
    problem = problem_of(params)
    ev = evaluate(problem, plan_from_json(row["plan"]))
    if not ev.feasible:
        raise ValueError(f"{params['case_id']}: the plan is infeasible: {ev.violations[0]}")
    if abs(ev.makespan_s - row["objective_s"]) > 1e-6 * max(1.0, row["objective_s"]):
        raise ValueError(f"{params['case_id']}: evaluator makespan {ev.makespan_s:.6f} s differs from the "
                         f"reported {row['objective_s']:.6f} s")
    if row["bound_s"] > row["objective_s"] + 1e-9:
        raise ValueError(f"{params['case_id']}: bound {row['bound_s']} above the objective {row['objective_s']}")


def summarise(frame: pd.DataFrame) -> dict:
    """Headline numbers per family."""
    out = {}
    mf = frame[frame["family"] == "mfstsp"]
    if len(mf):
        opt = mf[mf["ref_optimal"]]
        rest = mf[~mf["ref_optimal"]]
        out["mfstsp"] = {
            "runs": len(mf), "proved_optimal": int((mf["status"] == "optimal").sum()),
            "archive_optimal_runs": len(opt), "archive_optimal_reproduced": int(opt["target_met"].sum()),
            "archive_open_runs": len(rest), "archive_open_matched_or_beaten": int(rest["target_met"].sum()),
            "archive_open_beaten_by_more_than_0.02s": int((rest["delta_s"] < -ARCHIVE_TOL_S).sum()),
            "archive_open_proved": int((rest["status"] == "optimal").sum()),
            "median_time_s": round(float(mf["runtime_s"].median()), 3),
            "max_time_s": round(float(mf["runtime_s"].max()), 3),
            "median_gurobi_time_s": round(float(mf["ref_time_s"].median()), 3),
            "median_time_ratio": round(float(mf["time_ratio"].median()), 5),
            "runs_with_time_ratio_above_0.1": int((mf["time_ratio"] > 0.1).sum()),
            "max_gap": float(mf["gap"].max()),
        }
    mc = frame[frame["family"] == "murray-chu"]
    if len(mc):
        out["murray-chu"] = {"runs": len(mc), "proved_optimal": int((mc["status"] == "optimal").sum()),
                             "median_time_s": round(float(mc["runtime_s"].median()), 3),
                             "max_time_s": round(float(mc["runtime_s"].max()), 3)}
        for reading, g in mc.groupby("reading"):
            out["murray-chu"][f"{reading}_equal_to_reference"] = f"{int(g['matches_reference'].sum())}/{len(g)}"
            out["murray-chu"][f"{reading}_above_reference"] = int((g["delta_s"] > 1e-3).sum())
            out["murray-chu"][f"{reading}_below_reference"] = int((g["delta_s"] < -1e-3).sum())
    return out


def _fmt(x, digits=3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    return f"{x:.{digits}f}" if isinstance(x, float) else str(x)


def write_report(frame: pd.DataFrame, summary: dict, path: Path) -> Path:
    """Markdown: the headline numbers, then one table row per run."""
    lines = ["# Exact solver (dynamic programme for one drone, CP-SAT otherwise) against Gurobi (Murray & Raj 2020) "
             "and the Murray & Chu optima", ""]
    for family, numbers in summary.items():
        lines.append(f"## {family}: summary")
        lines.append("")
        lines += [f"- {k}: {v}" for k, v in numbers.items()]
        lines.append("")
    mf = frame[frame["family"] == "mfstsp"].sort_values(["uavs", "vehicle", "instance"])
    if len(mf):
        lines += ["## mfstsp runs (times in s)", "",
                  "| problem | veh | UAVs | status | objective | bound | time | Gurobi objective | Gurobi bound "
                  "| Gurobi time | Gurobi optimal | archived plan re-timed | Δ objective | target |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in mf.itertuples():
            lines.append(f"| {r.instance} | {r.vehicle} | {r.uavs} | {r.status} | {_fmt(r.objective_s)} | "
                         f"{_fmt(r.bound_s)} | {_fmt(r.runtime_s, 2)} | {_fmt(r.ref_objective_s)} | "
                         f"{_fmt(r.ref_bound_s)} | {_fmt(r.ref_time_s, 1)} | {r.ref_optimal} | "
                         f"{_fmt(r.archived_reevaluated_s)} | {_fmt(r.delta_s, 4)} | {'yes' if r.target_met else 'NO'} |")
        lines.append("")
    mc = frame[frame["family"] == "murray-chu"].sort_values(["instance", "endurance_min", "reading"])
    if len(mc):
        lines += ["## murray-chu runs (minutes)", "",
                  "| instance | E [min] | reading | status | objective | bound | time [s] | reference optimum "
                  "| Δ [min] |", "|---|---|---|---|---|---|---|---|---|"]
        for r in mc.itertuples():
            lines.append(f"| {r.instance} | {r.endurance_min:g} | {r.reading} | {r.status} | "
                         f"{_fmt(r.objective_s / 60, 6)} | {_fmt(r.bound_s / 60, 6)} | {_fmt(r.runtime_s, 2)} | "
                         f"{_fmt(r.ref_objective_s / 60, 6)} | {_fmt(r.delta_s / 60, 6)} |")
        lines.append("")
    write_text_atomic(path, "\n".join(lines))
    return path


def run(out_dir, quick: bool = False, workers: int = 1, executor: str = "local", scheduler: str | None = None,
        progress: bool = True, time_limit_s: float | None = None, data=None,
        families=("mfstsp", "murray-chu")) -> dict:
    """Run the cases, validate, write ``exact.csv`` and ``exact.md``; return the summary.

    ``time_limit_s`` per run (default 600 s, quick 60 s).  ``workers > 1``
    runs cases side by side, which slows each (CP-SAT uses every CPU).
    ``data``: the data folder (module docstring).
    """
    unknown = [f for f in families if f not in FAMILIES]
    if unknown:
        raise InputError(f"families: expected mfstsp and/or murray-chu, got {', '.join(unknown)}")
    folders = {f: locate(FAMILIES[f], data, quick) for f in families}
    if not any(folders.values()):
        raise InputError(missing([FAMILIES[f] for f in families], data))
    for family, folder in folders.items():
        if folder is None:
            note(f"{missing([FAMILIES[family]], data)}; the {family} cases are left out")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    limit = float(time_limit_s or (60.0 if quick else 600.0))
    cases = []
    if folders.get("mfstsp"):
        cases += mfstsp_cases(folders["mfstsp"], quick, limit)
    if folders.get("murray-chu"):
        cases += murray_chu_cases(folders["murray-chu"], quick, limit)
    if not cases:
        raise InputError(f"no cases for families {families}")
    frame = run_sweep(pd.DataFrame(cases), task, out_dir / "exact.csv", validate=validate, workers=workers,
                      executor=executor, scheduler=scheduler, progress=progress, desc="exact")
    summary = summarise(frame)
    report = write_report(frame, summary, out_dir / "exact.md")
    return {"csv": str(out_dir / "exact.csv"), "report": str(report), **summary}


def _extend(parser) -> None:
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per run (default 600, quick 60)")
    parser.add_argument("--families", default="mfstsp,murray-chu", help="mfstsp, murray-chu or both (comma-separated)")


def _extra(args) -> dict:
    return {"time_limit_s": args.time_limit, "data": args.data, "families": tuple(args.families.split(","))}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/exact", argv, _extend, _extra)


if __name__ == "__main__":
    raise SystemExit(main())
