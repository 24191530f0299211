"""How the choice of energy model changes truck-and-drone routes (after Murray & Raj 2020).

For each problem, vehicle type and drone count, a plan is made under each
*planning* model (``mfstsp-nonlinear``, ``mfstsp-linear``, ``fixed-time``,
``fixed-range``, ``unlimited``, ``r3``, ``ld``, ``rh`` by default), then the
same decisions — truck route, sorties, operation orders — are re-evaluated
by the independent evaluator (:func:`routing.evaluate.evaluate`) under every
*evaluation* model.  All models describe the same drone
(:func:`benchmarks.problems.physical_drone`) with the vehicle file's battery.
The reference model, the most complete of Murray & Raj's, is
``mfstsp-nonlinear``.

Planners: ``fstsp`` (:func:`routing.fstsp.solve`, seeded, stopped after
``iterations`` iterations or ``time_limit_s``) and ``archive`` (Murray &
Raj's archived heuristic solution, planned under their nonlinear model; only
for the ``mfstsp`` problems).

One CSV row per (case, evaluation model), in ``model_routes.csv``:
makespan, feasibility, sorties, drone customers, sorties over their
endurance, drone energy (total, per delivery, and the part spent outside
cruise: take-off, landing and hovering while waiting) and the plan itself
(JSON).  :func:`summarise` adds, against the plan made under the reference
model for the same problem, the share of customers whose server (truck or
drone) changed and the edit distance between the two truck tours.  The
report ``model_routes.md`` has the feasibility matrix and the summary; the
PNGs plot them.

Run ``truckdrone benchmark model-routes`` or ``python -m truckdrone.benchmarks.model_routes``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import require
from truckdrone.benchmarks.problems import mfstsp_problem_names, problem_under
from truckdrone.benchmarks.route_report import plot_all, summarise, write_report
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy.errors import InputError
from truckdrone.energy.profile import SegmentKind
from truckdrone.instances.mfstsp_solution import read_solution
from truckdrone.routing.evaluate import TOL_S, evaluate
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sorties import route_flight_profile

REFERENCE = "mfstsp-nonlinear"
MODELS = ("mfstsp-nonlinear", "mfstsp-linear", "fixed-time", "fixed-range", "unlimited", "r3", "ld", "rh")
PLANNERS = ("fstsp", "archive")


# --- cases -----------------------------------------------------------------------------------------
def cases(problems, vehicles=(101,), n_uavs=(1, 2), plan_models=MODELS, eval_models=MODELS, planner="fstsp",
          iterations=400, time_limit_s=20.0, seed=0, data=None) -> pd.DataFrame:
    """The case table.

    Parameters
    ----------
    problems : list of (source, name)
        ``("mfstsp", folder name)`` or ``("generated", "gen-<customers>-<seed>")``.
    vehicles, n_uavs : sequences of int
        Murray & Raj vehicle files (101–104) and drone counts.
    plan_models, eval_models : sequences of str
        Models to plan under and to re-evaluate under.
    planner : {"fstsp", "archive"}
    iterations, time_limit_s : int, float
        The search stops at whichever comes first.
    seed : int
    data : str, optional
        The ``mfstsp/`` set folder of the ``mfstsp`` problems.
    """
    if planner not in PLANNERS:
        raise InputError(f"planner: expected one of {', '.join(PLANNERS)}, got {planner!r}")
    if planner == "archive":
        plan_models = (REFERENCE,)
    rows = []
    for source, name in problems:
        for v in vehicles:
            for k in n_uavs:
                for m in plan_models:
                    rows.append({"case_id": f"{name}/{v}/{k}/{planner}/{m}", "source": source, "problem": name,
                                 "vehicles": int(v), "n_uavs": int(k), "planner": planner, "plan_model": m,
                                 "eval_models": ",".join(eval_models), "iterations": int(iterations),
                                 "time_limit_s": float(time_limit_s), "seed": int(seed),
                                 "data": "" if data is None else str(data)})
    return pd.DataFrame(rows)


# --- one case --------------------------------------------------------------------------------------
def solution_to_json(solution: Solution) -> str:
    """Route, sorties and operation orders as compact JSON."""
    return json.dumps({"route": list(solution.truck_route),
                       "sorties": [[s.drone, s.launch, list(s.customers), s.recovery] for s in solution.sorties],
                       "orders": {str(k): list(v) for k, v in solution.operation_order.items()}},
                      separators=(",", ":"))


def solution_from_json(text: str) -> Solution:
    """Inverse of :func:`solution_to_json`."""
    d = json.loads(text)
    return Solution(tuple(d["route"]), tuple(Sortie(a, b, tuple(c), e) for a, b, c, e in d["sorties"]),
                    {int(k): tuple(v) for k, v in d["orders"].items()})


def _problem(params: dict, model: str):
    return problem_under(params["source"], params["problem"], int(params["vehicles"]), int(params["n_uavs"]),
                         model, params["data"] or None)


def plan(params: dict) -> tuple[Solution | None, float, str]:
    """(solution, the planner's objective [s], status) of one case."""
    problem = _problem(params, params["plan_model"])
    if params["planner"] == "archive":
        if params["source"] != "mfstsp":
            raise InputError("planner archive: only the mfstsp problems have archived solutions")
        path = (Path(params["data"]) / "Problems" / params["problem"] /
                f"tbl_solutions_{params['vehicles']}_{params['n_uavs']}_Heuristic.csv")
        archived = read_solution(path)
        return archived.solution, float(archived.objective_s), "archived"
    try:
        from truckdrone.routing.fstsp import solve
        from truckdrone.routing.stop import MaxIterations, MaxRuntime
    except ImportError as exc:
        raise InputError(f"planner fstsp is not available ({exc})") from None
    result = solve(problem, stop=MaxIterations(int(params["iterations"])) | MaxRuntime(float(params["time_limit_s"])),
                   seed=int(params["seed"]))
    return result.solution, float(result.objective_s), result.status


def best_evaluation(problem, solution: Solution):
    """The better of evaluating with the plan's operation orders and with orders searched afresh."""
    first = evaluate(problem, solution)
    if not solution.operation_order:
        return first
    second = evaluate(problem, solution.without_order())
    key = lambda ev: (not ev.feasible, len(ev.violations), ev.makespan_s)  # noqa: E731
    return min((first, second), key=key)


def energy_split(problem, evaluation) -> tuple[float, float, float]:
    """Drone energy [J]: total, in cruise, and hovering while waiting (NaN for limit models)."""
    timings = evaluation.schedule.sorties if evaluation.schedule else ()
    if not timings:
        return 0.0, 0.0, 0.0
    total = cruise = hover = 0.0
    for t in timings:
        dtype = problem.uav(t.sortie.drone).type
        model = dtype.model
        if model.kind == "limit":
            return math.nan, math.nan, math.nan
        profile = route_flight_profile(problem, dtype, [np.array([n]) for n in t.sortie.stops])
        seg = model.segment_power_w(profile) * profile.duration_s
        cruise += float(np.sum(seg[profile.kind == SegmentKind.CRUISE]))
        hover += float(model.hover_power_w(profile.final_payload_kg)[0]) * t.hover_s
        total += t.energy_j
    return total, cruise, hover


def evaluation_row(problem, solution: Solution, model: str) -> dict:
    """Makespan, feasibility, sorties over endurance and energy of ``solution`` under ``model``."""
    ev = best_evaluation(problem, solution)
    timings = ev.schedule.sorties if ev.schedule else ()
    over = sum(1 for t in timings if t.endurance_s == -math.inf or t.slack_s < -TOL_S)
    if ev.schedule is None:
        over = len(solution.sorties)
    total, cruise, hover = energy_split(problem, ev)
    n_drone = len(solution.drone_customers)
    return {"eval_model": model, "makespan_s": ev.makespan_s, "feasible": bool(ev.feasible),
            "n_violations": len(ev.violations), "first_violation": ev.violations[0] if ev.violations else "",
            "sorties_over_endurance": over, "drone_energy_j": total,
            "energy_per_drone_delivery_j": total / n_drone if n_drone else math.nan,
            "cruise_energy_j": cruise, "hover_energy_j": hover,
            "min_slack_s": min((t.slack_s for t in timings), default=math.nan)}


def task(params: dict) -> list[dict]:
    """Plan under ``plan_model``, re-evaluate under every evaluation model."""
    solution, objective, status = plan(params)
    if solution is None:
        return [{"eval_model": params["plan_model"], "status": status, "planner_objective_s": objective,
                 "feasible": False, "solution": ""}]
    problem = _problem(params, params["plan_model"])
    common = {"status": status, "planner_objective_s": objective, "n_customers": problem.n_customers,
              "n_sorties": len(solution.sorties), "n_drone_customers": len(solution.drone_customers),
              "solution": solution_to_json(solution)}
    rows = []
    for model in params["eval_models"].split(","):
        rows.append({**common, **evaluation_row(_problem(params, model), solution, model)})
    return rows


def validate(params: dict, rows: list[dict]) -> None:
    """Re-check a case with the evaluator.

    The plan, evaluated under its planning model with its own operation
    orders, must be feasible and have the planner's objective (within 1e-6 s
    relative); every row must count the customers right.
    """
    if not rows[0].get("solution"):
        return
    solution = solution_from_json(rows[0]["solution"])
    problem = _problem(params, params["plan_model"])
    ev = evaluate(problem, solution)
    if not ev.feasible:
        raise ValueError(f"{params['case_id']}: the plan is infeasible under its own model: {ev.violations[0]}")
    objective = rows[0]["planner_objective_s"]
    if abs(ev.makespan_s - objective) > 1e-6 * max(1.0, objective) + (0.02 if params["planner"] == "archive" else 0):
        raise ValueError(f"{params['case_id']}: evaluator makespan {ev.makespan_s:.6f} s differs from the "
                         f"planner's objective {objective:.6f} s")
    served = sorted(solution.truck_customers(problem.end_depot) + solution.drone_customers)
    if served != list(problem.customers):
        raise ValueError(f"{params['case_id']}: the plan does not serve every customer once")
    own = [r for r in rows if r["eval_model"] == params["plan_model"]]
    if own and not own[0]["feasible"]:
        raise ValueError(f"{params['case_id']}: the row of the planning model says infeasible")


# --- run -------------------------------------------------------------------------------------------
def default_problems(quick: bool, folder, generated: int = 0) -> list[tuple[str, str]]:
    """The 10- and 25-customer problems of the ``mfstsp/`` folder (quick: two of each), plus ``generated``
    random 25-customer ones."""
    names = mfstsp_problem_names((10, 25), folder, per_size=2 if quick else None)
    out = [("mfstsp", n) for n in names]
    out += [("generated", f"gen-25-{s}") for s in range(generated)]
    return out


def run(out_dir, quick: bool = False, workers: int = 1, executor: str = "local", scheduler: str | None = None,
        progress: bool = True, problems=None, vehicles=None, n_uavs=None, plan_models=MODELS,
        eval_models=MODELS, planner: str = "fstsp", iterations: int | None = None,
        time_limit_s: float | None = None, seed: int = 0, data=None, generated: int | None = None) -> dict:
    """Plan, re-evaluate, summarise, plot.

    Defaults: every 10- and 25-customer mFSTSP problem and 2 generated ones,
    vehicle file 101 with 1 and 2 drones, 500 iterations or 15 s per plan.
    ``quick``: two problems of each size, 300 iterations or 8 s.  ``data``:
    the data folder holding ``mfstsp/`` (:mod:`benchmarks.data`; quick: the
    packaged sample when absent), read only when a problem is an ``mfstsp`` one.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    folder = None
    if problems is None or any(source == "mfstsp" for source, _ in problems):
        folder = require("mfstsp", data, quick)
    if problems is None:
        problems = default_problems(quick, folder, (0 if quick else 2) if generated is None else generated)
    vehicles = vehicles or (101,)
    n_uavs = n_uavs or (1, 2)
    iterations = iterations or (300 if quick else 500)
    time_limit_s = time_limit_s or (8.0 if quick else 15.0)
    eval_models = tuple(eval_models) + (() if REFERENCE in eval_models else (REFERENCE,))
    table = cases(problems, vehicles, n_uavs, plan_models, eval_models, planner, iterations, time_limit_s, seed, folder)
    frame = run_sweep(table, task, out_dir / "model_routes.csv", validate=validate, workers=workers,
                      executor=executor, scheduler=scheduler, progress=progress, desc="model-routes")
    summary = summarise(frame, REFERENCE, list(MODELS) + list(plan_models) + list(eval_models))
    report = write_report(summary, out_dir / "model_routes.md", REFERENCE)
    figures = plot_all(summary, out_dir, REFERENCE)
    by_plan = summary["by_plan"].set_index("plan_model")
    headline = {m: {"sorties_infeasible_under_reference": round(float(by_plan.loc[m, "sorties_infeasible_ref"]), 4),
                    "plans_infeasible_under_reference": round(float(by_plan.loc[m, "plans_infeasible_ref"]), 4)}
                for m in by_plan.index}
    return {"csv": str(out_dir / "model_routes.csv"), "report": str(report), "figures": [str(p) for p in figures],
            "cases": len(table), "headline": headline}


def _extend(parser) -> None:
    parser.add_argument("--models", default=",".join(MODELS), help="planning models, comma-separated")
    parser.add_argument("--eval-models", default=",".join(MODELS), help="evaluation models, comma-separated")
    parser.add_argument("--vehicles", default=None, help="vehicle files, e.g. 101,103 (default 101)")
    parser.add_argument("--uavs", default=None, help="drone counts, e.g. 1,2")
    parser.add_argument("--planner", choices=PLANNERS, default="fstsp")
    parser.add_argument("--iterations", type=int, default=None)
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per plan")
    parser.add_argument("--generated", type=int, default=None, help="number of generated 25-customer problems")
    parser.add_argument("--seed", type=int, default=0)


def _ints(text):
    return tuple(int(x) for x in text.split(",")) if text else None


def _extra(args) -> dict:
    return {"plan_models": tuple(args.models.split(",")), "eval_models": tuple(args.eval_models.split(",")),
            "vehicles": _ints(args.vehicles), "n_uavs": _ints(args.uavs), "planner": args.planner,
            "iterations": args.iterations, "time_limit_s": args.time_limit, "generated": args.generated,
            "data": args.data, "seed": args.seed}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/model-routes", argv, _extend, _extra)


if __name__ == "__main__":
    raise SystemExit(main())
