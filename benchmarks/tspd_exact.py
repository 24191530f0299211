"""The exact solver on Agatz, Bouman & Schmidt's TSP-D instances against their published optima.

Cases
-----
Every instance of the ``agatz_tspd`` data folder (``uniform``, ``singlecenter``,
``doublecenter``; drone factor α = 1/2 and the ``alpha_1`` / ``alpha_3``
variants) with n = 5..9 nodes, and the uniform α = 1/2 instances with
n = 10..20, read by :mod:`instances.agatz` (TSP-D rules, one drone, no
range limit).  Each runs :func:`routing.fstsp.exact.solve_exact` once; the
plan is re-evaluated by :func:`routing.evaluate.evaluate`.  The reference is
the ``Total cost`` of the instance's ``solutions/*-DP.txt`` file (Bouman et
al.'s dynamic programme, optimal; kind ``DP``); for n = 18..20, which have
none, the least of their ``*-lim_L-DP.txt`` / ``*-lim_L-ASTAR.txt`` files,
optimal only among plans with at most L truck nodes inside an operation
(kind ``lim_2-DP`` etc.: a plan may beat it); an instance without any has
no reference.

Columns of ``tspd_exact.csv``: instance, nodes, status, objective and bound
[s], run time [s], the published reference [s] and its kind, the relative
difference (ours − published) / published, whether the published plan has a round
trip (the drone landing where it took off while the truck waits; the
dynamic programme has them) and whether its truck reaches a node twice (a
walk, which a truckdrone route cannot be: ``docs/rules.md`` §"The TSP with drone (Agatz et al.)").

The data folder (``--data DIR`` or ``TRUCKDRONE_DATA``, :mod:`benchmarks.data`)
holds ``agatz_tspd/``.  Writes ``tspd_exact.csv`` (through the sweep runner:
resumable, every plan re-checked by the evaluator) and ``tspd_exact.md``
into ``--out``; ``--quick`` runs the instances of up to
:data:`QUICK_MAX_NODES` nodes.

    truckdrone benchmark tspd-exact --data DIR --time-limit 60 --out benchmarks/out/tspd-exact
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import require
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.instances import agatz
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.routing.walks import revisited
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.exact import solve_exact

MATCH_REL = 1e-6
"""Relative difference within which our objective equals the published optimum."""

SETS = ("uniform", "singlecenter", "doublecenter")
_NAME = re.compile(r"^(?P<set>[a-z]+)-(alpha_(?P<alpha>\d)-)?(?P<id>\d+)-n(?P<n>\d+)$")


def cases(root: Path) -> list[Path]:
    """Instance files of the study, in a stable order (set, nodes, name)."""
    out = []
    for family in SETS:
        for path in sorted((root / family).glob("*.txt")):
            m = _NAME.match(path.stem)
            if not m:
                continue
            n, alpha = int(m.group("n")), m.group("alpha")
            if 5 <= n <= 9 or (family == "uniform" and alpha is None and 10 <= n <= 20):
                out.append(path)
    return sorted(out, key=lambda p: (int(_NAME.match(p.stem).group("n")), p.stem))


def reference(path: Path) -> tuple[float | None, str, bool, bool]:
    """The published reference [s] of an instance, its kind (``DP``, ``lim_2-DP`` …, empty without
    one), whether its plan has round trips, whether it revisits a node."""
    folder = path.parent / "solutions"
    files = [folder / f"{path.stem}-DP.txt"]
    if not files[0].is_file():
        files = sorted(folder.glob(f"{path.stem}-lim_*-*.txt"))
    records = [(agatz.read_solution(f, agatz.read_instance(path).n_nodes), f) for f in files if f.is_file()]
    if not records:
        return None, "", False, False
    record, file = min(records, key=lambda r: r[0].total_cost_s)
    kind = file.stem[len(path.stem) + 1:]
    return record.total_cost_s, kind, any(i == k for i, _, k in record.sorties), bool(record.revisited)


def run_case(path: Path, time_limit_s: float) -> dict:
    """Solve one instance and compare with its published optimum."""
    problem = agatz.read_problem(path)
    result = solve_exact(problem, time_limit_s=time_limit_s)
    ev = evaluate(problem, result.solution) if result.solution is not None else None
    published, kind, round_trips, revisits = reference(path)
    objective = ev.makespan_s if ev is not None else float("inf")
    rel = (objective - published) / published if published else None
    return {"instance": path.stem, "nodes": problem.n_customers + 1, "status": result.status,
            "objective_s": objective, "bound_s": result.bound_s, "runtime_s": result.runtime_s,
            "feasible": bool(ev is not None and ev.feasible), "published_s": published, "published_kind": kind, "rel_diff": rel,
            "published_round_trips": round_trips, "published_revisits": revisits,
            "revisits": bool(result.solution is not None and revisited(result.solution))}


def summary(rows: list[dict]) -> str:
    """A Markdown summary per node count: proven runs, matches of the published optimum, times.

    "better" can only happen against a restricted reference (``lim_L``); "walks": plans in which the
    truck reaches a node twice, published and ours.
    """
    lines = ["| nodes | runs | proven | = published | worse | better | walks, published | walks, ours | median s "
             "| max s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for n in sorted({r["nodes"] for r in rows}):
        group = [r for r in rows if r["nodes"] == n]
        ref = [r for r in group if r["rel_diff"] is not None]
        worse = [r for r in ref if r["rel_diff"] > MATCH_REL]
        times = sorted(r["runtime_s"] for r in group)
        lines.append(f"| {n} | {len(group)} | {sum(r['status'] == 'optimal' for r in group)} | "
                     f"{sum(abs(r['rel_diff']) <= MATCH_REL for r in ref)} | {len(worse)} | "
                     f"{sum(r['rel_diff'] < -MATCH_REL for r in ref)} | "
                     f"{sum(str(r['published_revisits']) == 'True' for r in ref)} | "
                     f"{sum(str(r['revisits']) == 'True' for r in group)} | "
                     f"{times[len(times) // 2]:.2f} | {times[-1]:.2f} |")
    return "\n".join(lines) + "\n"


QUICK_MAX_NODES = 7
"""``--quick``: the instances of up to this many nodes (every set and α: 270 of them, seconds in all)."""


def case_table(root: Path, max_nodes: int, time_limit_s: float) -> pd.DataFrame:
    """One case per instance of :func:`cases` with at most ``max_nodes`` nodes."""
    rows = [{"case_id": path.stem, "path": str(path), "time_limit_s": float(time_limit_s)}
            for path in cases(root) if int(_NAME.match(path.stem).group("n")) <= max_nodes]
    return pd.DataFrame(rows, columns=["case_id", "path", "time_limit_s"])


def task(params: dict) -> list[dict]:
    """Solve one case (:func:`run_case`)."""
    return [run_case(Path(params["path"]), float(params["time_limit_s"]))]


def validate(params: dict, rows: list[dict]) -> None:
    """The plan passed the independent evaluator."""
    if not all(str(r["feasible"]) == "True" for r in rows):
        raise AssertionError(f"{params['case_id']}: the evaluator rejected the plan")


def run(out_dir="benchmarks/out/tspd-exact", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None, time_limit_s: float = 60.0, max_nodes: int | None = None) -> dict:
    """Run the study; returns the summary.

    Parameters
    ----------
    data : path, optional
        The folder holding ``agatz_tspd/`` (default ``$TRUCKDRONE_DATA``).
    time_limit_s : float
        Per instance [s].
    max_nodes : int, optional
        Largest instance [nodes] (default 17; quick :data:`QUICK_MAX_NODES`).
    """
    root = require("agatz_tspd", data, quick)
    limit = max_nodes if max_nodes is not None else (QUICK_MAX_NODES if quick else 17)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = run_sweep(case_table(root, limit, time_limit_s), task, out / "tspd_exact.csv", validate=validate,
                        workers=workers, executor=executor, scheduler=scheduler, desc="tspd-exact")
    rows = [{**r, "rel_diff": None if pd.isna(r["rel_diff"]) else float(r["rel_diff"])}
            for r in results.to_dict("records")]
    write_text_atomic(out / "tspd_exact.md", summary(rows))
    return {"csv": str(out / "tspd_exact.csv"), "report": str(out / "tspd_exact.md"), "cases": len(rows),
            "proven": sum(r["status"] == "optimal" for r in rows),
            "equal_to_published": sum(r["rel_diff"] is not None and abs(r["rel_diff"]) <= MATCH_REL for r in rows)}


def _extend(parser) -> None:
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds per instance (default 60)")
    parser.add_argument("--max-nodes", type=int, default=None,
                        help=f"largest instance in nodes (default 17; quick {QUICK_MAX_NODES})")


def _extra(args) -> dict:
    return {"data": args.data, "time_limit_s": args.time_limit, "max_nodes": args.max_nodes}


def main(argv=None) -> int:
    return benchmark_main(run, "The exact solver on Agatz et al.'s TSP-D instances against their published optima",
                          "benchmarks/out/tspd-exact", argv, _extend, _extra)


if __name__ == "__main__":
    sys.exit(main())
