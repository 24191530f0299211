"""Our TSP-D search on Agatz, Bouman & Schmidt's (2018) instances against the published heuristics.

For every (set, α, n) of the ``agatz_tspd/`` folder of the data folder
(``--data DIR`` or ``TRUCKDRONE_DATA``, :mod:`benchmarks.data`) with n in
``--sizes`` (nodes, depot included, as in the file names), and for the
limited-range files ``restricted/maxradius/`` (uniform, α = 2, n = 50, 75,
100), one run per instance of :func:`routing.solve.solve` (the giant-tour
search, :mod:`routing.fstsp.tspd_search`) with ``--time-limit`` and
``--seed``, through the sweep runner (:mod:`benchmarks.sweep`: ``--workers``,
Dask, resumable).  Each run happens in a fresh process, which reports its
peak resident memory.  Every plan is checked by :func:`routing.evaluate.evaluate`.

Writes into ``--out``:

* ``tspd_agatz.csv``: one row per run (file, set, α, n, range factor, seed,
  time limit, makespan, feasible, run time, peak memory, iterations, plans
  priced), appended as each run ends; a second run into the same folder
  skips the (file, seed, time limit) already there;
* ``tspd_agatz.md``: per cell our mean beside DPS/25, HGA-TAC+ best-of-runs /
  mean and ICP from ``published_means.csv`` (Lee, Kim, Park & Kwon 2025,
  Tables 10–12), the gap to ICP and the worst run time; for the range-limited
  files our mean beside ICP's Table 14 means quoted in the set's origin note
  (n = 50);
* ``tspd_agatz_gap.png``: our gap to ICP against n, one line per (set, α).

Where a size has more than ten files (n = 250, 375, 500) the paper does not
say which ten it used; ``--first 10`` runs the ten lowest-numbered ones, and
``--skip 10 --first 10`` the next ten (run into the same folder, the CSV then
holds all twenty; the table covers the files of the latest call).  Progress goes to stderr.  Timed runs side by side
(``--workers 2``) share the machine's cores; the published numbers here ran
one at a time.

    python -m truckdrone.benchmarks.tspd_agatz --quick            # the packaged sample when no --data is given
    python -m truckdrone.benchmarks.tspd_agatz --data DIR --sizes 50,75,100 --time-limit 20
"""

from __future__ import annotations

import csv
import math
import multiprocessing
import re
import resource
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import require
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic

SIZES = (50, 75, 100, 175, 250, 375, 500)
"""Instance sizes n (nodes, depot included) of the published tables."""

SETS = ("uniform", "singlecenter", "doublecenter")

ICP_RANGE_MEANS_N50 = {5: 595.57, 10: 587.09, 15: 561.11, 20: 515.45, 30: 450.30, 40: 418.49, 50: 410.75}
"""ICP's mean per range factor on the uniform n = 50 files (Lee et al. 2025, Table 14, as quoted in the set's origin note)."""

_NAME = re.compile(r"^(?P<set>uniform|singlecenter|doublecenter)(-alpha_(?P<alpha>\d))?-(?P<num>\d+)-n(?P<n>\d+)"
                   r"(-maxradius-(?P<radius>\d+))?\.txt$")


@dataclass(frozen=True)
class Case:
    """One instance file and its cell."""

    path: str
    set: str
    alpha: int
    n: int
    number: int
    radius: int | None


@dataclass(frozen=True)
class Run:
    """One run's outcome."""

    instance: str
    set: str
    alpha: int
    n: int
    radius: int | None
    seed: int
    time_limit_s: float
    makespan: float
    feasible: bool
    runtime_s: float
    peak_rss_mib: float
    iterations: int
    priced: int
    drone_customers: int


def parse_name(path: Path) -> Case | None:
    """The cell of an Agatz instance file from its name; None for other files."""
    m = _NAME.match(path.name)
    if not m:
        return None
    return Case(str(path), m["set"], int(m["alpha"] or 2), int(m["n"]), int(m["num"]),
                int(m["radius"]) if m["radius"] else None)


def cases(folder: Path, sets, alphas, sizes, first: int | None, radius_sizes, radius_factors=None,
          skip: int = 0) -> list[Case]:
    """Instance files of the chosen cells, lowest-numbered first, at most ``first`` per cell after the
    ``skip`` lowest-numbered; range-limited files of ``radius_sizes`` with a factor in ``radius_factors``
    (None: every factor)."""
    found: dict[tuple, list[Case]] = {}
    for s in sets:
        for path in sorted((folder / s).glob("*.txt")):
            c = parse_name(path)
            if c and c.alpha in alphas and c.n in sizes:
                found.setdefault((c.set, c.alpha, c.n, None), []).append(c)
    for path in sorted((folder / "restricted" / "maxradius").glob("*.txt")):
        c = parse_name(path)
        if c and c.n in radius_sizes and c.alpha == 2 and (radius_factors is None or c.radius in radius_factors):
            found.setdefault((c.set, c.alpha, c.n, c.radius), []).append(c)
    out = []
    for key in sorted(found, key=lambda k: (k[3] is not None, SETS.index(k[0]), k[1], k[2], k[3] or 0)):
        lst = sorted(found[key], key=lambda c: c.number)
        lst = lst[skip:]
        out.extend(lst[:first] if first else lst)
    return out


RESULTS = ("instance", "makespan", "feasible", "runtime_s", "peak_rss_mib", "iterations", "priced",
           "drone_customers")
"""The columns a run adds to its case's parameters in ``tspd_agatz.csv``."""


def case_table(todo: list[Case], time_limit_s: float, seed: int) -> pd.DataFrame:
    """One sweep case per file; the id names the file, the seed and the time limit, so that a second run
    into the same folder skips what is done and runs anything new."""
    rows = [{"case_id": f"{Path(c.path).stem}/seed={seed}/limit={time_limit_s:g}s", "path": c.path, "set": c.set,
             "alpha": c.alpha, "n": c.n, "radius": c.radius, "seed": int(seed), "time_limit_s": float(time_limit_s)}
            for c in todo]
    return pd.DataFrame(rows, columns=["case_id", "path", "set", "alpha", "n", "radius", "seed", "time_limit_s"])


def task(params: dict) -> list[dict]:
    """Solve one case in a fresh process (its peak resident memory is the run's); in a Dask worker, which may
    not start processes, in the worker itself (the peak is then the worker's so far, an upper bound)."""
    if multiprocessing.current_process().daemon:
        return [_solve_one(params)]
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                             max_tasks_per_child=1) as pool:
        return [pool.submit(_solve_one, params).result()]


def _solve_one(params: dict) -> dict:
    """Solve one file in this process; the :data:`RESULTS` of the run."""
    from truckdrone.instances.agatz import read_problem
    from truckdrone.routing.evaluate import evaluate
    from truckdrone.routing.solve import solve
    from truckdrone.routing.stop import MaxRuntime

    problem = read_problem(params["path"])
    t0 = time.perf_counter()
    res = solve(problem, MaxRuntime(float(params["time_limit_s"])), seed=int(params["seed"]))
    runtime = time.perf_counter() - t0
    ev = evaluate(problem, res.solution) if res.solution is not None else None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {"instance": Path(params["path"]).stem, "makespan": ev.makespan_s if ev else math.inf,
            "feasible": bool(ev and ev.feasible), "runtime_s": runtime, "peak_rss_mib": peak,
            "iterations": res.statistics.iterations, "priced": res.statistics.evaluations,
            "drone_customers": len(res.solution.sorties) if res.solution else 0}


def validate(params: dict, rows: list[dict]) -> None:
    """The plan passed the independent evaluator."""
    if not all(str(r["feasible"]) == "True" for r in rows):
        raise AssertionError(f"{params['case_id']}: the evaluator rejected the plan")


def read_published(folder: Path) -> dict[tuple[str, int, int], dict]:
    """``published_means.csv``: (set, α, n) → its row (numbers as floats)."""
    path = folder / "published_means.csv"
    if not path.exists():
        raise InputError(f"{path}: missing (the published means of DPS/25, HGA-TAC+ and ICP)")
    out = {}
    with open(path, newline="") as fh:
        rows = [line for line in fh if not line.startswith("#")]
    for row in csv.DictReader(rows):
        out[(row["set"], int(row["alpha"]), int(row["n"]))] = {k: float(v) for k, v in row.items()
                                                                 if k not in ("set", "alpha", "n")}
    return out


def run(out_dir="benchmarks/out/tspd-agatz", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None, sizes=SIZES, sets=SETS, alphas=(1, 2, 3), time_limit_s: float = 30.0,
        seed: int = 0, first: int | None = None, radius_sizes=(50, 75, 100), radius_factors=None,
        skip: int = 0) -> dict:
    """Run every chosen file once through the sweep runner (resumable), write the CSV, table and plot.

    Parameters
    ----------
    data : path, optional
        The folder holding ``agatz_tspd/`` (default ``$TRUCKDRONE_DATA``).
    sizes, sets, alphas : sequences
        The cells: n (nodes, depot included), sets of :data:`SETS`, drone speed factors.
    time_limit_s : float
        Per run, construction included [s].
    first, skip : int
        At most ``first`` files per cell after the ``skip`` lowest-numbered.
    radius_sizes, radius_factors : sequences
        The limited-range files: their n and range factors (None: every factor).

    Returns
    -------
    dict
        Paths of the outputs, the number of runs and of feasible plans.
    """
    bad = [s for s in sets if s not in SETS]
    if bad:
        raise InputError(f"--sets: unknown set {bad[0]!r}; choose from {', '.join(SETS)}")
    folder = require("agatz_tspd", data, quick)
    published = read_published(folder)
    if quick:
        sizes, sets, alphas, first, radius_sizes, radius_factors = (50, 100), SETS, (1, 2, 3), 1, (50,), (10, 40)
    todo = cases(folder, sets, alphas, sizes, first, radius_sizes, radius_factors, skip)
    if not todo:
        raise InputError(f"{folder}: no instance file for sizes {list(sizes)} and sets {list(sets)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = run_sweep(case_table(todo, time_limit_s, seed), task, out / "tspd_agatz.csv", validate=validate,
                      workers=workers, executor=executor, scheduler=scheduler, desc="tspd-agatz")
    runs = [Run(**{**{k: row[k] for k in Run.__dataclass_fields__},
                   "radius": None if pd.isna(row["radius"]) else int(row["radius"])})
            for row in table.to_dict("records")]
    write(runs, published, out)
    return {"csv": str(out / "tspd_agatz.csv"), "report": str(out / "tspd_agatz.md"),
            "plot": str(out / "tspd_agatz_gap.png"), "runs": len(runs), "feasible": sum(r.feasible for r in runs)}


def summary(runs: list[Run], published: dict) -> list[dict]:
    """One row per cell: our mean, worst time and peak memory beside the published means."""
    cells: dict[tuple, list[Run]] = {}
    for r in runs:
        cells.setdefault((r.set, r.alpha, r.n, r.radius), []).append(r)
    rows = []
    for (s, a, n, radius), lst in cells.items():
        ours = statistics.fmean(r.makespan for r in lst)
        pub = published.get((s, a, n), {}) if radius is None else {}
        icp = pub.get("icp_obj") if radius is None else (ICP_RANGE_MEANS_N50.get(radius) if n == 50 else None)
        rows.append({"set": s, "alpha": a, "n": n, "radius": radius, "runs": len(lst),
                     "feasible": sum(r.feasible for r in lst), "ours": ours,
                     "dps25": pub.get("dps25_obj"), "hga_best": pub.get("hga_tac_best"),
                     "hga_mean": pub.get("hga_tac_mean"), "icp": icp,
                     "gap_icp_pct": 100.0 * (ours - icp) / icp if icp else None,
                     "gap_hga_best_pct": 100.0 * (ours - pub["hga_tac_best"]) / pub["hga_tac_best"]
                     if pub.get("hga_tac_best") else None,
                     "max_time_s": max(r.runtime_s for r in lst), "time_limit_s": lst[0].time_limit_s,
                     "peak_mib": max(r.peak_rss_mib for r in lst)})
    return rows


def _fmt(x, digits=2) -> str:
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def write(runs: list[Run], published: dict, out: Path) -> None:
    """``tspd_agatz.md`` and ``tspd_agatz_gap.png`` in ``out`` (the sweep writes ``tspd_agatz.csv``)."""
    rows = summary(runs, published)
    lines = ["# TSP-D on Agatz et al.'s instances", "",
             "Means of the makespan over the files run per cell (n counts the depot); published means from "
             "Lee, Kim, Park & Kwon (2025), Tables 10–12 (all files of a cell; at n = 250–500 which ten is not "
             "stated); gaps (ours − theirs) / theirs in %, negative = better.", "",
             "| set | α | n | runs | feasible | ours | DPS/25 | HGA-TAC+ best | HGA-TAC+ mean | ICP | gap ICP % | "
             "gap HGA best % | limit s | max time s | peak MiB |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in (r for r in rows if r["radius"] is None):
        lines.append("| " + " | ".join(_fmt(r[k]) for k in ("set", "alpha", "n", "runs", "feasible", "ours", "dps25",
                     "hga_best", "hga_mean", "icp", "gap_icp_pct", "gap_hga_best_pct", "time_limit_s", "max_time_s",
                     "peak_mib")) + " |")
    limited = [r for r in rows if r["radius"] is not None]
    if limited:
        lines += ["", "Limited flying range (restricted/maxradius, uniform, α = 2; ICP: Table 14, n = 50 only as quoted):",
                  "", "| n | range factor | runs | feasible | ours | ICP | gap ICP % | max time s |", "|---|---|---|---|---|---|---|---|"]
        for r in sorted(limited, key=lambda r: (r["n"], r["radius"])):
            lines.append("| " + " | ".join(_fmt(r[k]) for k in ("n", "radius", "runs", "feasible", "ours", "icp",
                                                                 "gap_icp_pct", "max_time_s")) + " |")
    write_text_atomic(out / "tspd_agatz.md", "\n".join(lines) + "\n")
    _plot(rows, out / "tspd_agatz_gap.png")


def _plot(rows: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    lines: dict[tuple, list] = {}
    for r in rows:
        if r["radius"] is None and r["gap_icp_pct"] is not None:
            lines.setdefault((r["set"], r["alpha"]), []).append((r["n"], r["gap_icp_pct"]))
    for (s, a), pts in sorted(lines.items()):
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=f"{s} α={a}")
    ax.axhline(0.0, color="grey", lw=0.8)
    ax.set_xlabel("n (nodes, depot included)")
    ax.set_ylabel("our mean − ICP mean [% of ICP]")
    ax.set_title("TSP-D: gap of the giant-tour search to ICP (Lee et al. 2025)")
    if lines:
        ax.legend(fontsize=7)
    fig.tight_layout()
    with open_output(path, binary=True) as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)


def _ints(text: str) -> list[int]:
    return [int(x) for x in text.split(",") if x.strip()]


def _extend(parser) -> None:
    parser.add_argument("--sizes", type=_ints, default=list(SIZES), help="n values (nodes, depot included)")
    parser.add_argument("--sets", default=",".join(SETS), help="comma-separated: uniform, singlecenter, doublecenter")
    parser.add_argument("--alphas", type=_ints, default=[1, 2, 3], help="drone speed factors")
    parser.add_argument("--radius-sizes", type=_ints, default=[50, 75, 100],
                        help="n values of the limited-range files to run (empty: none)")
    parser.add_argument("--radius-factors", type=_ints, default=None,
                        help="range factors (the P of maxradius-P) of the limited-range files to run (default: all)")
    parser.add_argument("--first", type=int, default=None, help="at most this many files per cell, lowest-numbered first")
    parser.add_argument("--skip", type=int, default=0, help="leave out this many lowest-numbered files of each cell")
    parser.add_argument("--time-limit", type=float, default=30.0, help="time limit per run [s], construction included")
    parser.add_argument("--seed", type=int, default=0)


def _extra(args) -> dict:
    return {"data": args.data, "sizes": tuple(args.sizes),
            "sets": tuple(s.strip() for s in args.sets.split(",") if s.strip()), "alphas": tuple(args.alphas),
            "time_limit_s": args.time_limit, "seed": args.seed, "first": args.first,
            "radius_sizes": tuple(args.radius_sizes),
            "radius_factors": None if args.radius_factors is None else tuple(args.radius_factors), "skip": args.skip}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.split("\n\n")[0], "benchmarks/out/tspd-agatz", argv, _extend, _extra)


if __name__ == "__main__":
    sys.exit(main())
