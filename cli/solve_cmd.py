"""``truckdrone solve``: plan any fleet (a truck with carried drones, based drones, or both)."""

from __future__ import annotations

import contextlib
import math
import os
import time

from truckdrone.cli.loading import FORMATS, add_speeds_arg, load_problem
from truckdrone.cli.output import add_map_tiles, add_no_clobber, check_outputs, check_png, write_figures
from truckdrone.energy.errors import InputError
from truckdrone.instances import write_solution
from truckdrone.instances.json_solution import sortie_record
from truckdrone.routing.report import summary
from truckdrone.routing.problem import OBJECTIVES
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import Interrupt, MaxIterations, MaxRuntime, MultipleCriteria
from truckdrone.cli.progress import HEARTBEAT_S, Heartbeat, Watch
from truckdrone.cli.signals import catch_stop_signals, exit_status

DEFAULT_TIME_LIMIT_S = 10.0
"""Wall time limit of a solve without --time-limit and --iterations [s]."""


def add_parser(sub) -> None:
    q = sub.add_parser("solve", help="solve a problem")
    q.add_argument("problem", help="problem folder or file")
    q.add_argument("--format", default="auto", choices=FORMATS,
                   help="problem file format; auto detects it from the file or folder")
    q.add_argument("--problem", dest="problem_kind", default=None, choices=["fstsp", "mfstsp", "multitrip"],
                   help="problem class (default: fstsp for 1 drone, mfstsp for more)")
    q.add_argument("--vehicles", default=None, help="mFSTSP vehicle file: 101-104 or a path (default 101)")
    q.add_argument("--drones", type=int, default=None, help="number of drones")
    q.add_argument("--energy", default=None, help="energy model name (truckdrone energy models)")
    q.add_argument("--endurance-min", type=float, default=None, help="Murray & Chu instances: endurance [min] (20 or 40)")
    q.add_argument("--rules", default=None, choices=["mc", "fm", "po"], help="Murray & Chu rule reading (default mc)")
    add_speeds_arg(q)
    q.add_argument("--method", default="heuristic", choices=["heuristic", "exact"],
                   help="heuristic search, or exact (proves optimality where the time allows)")
    q.add_argument("--time-limit", type=float, default=None, metavar="S",
                   help=f"wall time limit [s] (default {DEFAULT_TIME_LIMIT_S:g}, or none with --iterations)")
    q.add_argument("--iterations", type=int, default=None, metavar="N",
                   help="stop the heuristic after N search iterations: with --seed the plan is repeatable "
                        "(with --time-limit too, whichever comes first)")
    q.add_argument("--seed", type=int, default=0, help="seed of the search's random choices")
    q.add_argument("--max-memory", type=float, default=None, metavar="GIB",
                   help="memory budget of the sortie table [GiB] (default $TRUCKDRONE_MAX_MEMORY_GIB, else 8): "
                        "a larger problem is refused before it allocates")
    q.add_argument("--objective", default=None, metavar="NAME[,NAME]",
                   help="lexicographic objective of a drone-only problem: " + ", ".join(OBJECTIVES)
                        + " (default makespan; problems with a truck: makespan only)")
    q.add_argument("--out", default=None, help="write the solution as truckdrone JSON")
    q.add_argument("--write-mfstsp-solution", default=None, help="write Murray & Raj's tbl_solutions layout")
    q.add_argument("--plot", default=None, help="PNG map of the plan")
    q.add_argument("--html", default=None, metavar="FILE",
                   help="self-contained HTML report: map, timeline, energy by flight phase, summary")
    add_map_tiles(q)
    add_no_clobber(q)
    q.add_argument("--bound", type=float, default=None, metavar="S",
                   help="also compute a lower bound on the makespan (routing.fstsp.bound), CP-SAT limited to S s "
                        "of the time limit")
    q.add_argument("--quiet", action="store_true",
                   help=f"no progress on stderr (else a line per new best plan and one every {HEARTBEAT_S:g} s)")
    q.add_argument("--json", action="store_true", help="print one JSON document instead of text")
    q.set_defaults(func=cmd_solve)


def with_objective(problem, text: str):
    """``problem`` with the lexicographic objective of ``--objective`` (comma-separated names)."""
    from dataclasses import replace

    from truckdrone.energy.errors import SpecError

    names = tuple(n.strip() for n in text.split(","))
    try:
        return replace(problem, objective=names)
    except SpecError as exc:
        raise InputError(f"--objective {text}: {exc}") from None


def _with_bound(problem, result, time_limit_s: float):
    """``result`` with the larger of its bound and :func:`routing.fstsp.bound.truck_work_bound`'s.

    A plan within 1e-6 (relative) of the bound is reported optimal.
    """
    from dataclasses import replace

    from truckdrone.routing.fstsp.bound import truck_work_bound

    b = truck_work_bound(problem, time_limit_s).bound_s
    bound = b if result.bound_s is None else max(b, result.bound_s)
    status = result.status
    if result.solution is not None and result.objective_s - bound <= 1e-6 * result.objective_s:
        status = "optimal"
    return replace(result, bound_s=min(bound, result.objective_s), status=status)


def _num(x):
    """JSON-safe number: None for NaN and infinities."""
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def _limits(args, problem, started: float):
    """The stopping criterion of ``--time-limit`` and ``--iterations`` (whichever comes first).

    The time limit counts from ``started`` (``time.perf_counter()`` when the command began: see
    :func:`cli.main.main`), so that loading the package and reading the problem are inside it.
    """
    if args.iterations is not None:
        if args.iterations < 1:
            raise InputError(f"--iterations must be at least 1, got {args.iterations}")
        if args.method != "heuristic" or problem.kind not in ("tsp", "fstsp", "mfstsp"):
            raise InputError("--iterations applies to the heuristic on a truck with carried drones; "
                             f"for --method {args.method} on {problem.kind} problems give --time-limit")
    time_limit_s = _time_limit_s(args)
    if time_limit_s is not None and args.bound is not None:     # the bound's CP-SAT run is inside the limit
        if args.bound >= time_limit_s:
            raise InputError(f"--bound {args.bound:g}: the bound's time is part of --time-limit {time_limit_s:g}; "
                             "give it less")
        time_limit_s -= args.bound
    spent = time.perf_counter() - started
    limits = [MaxRuntime(max(time_limit_s - spent, 0.01))] if time_limit_s is not None else []
    if args.iterations is not None:
        limits.append(MaxIterations(args.iterations))
    return MultipleCriteria(limits)


def _time_limit_s(args) -> float | None:
    """``--time-limit``; without it the default, or none when ``--iterations`` bounds the run."""
    if args.time_limit is not None:
        return args.time_limit
    return None if args.iterations is not None else DEFAULT_TIME_LIMIT_S


@contextlib.contextmanager
def _memory_budget(gib: float | None):
    """``TRUCKDRONE_MAX_MEMORY_GIB`` set to ``gib`` while the command runs (None: as it is)."""
    if gib is None:
        yield
        return
    if not gib > 0:
        raise InputError(f"--max-memory must be a positive number of GiB, got {gib}")
    old = os.environ.get("TRUCKDRONE_MAX_MEMORY_GIB")
    os.environ["TRUCKDRONE_MAX_MEMORY_GIB"] = repr(float(gib))
    try:
        yield
    finally:
        if old is None:
            del os.environ["TRUCKDRONE_MAX_MEMORY_GIB"]
        else:
            os.environ["TRUCKDRONE_MAX_MEMORY_GIB"] = old


def cmd_solve(args):
    with _memory_budget(args.max_memory):
        return _cmd_solve(args)


def _cmd_solve(args):
    started = args.began
    if args.time_limit is not None and not args.time_limit > 0:
        raise InputError(f"--time-limit must be positive, got {args.time_limit}")
    if args.bound is not None and not args.bound > 0:
        raise InputError(f"--bound must be a positive time limit [s], got {args.bound}")
    check_outputs({"--out": args.out, "--write-mfstsp-solution": args.write_mfstsp_solution, "--plot": args.plot,
                   "--html": args.html})
    check_png(args.plot)
    problem = load_problem(args.problem, args.format, args.vehicles, args.drones, args.energy,
                           args.endurance_min, args.rules, drones_only=args.problem_kind == "multitrip",
                           speeds=args.speeds)
    if args.objective is not None:
        problem = with_objective(problem, args.objective)
    if args.problem_kind == "fstsp" and len(problem.uavs) != 1:
        raise InputError(f"--problem fstsp has one drone; the problem has {len(problem.uavs)} (use --problem mfstsp)")
    if args.bound is not None and problem.kind not in ("tsp", "fstsp", "mfstsp"):
        raise InputError("--bound applies to a truck with carried drones (FSTSP / mFSTSP), not to "
                         f"{problem.kind} problems")
    interrupt = Interrupt()
    with catch_stop_signals(interrupt, notice=not args.quiet):
        doc = _solve_and_write(args, problem, interrupt, started)
        if interrupt.is_set:  # SIGINT / SIGTERM: the best plan so far was reported and written
            args.exit_status = exit_status(interrupt.signal)
    return doc


def _solve_and_write(args, problem, interrupt: Interrupt, started: float):
    """Solve until the limits or ``interrupt``, write the requested files, return the report.

    After an interrupt the status is ``interrupted`` and no lower bound is computed.
    """
    limits = _limits(args, problem, started)
    watch = Watch()
    stop = limits | interrupt | watch
    if args.quiet:
        result = solve(problem, stop=stop, method=args.method, seed=args.seed)
    else:
        waiting = "building the first plan" if args.method == "heuristic" and problem.has_truck else "searching"
        with Heartbeat(watch, waiting=waiting) as heartbeat:
            result = solve(problem, stop=stop, method=args.method, seed=args.seed, progress=heartbeat.improved)
    interrupted = interrupt.is_set
    if args.bound is not None and not interrupted:
        result = _with_bound(problem, result, args.bound)
    if interrupted:
        from dataclasses import replace

        result = replace(result, status="interrupted")
    if result.solution is None:
        return {"problem": problem.name, "problem_class": problem.kind, "objective_s": None, "objective_value": None,
                "feasible": False,
                "status": result.status, "bound_s": _num(result.bound_s), "runtime_s": result.runtime_s,
                "truck_route": [], "sorties": [], "trips": [], "n_drone_customers": 0, "n_truck_customers": 0}
    solution, ev = result.solution, result.evaluation
    served = set(solution.truck_route) | set(solution.drone_customers) | set(solution.trip_customers)
    doc = {
        "problem": problem.name,
        "problem_class": problem.kind,
        "objective": list(problem.objective),
        "objective_s": _num(result.objective_s),
        "objective_value": _num(ev.objectives[problem.objective[0]]),
        "status": result.status,
        "bound_s": _num(result.bound_s),
        "runtime_s": result.runtime_s,
        **{k: v for k, v in summary(problem, solution, ev).items() if k != "makespan_s"},
        "objectives": {k: _num(v) for k, v in ev.objectives.items()},
        "truck_route": list(solution.truck_route),
        "sorties": [sortie_record(s) for s in solution.sorties],
        "trips": [{"drone": t.drone, "customers": list(t.customers), "start_s": t.start_s, "end_s": t.end_s,
                   "energy_j": _num(t.energy_j), "payload_kg": t.payload_kg, "flight_s": t.flight_s}
                  for t in ev.trips],
        "unserved": [c for c in problem.customers if c not in served],
        "operation_order": {str(k): list(v) for k, v in ev.operation_order.items()},
        "energy_model": problem.uavs[0].type.model.name if problem.uavs else None,
        "iterations": result.statistics.iterations,
    }
    from truckdrone.routing.report import sustainability_table

    table = sustainability_table(problem, solution, ev)
    doc["sustainability"] = None if table is None else {
        row: {col: table.loc[row, col] for col in ("energy_wh", "co2e_kg", "energy_wh_per_delivery",
                                                   "co2e_kg_per_delivery")}
        for row in table.index}
    if args.out:
        write_solution(args.out, problem, solution, ev, format="json")
        doc["out"] = args.out
    if args.write_mfstsp_solution:
        if not problem.has_truck or problem.based:
            raise InputError("--write-mfstsp-solution writes a truck with carried drones; this plan has based drones")
        from truckdrone.instances.mfstsp_solution import write_solution as write_mfstsp

        name = problem.uavs[0].type.name
        vehicle = int(name) if name.isdigit() else 101
        write_mfstsp(args.write_mfstsp_solution, problem, solution, ev, vehicle_file=vehicle,
                       problem_type="mFSTSP IP" if args.method == "exact" else "mFSTSP Heuristic",
                       cutoff_s=_time_limit_s(args) or 0.0)
        doc["mfstsp_solution"] = args.write_mfstsp_solution
    write_figures(args, problem, result, doc, title=f"{problem.name}: {result.objective_s:.1f} s")
    if args.json:
        return doc
    from truckdrone.routing.report import schedule_text

    first = problem.objective[0]
    value = "" if first == "makespan" else f", {first} {ev.objectives[first]:.3f}"
    lines = [f"{problem.name}: {result.status}{value}, makespan {result.objective_s:.3f} s"
             + (f" (bound {result.bound_s:.3f} s)" if result.bound_s is not None else "")
             + f", {doc['n_drone_customers']} drone / {doc['n_truck_customers']} truck customers, "
             f"{result.runtime_s:.1f} s", schedule_text(problem, ev)]
    if table is not None:
        lines.append("energy and emissions (truck: diesel van, Figliozzi 2018 Table 3):")
        lines.append(table[["deliveries", "energy_wh", "co2e_kg", "energy_wh_per_delivery",
                            "co2e_kg_per_delivery"]].to_string(float_format=lambda v: f"{v:.3f}"))
    for key in ("out", "mfstsp_solution", "plot", "html"):
        if key in doc:
            lines.append(f"written: {doc[key]}")
    return {"_text": "\n".join(lines)}
