"""``truckdrone evaluate`` and ``truckdrone show``: recompute and check solutions."""

from __future__ import annotations

from pathlib import Path

from truckdrone.cli.loading import FORMATS, add_speeds_arg, load_problem, load_solution, solution_problem_options
from truckdrone.cli.output import add_map_tiles, add_no_clobber, check_outputs, check_png, write_figures
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.report import schedule_text, summary


def _common(q) -> None:
    q.add_argument("problem", help="problem folder or file")
    q.add_argument("--format", default="auto", choices=FORMATS)
    q.add_argument("--vehicles", default=None, help="mFSTSP vehicle file: 101-104 or a path (default 101)")
    q.add_argument("--drones", type=int, default=None, help="number of drones (default: from the solution file, or 1)")
    q.add_argument("--energy", default=None, help="energy model (default: mfstsp-nonlinear for mFSTSP folders)")
    q.add_argument("--endurance-min", type=float, default=None, help="Murray & Chu instances: drone endurance [min]")
    q.add_argument("--rules", default=None, choices=["mc", "fm", "po"], help="Murray & Chu rule reading")
    add_speeds_arg(q)
    q.add_argument("--problem", dest="problem_kind", default=None, choices=["multitrip"],
                   help="multitrip: read a Murray & Raj folder as a drone-only problem (as solve --problem multitrip)")
    q.add_argument("--json", action="store_true")


def add_parser(sub) -> None:
    q = sub.add_parser("evaluate", help="recompute the schedule of solutions and check every rule")
    _common(q)
    q.add_argument("--solution", action="append", required=True, help="solution file (repeatable)")
    q.set_defaults(func=cmd_evaluate)

    q = sub.add_parser("show", help="print a readable schedule and draw a map")
    _common(q)
    q.add_argument("--solution", required=True, help="solution file (truckdrone JSON or a tbl_solutions CSV)")
    q.add_argument("--plot", default=None, help="PNG map of the truck route and sorties")
    q.add_argument("--html", default=None, metavar="FILE",
                   help="self-contained HTML report: map, timeline, energy by flight phase, summary")
    add_map_tiles(q)
    add_no_clobber(q)
    q.set_defaults(func=cmd_show)


def _problem_for(args, solution_path: Path):
    """The problem for one solution file; a tbl_solutions file names its vehicles, drones and speed policy."""
    vehicles, drones = args.vehicles, args.drones
    if not Path(args.problem).exists():
        from truckdrone.energy.errors import FormatError

        raise FormatError(args.problem, "no such problem file or folder")
    implied = solution_problem_options(solution_path)
    vehicles = vehicles or implied.get("vehicles")
    drones = drones or implied.get("n_uavs")
    speeds = args.speeds or implied.get("speeds")
    fmt = args.format
    if fmt == "auto" and implied.get("speeds"):   # a Raj & Murray VDS schedule: its folder has speed bounds
        fmt = "mfstsp-vds"
    return load_problem(args.problem, fmt, vehicles, drones, args.energy, args.endurance_min, args.rules,
                        drones_only=args.problem_kind == "multitrip", speeds=speeds)


def cmd_evaluate(args):
    out = []
    for name in args.solution:
        path = Path(name)
        problem = _problem_for(args, path)
        solution = load_solution(path, problem)
        ev = evaluate(problem, solution)
        out.append({"solution": name, **summary(problem, solution, ev)})
    if args.json:
        return out
    lines = []
    for row in out:
        state = "feasible" if row["feasible"] else "INFEASIBLE"
        lines.append(f"{row['solution']}: makespan {row['makespan_s']:.6f} s, {state}, "
                     f"{row['n_drone_customers']} drone / {row['n_truck_customers']} truck customers")
        lines.extend(f"  violation: {v}" for v in row["violations"])
    return {"_text": "\n".join(lines)}


def cmd_show(args):
    check_outputs({"--plot": args.plot, "--html": args.html})
    check_png(args.plot)
    path = Path(args.solution)
    problem = _problem_for(args, path)
    solution = load_solution(path, problem)
    ev = evaluate(problem, solution)
    doc = {"solution": args.solution, **summary(problem, solution, ev),
           "schedule": ev.schedule.to_dataframe().to_dict(orient="records") if ev.schedule else []}
    write_figures(args, problem, solution, doc)
    if args.json:
        return doc
    text = schedule_text(problem, ev)
    if args.plot:
        text += f"\nmap written to {doc['plot']}"
    if args.html:
        text += f"\nreport written to {doc['html']}"
    return {"_text": text}
