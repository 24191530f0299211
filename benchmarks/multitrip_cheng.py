"""Multi-trip drone routing against Cheng, Adulyasak & Rousseau's (2020) published results on Set A1.

Cases
-----
Read from the tables beside the instances in the ``cheng_drp_a`` data folder
(``published_results.csv``: Tables C1 and C6; ``published_linear_results.csv``:
Table C2), every instance under the paper's model (:func:`instances.cheng.read_cheng`,
preset ``cheng-2020``) and each of its objectives R (``travel``), E
(``energy-cost``) and R + E (``travel+energy-cost``):

``C1``
    10–30 customers, :func:`routing.multitrip.solve` ``method="exact"``
    under ``rh`` (their function).  Ours matches when it rounds to their
    printed upper bound (one decimal); their optimum counts as proven when
    the printed gap is 0.0 and they stopped before their 4 h limit.
``C6``
    35–50 customers, ``method="heuristic"`` (60 s by default), against their
    best upper bound after 12 h.
``C2``
    The plans of Table C2: planned under ``linear`` (their α = 0.217 kW/kg,
    β = 0.185 kW) with R_a (``travel``, ties broken by the planning model's
    energy) and (R + E)_a (``travel+energy-cost``), exact, then re-evaluated
    under ``rh``: whether a trip breaks the battery (their ``T``/``F``) and
    the plan's energy under both functions [kWh].

Every plan is re-checked by the independent evaluator
(:func:`routing.multitrip.evaluate.evaluate`) under the model it was planned
with (the sweep's validation: feasible, same objective value) and under the
other model (``rh`` ↔ ``linear``): ``other_feasible``.

Our time is wall time on this machine (CP-SAT with its default workers);
theirs is Gurobi CPU time as printed.  Writes ``multitrip_cheng.csv``
(resumable), ``multitrip_cheng.md`` into ``--out``.

    truckdrone benchmark multitrip-cheng --data DIR [--quick] [--exact-limit S] [--heuristic-limit S]
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import note, require
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic

OBJECTIVES = {"R": ("travel",), "E": ("energy-cost",), "RE": ("travel+energy-cost",)}
"""The paper's objectives (their column prefixes) as our lexicographic objectives."""

LINEAR_OBJECTIVES = {"Ra": ("travel", "energy"), "REa": ("travel+energy-cost",)}
"""Table C2's objectives planned under the linear function (R_a ties broken by its energy)."""

CPU_LIMIT_S = {"C1": 14400.0, "C6": 43200.0, "C2": 14400.0}
"""Their time limit per table [s]: a run that stopped before it with gap 0.0 proved optimality."""

QUICK = ("Set_A1_Cust_10_1", "Set_A1_Cust_10_4", "Set_A1_Cust_15_2", "Set_A1_Cust_35_1")
"""Instances of a ``--quick`` run (C1 and C2 for the first three, C6 for the last)."""

ENERGY_TOL_REL = 0.005
"""Relative tolerance of the Table C2 energy comparison."""

J_PER_KWH = 3.6e6


def published(folder: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(Tables C1 + C6, Table C2) as printed, one row per instance, with its file name in ``instance_file``."""
    frames = []
    for name in ("published_results.csv", "published_linear_results.csv"):
        path = folder / name
        if not path.is_file():
            raise InputError(f"{path}: no such file (the cheng_drp_a folder holds the paper's tables beside the instances)")
        frame = pd.read_csv(path, comment="#", keep_default_na=False)
        frame["instance_file"] = [f"Set_{s}_Cust_{c}_{i}" for s, c, i in zip(frame["set"], frame["customers"], frame["instance"])]
        frames.append(frame)
    return frames[0], frames[1]


def cases(folder: Path, quick: bool, exact_limit_s: float, heuristic_limit_s: float) -> pd.DataFrame:
    """One row per (table, instance, objective)."""
    results, linear = published(folder)
    rows = []
    for rec in results.to_dict("records"):
        if quick and rec["instance_file"] not in QUICK:
            continue
        exact = rec["table"] == "C1"
        for tag, objective in OBJECTIVES.items():
            rows.append(_case(folder, rec, tag, objective, "rh", "exact" if exact else "heuristic",
                              exact_limit_s if exact else heuristic_limit_s))
    for rec in linear.to_dict("records"):
        if quick and rec["instance_file"] not in QUICK:
            continue
        for tag, objective in LINEAR_OBJECTIVES.items():
            rows.append(_case(folder, rec, tag, objective, "linear", "exact", exact_limit_s))
    table = pd.DataFrame(rows)
    present = table["path"].map(lambda f: Path(f).is_file())
    if not present.all():
        absent = sorted(set(table.loc[~present, "instance"]))
        note(f"{folder}: no file for {len(absent)} instance(s) of the tables ({', '.join(absent[:3])}"
             f"{', …' if len(absent) > 3 else ''}); their cases are left out")
    if not present.any():
        raise InputError(f"{folder}: none of the instance files of the published tables is there")
    return table[present].reset_index(drop=True)


def _case(folder: Path, rec: dict, tag: str, objective: tuple[str, ...], energy: str, method: str,
          limit_s: float) -> dict:
    prefix = tag
    return {"case_id": f"{rec['table']}:{rec['instance_file']}:{tag}", "table": rec["table"],
            "instance": rec["instance_file"], "customers": int(rec["customers"]), "objective_tag": tag,
            "objective": ",".join(objective), "energy": energy, "method": method, "time_limit_s": float(limit_s),
            "path": str(folder / f"{rec['instance_file']}.txt"),
            "published_ub": float(rec[f"{prefix}_ub"]), "published_lb": float(rec[f"{prefix}_lb"]),
            "published_gap_pct": float(rec[f"{prefix}_gap_pct"]), "published_cpu_s": float(rec[f"{prefix}_cpu_s"]),
            "published_drones": int(rec[f"{prefix}_drones"]), "published_trips": int(rec[f"{prefix}_trips"]),
            "published_violated": rec.get(f"{prefix}_energy_violated", ""),
            "published_linear_kwh": float(rec.get(f"{prefix}_linear_energy_kwh", math.nan) or math.nan),
            "published_nonlinear_kwh": float(rec.get(f"{prefix}_nonlinear_energy_kwh", math.nan) or math.nan)}


def _problem(params: dict, energy: str | None = None):
    from truckdrone.instances.cheng import read_cheng
    return read_cheng(params["path"], objective=tuple(params["objective"].split(",")), energy=energy or params["energy"])


def _other(energy: str) -> str:
    return "linear" if energy == "rh" else "rh"


def task(params: dict) -> list[dict]:
    """Solve one case, evaluate its plan under both functions."""
    from truckdrone.routing.multitrip import solve
    from truckdrone.routing.multitrip.evaluate import evaluate
    problem = _problem(params)
    result = solve(problem, method=params["method"], time_limit_s=params["time_limit_s"], seed=0)
    first = problem.objective[0]
    row = {"status": result.status, "value": math.nan, "bound": math.nan, "runtime_s": result.runtime_s,
           "feasible": False, "drones": 0, "trips": 0, "other_feasible": False, "other_violated": "",
           "linear_kwh": math.nan, "nonlinear_kwh": math.nan, "plan": "[]"}
    if result.solution is None:
        return [row]
    ev = result.evaluation
    other = evaluate(_problem(params, _other(params["energy"])), result.solution)
    energies = {params["energy"]: ev.energy_j, _other(params["energy"]): other.energy_j}
    violated = any(not t.energy_ok for t in other.trips)
    row.update(value=ev.objective(first), feasible=bool(ev.feasible), drones=ev.drones_used, trips=len(ev.trips),
               other_feasible=bool(other.feasible), other_violated="T" if violated else "F",
               linear_kwh=energies["linear"] / J_PER_KWH, nonlinear_kwh=energies["rh"] / J_PER_KWH,
               plan=json.dumps([[t.drone, list(t.customers), t.start_s] for t in result.solution.trips]))
    if result.bound_s is not None and first == "makespan":
        row["bound"] = result.bound_s
    return [row]


def validate(params: dict, rows: list) -> None:
    """Re-evaluate the plan under its planning model: feasible, and the value the row states."""
    from truckdrone.routing.multitrip.evaluate import evaluate
    from truckdrone.routing.multitrip.solution import MultiTripSolution, Trip
    row = rows[0]
    plan = json.loads(row["plan"])
    if not plan:
        return
    problem = _problem(params)
    ev = evaluate(problem, MultiTripSolution(tuple(Trip(d, tuple(c), s) for d, c, s in plan)))
    if not ev.feasible:
        raise AssertionError(f"{params['case_id']}: the evaluator rejects the plan: {ev.violations[0]}")
    value = ev.objective(problem.objective[0])
    if not math.isclose(value, row["value"], rel_tol=1e-9, abs_tol=1e-6):
        raise AssertionError(f"{params['case_id']}: the evaluator finds {value}, the row says {row['value']}")


def compare(results: pd.DataFrame) -> pd.DataFrame:
    """Per case: ours rounded to one decimal against their printed upper bound, and whether they proved it."""
    out = results.copy()
    out["ours_1dp"] = out["value"].map(lambda v: round(float(v) + 1e-9, 1) if np.isfinite(v) else math.nan)
    out["published_proven"] = (out["published_gap_pct"] == 0.0) & (out["published_cpu_s"] < out["table"].map(CPU_LIMIT_S))
    out["match"] = np.isclose(out["ours_1dp"], out["published_ub"], atol=1e-6)
    out["better"] = out["ours_1dp"] < out["published_ub"] - 1e-6
    out["time_ratio"] = out["runtime_s"] / out["published_cpu_s"].clip(lower=0.1)
    linear = out["table"] == "C2"
    for col in ("linear", "nonlinear"):
        rel = (out[f"{col}_kwh"] - out[f"published_{col}_kwh"]) / out[f"published_{col}_kwh"]
        out[f"{col}_kwh_rel"] = rel.where(linear)
    out["violated_match"] = (out["other_violated"] == out["published_violated"]).where(linear)
    return out


def _fmt(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "" if not np.isfinite(v) else f"{v:.1f}" if abs(v) >= 10 else f"{v:.4g}"
    return str(v)


def _table(frame: pd.DataFrame) -> list[str]:
    head = "| " + " | ".join(frame.columns) + " |"
    rule = "|" + "---|" * len(frame.columns)
    return [head, rule, *("| " + " | ".join(_fmt(v) for v in row) + " |" for row in frame.itertuples(index=False))]


def report(frame: pd.DataFrame) -> tuple[list[str], dict]:
    """Markdown lines and the summary numbers."""
    lines = ["# Cheng, Adulyasak & Rousseau (2020) Set A1: ours against their tables", "",
             "Instances read under the paper's model (preset `cheng-2020`, `docs/multitrip.md` §\"Cheng et al.'s "
             "model\"). *ours* is our value rounded to 0.1 as they print; *theirs* their best upper bound; "
             "*proven*: their gap 0.0 within their time limit. Our time is wall time on this machine, theirs "
             "Gurobi CPU time. Every plan passed the independent evaluator under its planning model.", ""]
    summary: dict = {}
    c1 = frame[frame["table"] == "C1"]
    if len(c1):
        proven = c1[c1["published_proven"]]
        ours_opt = c1[c1["status"] == "optimal"]
        ratio = float(np.median(c1["time_ratio"])) if len(c1) else math.nan
        summary.update(c1_cases=len(c1), c1_their_proven=len(proven), c1_matched_proven=int(proven["match"].sum()),
                       c1_ours_optimal=len(ours_opt), c1_better=int(c1["better"].sum()),
                       c1_median_time_ratio=ratio)
        lines += ["## Table C1: exact, 10–30 customers", "",
                  f"{int(proven['match'].sum())} of their {len(proven)} proven optima reproduced (same value at "
                  f"0.1); {len(ours_opt)} of {len(c1)} runs proven optimal by us; {int(c1['better'].sum())} below "
                  f"their upper bound. Median time ratio ours / theirs: {ratio:.3g}.", "",
                  *_table(c1[["instance", "objective_tag", "ours_1dp", "published_ub", "published_lb", "published_proven",
                              "status", "match", "runtime_s", "published_cpu_s", "drones", "published_drones", "trips",
                              "published_trips"]].rename(columns=_NAMES)), ""]
    c6 = frame[frame["table"] == "C6"]
    if len(c6):
        summary.update(c6_cases=len(c6), c6_at_least_as_good=int((c6["match"] | c6["better"]).sum()),
                       c6_better=int(c6["better"].sum()))
        gap = 100 * (c6["ours_1dp"] - c6["published_ub"]) / c6["published_ub"]
        lines += ["## Table C6: heuristic, 35–50 customers", "",
                  f"{int((c6['match'] | c6['better']).sum())} of {len(c6)} runs at or below their best upper bound "
                  f"({int(c6['better'].sum())} below); median gap to it {float(np.median(gap)):.2f} %.", "",
                  *_table(c6.assign(gap_pct=gap)[["instance", "objective_tag", "ours_1dp", "published_ub", "published_lb",
                                                  "gap_pct", "runtime_s", "published_cpu_s", "trips",
                                                  "published_trips"]].rename(columns=_NAMES)), ""]
    c2 = frame[frame["table"] == "C2"]
    if len(c2):
        ok = c2["linear_kwh_rel"].abs().le(ENERGY_TOL_REL) & c2["nonlinear_kwh_rel"].abs().le(ENERGY_TOL_REL)
        summary.update(c2_cases=len(c2), c2_flags_matched=int(c2["violated_match"].sum()),
                       c2_energies_within=int(ok.sum()), c2_value_matched=int(c2["match"].sum()))
        lines += ["## Table C2: planned under the linear function, re-evaluated under theirs", "",
                  f"Battery-violation flag reproduced on {int(c2['violated_match'].sum())} of {len(c2)} plans; both "
                  f"energies within ±{100 * ENERGY_TOL_REL:g} % on {int(ok.sum())}; objective value equal at 0.1 on "
                  f"{int(c2['match'].sum())}.", "",
                  *_table(c2[["instance", "objective_tag", "ours_1dp", "published_ub", "other_violated",
                              "published_violated", "linear_kwh", "published_linear_kwh", "nonlinear_kwh",
                              "published_nonlinear_kwh", "runtime_s"]].rename(columns=_NAMES)), ""]
    return lines, summary


_NAMES = {"objective_tag": "obj", "ours_1dp": "ours", "published_ub": "theirs", "published_lb": "their lb",
          "published_proven": "proven", "runtime_s": "our s", "published_cpu_s": "their s",
          "published_drones": "their drones", "published_trips": "their trips", "gap_pct": "gap %",
          "other_violated": "breaks battery", "published_violated": "theirs breaks",
          "linear_kwh": "linear kWh", "published_linear_kwh": "their linear", "nonlinear_kwh": "nonlinear kWh",
          "published_nonlinear_kwh": "their nonlinear"}


def run(out_dir="benchmarks/out/multitrip_cheng", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None, exact_limit_s: float | None = None,
        heuristic_limit_s: float | None = None, tables: str = "C1,C6,C2") -> dict:
    """Run the benchmark; returns the summary numbers."""
    folder = require("cheng_drp_a", data, quick)
    exact = exact_limit_s if exact_limit_s is not None else (60.0 if quick else 600.0)
    heuristic = heuristic_limit_s if heuristic_limit_s is not None else (20.0 if quick else 60.0)
    table = cases(folder, quick, exact, heuristic)
    wanted = [t.strip() for t in tables.split(",") if t.strip()]
    bad = [t for t in wanted if t not in CPU_LIMIT_S]
    if bad:
        raise InputError(f"--tables: unknown table {bad[0]!r}; choose from {', '.join(CPU_LIMIT_S)}")
    table = table[table["table"].isin(wanted)].reset_index(drop=True)
    if table.empty:
        raise InputError(f"no case of table(s) {tables} in {folder}")
    if quick:
        note(f"--quick: instances {', '.join(QUICK)} only")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = run_sweep(table, task, out / "multitrip_cheng.csv", validate=validate, workers=workers,
                        executor=executor, scheduler=scheduler, desc="multitrip-cheng")
    lines, summary = report(compare(results))
    write_text_atomic(out / "multitrip_cheng.md", "\n".join(lines))
    return {"csv": str(out / "multitrip_cheng.csv"), "report": str(out / "multitrip_cheng.md"), **summary}


def _extend(parser) -> None:
    parser.add_argument("--exact-limit", type=float, default=None, help="seconds per exact run (default 600, quick 60)")
    parser.add_argument("--heuristic-limit", type=float, default=None,
                        help="seconds per heuristic run on Table C6 (default 60, quick 20)")
    parser.add_argument("--tables", default="C1,C6,C2", help="tables to run, comma separated (default C1,C6,C2)")


def _extra(args) -> dict:
    return {"data": args.data, "exact_limit_s": args.exact_limit, "heuristic_limit_s": args.heuristic_limit,
            "tables": args.tables}


def main(argv=None) -> int:
    return benchmark_main(run, "Multi-trip drone routing against Cheng et al.'s (2020) published results",
                          "benchmarks/out/multitrip_cheng", argv, _extend, _extra)


if __name__ == "__main__":
    raise SystemExit(main())
