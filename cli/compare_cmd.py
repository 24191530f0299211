"""``truckdrone compare``: plan one problem under several energy models and evaluate every plan under each."""

from __future__ import annotations

import math

from truckdrone.cli.loading import FORMATS, load_problem
from truckdrone.cli.output import add_map_tiles, add_no_clobber, check_outputs, map_tiles_note
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output
from truckdrone.instances.json_solution import sortie_record
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxRuntime


def add_parser(sub) -> None:
    q = sub.add_parser("compare", help="plan under several energy models; evaluate every plan under each",
                       description="Read PROBLEM once per energy model of --energy, plan it under each, then "
                                   "evaluate every plan under every model: feasibility matrix, makespans and drone "
                                   "energy per delivery; --html adds the plans' maps, timelines and energy charts.")
    q.add_argument("problem", help="problem folder or file")
    q.add_argument("--energy", required=True, metavar="A,B,...",
                   help="two or more energy model names, comma-separated (truckdrone energy models)")
    q.add_argument("--format", default="auto", choices=FORMATS)
    q.add_argument("--problem", dest="problem_kind", default=None, choices=["multitrip"],
                   help="multitrip: read a Murray & Raj folder as a drone-only problem")
    q.add_argument("--vehicles", default=None, help="mFSTSP vehicle file: 101-104 or a path (default 101)")
    q.add_argument("--drones", type=int, default=None, help="number of drones")
    q.add_argument("--endurance-min", type=float, default=None, help="Murray & Chu instances: endurance [min]")
    q.add_argument("--rules", default=None, choices=["mc", "fm", "po"], help="Murray & Chu rule reading")
    q.add_argument("--method", default="heuristic", choices=["heuristic", "exact"])
    q.add_argument("--time-limit", type=float, default=10.0, help="wall time limit of each plan [s]")
    q.add_argument("--seed", type=int, default=0)
    q.add_argument("--html", default=None, metavar="FILE", help="write the comparison as one self-contained HTML file")
    add_map_tiles(q)
    add_no_clobber(q)
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_compare)


def _models(value: str) -> list[str]:
    models = [m.strip() for m in value.split(",") if m.strip()]
    if len(models) < 2:
        raise InputError(f"--energy: give two or more models separated by commas, got {value!r}")
    if len(set(models)) != len(models):
        raise InputError(f"--energy: a model is named twice in {value!r}")
    return models


def _num(x):
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def cmd_compare(args):
    models = _models(args.energy)
    if not args.time_limit > 0:
        raise InputError(f"--time-limit must be positive, got {args.time_limit}")
    check_outputs({"--html": args.html})
    problems = {m: load_problem(args.problem, args.format, args.vehicles, args.drones, m, args.endurance_min,
                                args.rules, drones_only=args.problem_kind == "multitrip") for m in models}
    results = {m: solve(p, stop=MaxRuntime(args.time_limit), method=args.method, seed=args.seed)
               for m, p in problems.items()}
    from truckdrone.routing.html_report import compare, write_html

    comparison = compare(problems, results, tiles=args.map_tiles)
    name = problems[models[0]].name
    map_tiles_note(args, problems[models[0]])
    if args.html:
        with open_output(args.html) as fh:
            write_html(fh, comparison, title=f"{name}: {', '.join(models)}")
    rows = [{k: _num(v.item() if hasattr(v, "item") else v) for k, v in row.items()}
            for row in comparison.frame.to_dict(orient="records")]
    if args.json:
        plans = {}
        for m, r in results.items():
            sol = r.solution
            plans[m] = {"status": r.status, "objective_s": _num(r.objective_s),
                        "truck_route": list(sol.truck_route) if sol else [],
                        "sorties": [sortie_record(s) for s in sol.sorties] if sol else [],
                        "trips": [{"drone": t.drone, "customers": list(t.customers), "start_s": t.start_s}
                                  for t in sol.trips] if sol else []}
        doc = {"problem": name, "models": models, "time_limit_s": args.time_limit, "plans": plans,
               "evaluations": rows}
        if args.html:
            doc["html"] = args.html
        return doc
    frame = comparison.frame
    lines = [f"{name}: each plan (row) under each energy model (column); makespan [s], * = infeasible"]
    width = max(len(m) for m in models) + 2
    lines.append(" " * width + "".join(f"{m:>{max(width, 14)}}" for m in models))
    for plan in models:
        cells = []
        for ev in models:
            row = frame[(frame.plan_model == plan) & (frame.eval_model == ev)].iloc[0]
            span = "no plan" if not math.isfinite(row.makespan_s) else f"{row.makespan_s:.1f}"
            cells.append(f"{span + ('' if row.feasible else '*'):>{max(width, 14)}}")
        lines.append(f"{plan:<{width}}" + "".join(cells))
    own = {m: frame[(frame.plan_model == m) & (frame.eval_model == m)].iloc[0].drone_wh_per_delivery for m in models}
    lines.append("drone energy per drone delivery under its own model [Wh]: " + ", ".join(
        f"{m} {own[m]:.2f}" if math.isfinite(own[m]) else f"{m} none (limit model)" for m in models))
    if args.html:
        lines.append(f"written: {args.html}")
    return {"_text": "\n".join(lines)}
