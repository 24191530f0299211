"""Multi-trip drone delivery under each energy model, and what an energy-relaxed router gets wrong.

Cases
-----
* generated instances (``routing.multitrip.generate``, preset ``zhang-small``)
  of 20, 50 and 100 customers, each solved under every energy model of
  :data:`MODELS` (exact for 20, heuristic otherwise);
* Cheng, Adulyasak & Rousseau (2020) Set A files under ``rh`` (their
  model, parameters of :mod:`instances.cheng`) and ``linear``;
* Murray & Raj (2020) folders as drone-only instances under their nonlinear
  and linear models.

The Cheng and Murray & Raj files come from ``cheng_drp_a/`` and ``mfstsp/``
of the data folder (``--data DIR`` or ``TRUCKDRONE_DATA``,
:mod:`benchmarks.data`); a missing set or file is left out with a note on
stderr, and ``--quick`` takes a missing set from the packaged sample.

For each case the CSV has fleet size, drones used, trips per drone, parcels
per trip, makespan, energy, status and bound; and the *energy-relaxed*
comparison: OR-Tools routing alone (:func:`routing.multitrip.relaxed.relaxed_routes`,
the same range limit, the same time budget), with the number of its trips
the true energy model rejects; and the same for PyVRP's multi-trip (reload)
model (:mod:`benchmarks.pyvrp_relaxed`, columns ``pyvrp_*``, skipped with a
note when the optional package is missing).  Each plan is also re-evaluated on
the same instance under every other model of its family
(:mod:`benchmarks.multitrip_cross`, column ``cross``; ``multitrip_cross.csv``
and a feasibility matrix in the report).  A separate table measures trip energy checks
per second (:func:`routing.multitrip.trips.evaluate_trips` on batches of
random three-customer trips).

``python -m truckdrone.benchmarks.multitrip [--quick] [--out DIR] [--data DIR] [--time-limit S]`` writes
``multitrip.csv``, ``multitrip_cross.csv``, ``multitrip_checks.csv``, ``multitrip.md`` and
``multitrip_makespan.png``; finished cases are skipped on a re-run.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import locate, missing, note
from truckdrone.benchmarks.multitrip_cross import cross_evaluate, cross_frame, report_lines
from truckdrone.benchmarks.pyvrp_relaxed import pyvrp_available, pyvrp_row
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.instances.atomic import open_output, write_text_atomic

MODELS = ("rh", "linear", "ld", "r3", "liu", "mfstsp-nonlinear", "tseng", "fixed-range")
"""Energy models every generated instance is solved under."""

GENERATED = ((20, 3, "exact"), (50, 4, "heuristic"), (100, 5, "heuristic"))
CHENG = (("Set_A1_Cust_10_1", "exact"), ("Set_A1_Cust_20_1", "exact"), ("Set_A2_Cust_20_1", "exact"),
         ("Set_A2_Cust_50_1", "heuristic"))
MFSTSP = (("20170606T123216270309", 101), ("20170606T123954019627", 102))


def load(params: dict):
    """The problem of a case."""
    from truckdrone.instances.cheng import read_cheng
    from truckdrone.instances.mfstsp_multitrip import read_mfstsp_multitrip
    from truckdrone.routing.multitrip.generate import generate
    kind = params["source"]
    if kind == "generated":
        extra = {"range_m": 8000.0} if params["energy"] == "fixed-range" else None
        return generate(int(params["n_customers"]), int(params["n_drones"]), seed=int(params["seed"]),
                        energy=params["energy"], side_m=4000.0, capacity_kg=2.0, model_params=extra)
    if kind == "cheng":
        return read_cheng(Path(params["path"]), energy=params["energy"])
    return read_mfstsp_multitrip(Path(params["path"]), int(params["vehicles"]), energy=params["energy"])


def relaxed_row(problem, servable, time_limit_s: float) -> dict:
    """OR-Tools routing alone with the range limit; its trips re-checked with the true energy model."""
    from truckdrone.routing.multitrip.relaxed import relaxed_routes
    from truckdrone.routing.multitrip.trips import evaluate_trips
    t0 = time.perf_counter()
    routes = relaxed_routes(problem, servable, time_limit_s=time_limit_s)
    classes = problem.drone_class_index
    bad, end = 0, {}
    for drone, _, seq in routes:
        data = evaluate_trips(problem, int(classes[drone]), np.asarray([seq]))
        bad += int(not data.energy_ok[0])
        start = end.get(drone, 0.0)
        end[drone] = max(start + data.duration_s[0], data.release_end_s[0]) + problem.fleet[int(classes[drone])].turnaround_s
    makespan = max((e - problem.fleet[int(classes[d])].turnaround_s for d, e in end.items()), default=np.nan)
    return {"relaxed_trips": len(routes), "relaxed_energy_violations": bad,
            "relaxed_served": sum(len(s) for _, _, s in routes), "relaxed_makespan_s": float(makespan),
            "relaxed_runtime_s": time.perf_counter() - t0}


def task(params: dict) -> list[dict]:
    """Solve one case; one row."""
    from truckdrone.routing.multitrip import only_customers, servable_customers, solve
    full = load(params)
    servable, unserved = servable_customers(full)       # Murray & Raj's 100-lb parcels fit no drone

    def restricted(case: dict):
        return only_customers(load(case), servable) if unserved else load(case)

    problem = restricted(params)
    result = solve(problem, method=params["method"], time_limit_s=float(params["time_limit_s"]), seed=0)
    ev = result.evaluation
    per_drone = pd.Series([t.drone for t in ev.trips]).value_counts() if ev and ev.trips else pd.Series(dtype=int)
    row = {"status": result.status, "feasible": bool(ev.feasible) if ev else False,
           "makespan_s": result.objective_s, "bound_s": result.bound_s, "runtime_s": result.runtime_s,
           "energy_j": ev.energy_j if ev else np.nan, "fleet": problem.n_drones,
           "drones_used": ev.drones_used if ev else 0, "n_trips": len(ev.trips) if ev else 0,
           "trips_per_drone_mean": float(per_drone.mean()) if len(per_drone) else 0.0,
           "trips_per_drone_max": int(per_drone.max()) if len(per_drone) else 0,
           "parcels_per_trip": float(np.mean([len(t.customers) for t in ev.trips])) if ev and ev.trips else 0.0,
           "unserved": len(unserved), "energy_checks": result.statistics.evaluations}
    customers = [int(c) for c in problem.customers]
    row.update(relaxed_row(problem, customers, float(params["time_limit_s"])))
    row.update(pyvrp_row(problem, customers, float(params["time_limit_s"])))
    row["cross"] = json.dumps(cross_evaluate(params, result.solution, restricted))
    return [row]


def validate(params: dict, rows: list[dict]) -> None:
    """Every plan of the benchmark passed the evaluator inside :func:`routing.multitrip.solve`."""
    for row in rows:
        if not row["feasible"]:
            raise AssertionError(f"{params['case_id']}: the evaluator rejected the plan")


def cases(quick: bool, data=None, time_limit_s: float | None = None) -> pd.DataFrame:
    """The case table: generated cases, then those of the Cheng and Murray & Raj files present.

    ``data``: the data folder (:mod:`benchmarks.data`).  ``time_limit_s`` per
    solver run (default 60 s, quick 10 s).
    """
    limit = float(time_limit_s or (10.0 if quick else 60.0))
    rows = []
    gen = GENERATED[:1] + GENERATED[2:] if quick else GENERATED
    models = ("rh", "mfstsp-nonlinear", "fixed-range") if quick else MODELS
    for n, k, method in gen:
        for energy in models:
            rows.append({"case_id": f"gen{n}-{energy}", "source": "generated", "instance": f"gen-{n}-{k}",
                         "n_customers": n, "n_drones": k, "seed": 1, "energy": energy, "method": method,
                         "time_limit_s": limit, "path": "", "vehicles": 0})
    sets = {name: locate(name, data, quick) for name in ("cheng_drp_a", "mfstsp")}
    for name, folder in sets.items():
        if folder is None:
            note(f"{missing([name], data)}; the cases of {name}/ are left out")
    cheng = (CHENG[:2] if quick else CHENG) if sets["cheng_drp_a"] else ()
    murray_raj = (MFSTSP[:1] if quick else MFSTSP) if sets["mfstsp"] else ()
    absent = []
    for name, method in cheng:
        path = sets["cheng_drp_a"] / f"{name}.txt"
        if not path.is_file():
            absent.append(path)
            continue
        for energy in (("rh",) if quick else ("rh", "linear")):
            rows.append({"case_id": f"{name}-{energy}", "source": "cheng", "instance": name, "n_customers": 0,
                         "n_drones": 0, "seed": 0, "energy": energy, "method": method, "time_limit_s": limit,
                         "path": str(path), "vehicles": 0})
    for name, vehicles in murray_raj:
        path = sets["mfstsp"] / "Problems" / name
        if not path.is_dir():
            absent.append(path)
            continue
        for energy in ("mfstsp-nonlinear", "mfstsp-linear"):
            rows.append({"case_id": f"{name}-{vehicles}-{energy}", "source": "mfstsp", "instance": name,
                         "n_customers": 0, "n_drones": 0, "seed": 0, "energy": energy, "method": "heuristic",
                         "time_limit_s": limit, "path": str(path), "vehicles": vehicles})
    if absent:
        note(f"no {', '.join(map(str, absent))}; the cases of these instances are left out")
    return pd.DataFrame(rows)


def check_rate(quick: bool) -> pd.DataFrame:
    """Trip energy checks per second for each model (three-customer trips, batches of 100 000)."""
    from truckdrone.routing.multitrip.generate import generate
    from truckdrone.routing.multitrip.trips import evaluate_trips
    out = []
    rng = np.random.default_rng(0)
    n = 20_000 if quick else 100_000
    for energy in MODELS:
        extra = {"range_m": 8000.0} if energy == "fixed-range" else None
        problem = generate(100, 5, seed=1, energy=energy, capacity_kg=2.0, model_params=extra)
        seqs = np.argsort(rng.random((n, 100)), axis=1)[:, :3] + 1
        evaluate_trips(problem, 0, seqs[:100])
        t0 = time.perf_counter()
        evaluate_trips(problem, 0, seqs)
        dt = time.perf_counter() - t0
        out.append({"energy": energy, "trips": n, "seconds": dt, "checks_per_s": n / dt})
    return pd.DataFrame(out)


def _report(results: pd.DataFrame, rates: pd.DataFrame, cross: pd.DataFrame, path: Path) -> None:
    cols = ["instance", "energy", "method", "status", "fleet", "drones_used", "n_trips", "trips_per_drone_mean",
            "parcels_per_trip", "makespan_s", "bound_s", "energy_j", "unserved", "runtime_s",
            "relaxed_trips", "relaxed_served", "relaxed_energy_violations", "relaxed_makespan_s",
            "pyvrp_trips", "pyvrp_served", "pyvrp_energy_violations", "pyvrp_range_violations", "pyvrp_makespan_s"]
    pyvrp = ("The *energy-relaxed (PyVRP)* columns are PyVRP's multi-trip (reload) model (`benchmarks.pyvrp_relaxed`), "
             "its trips re-checked with the true model; PyVRP bounds distance per route, not per trip, so the range "
             "limit is checked afterwards (`pyvrp_range_violations`)." if pyvrp_available() else
             "The *energy-relaxed (PyVRP)* comparison was skipped: the optional package `pyvrp` is not installed "
             "(`pip install truckdrone[bench]`).")
    lines = ["# Multi-trip drone delivery under each energy model", "",
             "Plans by `routing.multitrip.solve` (every plan passed the multi-trip evaluator); the *energy-relaxed* "
             "columns are OR-Tools routing alone with the range limit of `routing.multitrip.relaxed.range_limit_m`, "
             "its trips re-checked with the true model.", "", pyvrp, "",
             _table(results.reindex(columns=cols)), "", *report_lines(cross),
             "## Trip energy checks per second", "", _table(rates), ""]
    write_text_atomic(path, "\n".join(lines))


def _table(frame: pd.DataFrame) -> str:
    def fmt(v):
        return f"{v:.1f}" if isinstance(v, float) else str(v)
    head = "| " + " | ".join(frame.columns) + " |"
    rule = "|" + "---|" * len(frame.columns)
    body = ["| " + " | ".join(fmt(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join([head, rule, *body])


def _plot(results: pd.DataFrame, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    gen = results[results["source"] == "generated"]
    fig, ax = plt.subplots(figsize=(8, 4))
    for inst, frame in gen.groupby("instance"):
        ax.plot(frame["energy"], frame["makespan_s"], marker="o", label=inst)
    ax.set_ylabel("makespan [s]")
    ax.set_xlabel("energy model")
    ax.legend()
    ax.tick_params(axis="x", rotation=30)
    fig.tight_layout()
    with open_output(path, binary=True) as fh:
        fig.savefig(fh, dpi=120, format="png")
    plt.close(fig)


def run(out_dir="benchmarks/out/multitrip", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None, time_limit_s: float | None = None) -> dict:
    """Run the benchmark; returns the summary.  ``data`` and ``time_limit_s``: see :func:`cases`."""
    table = cases(quick, data, time_limit_s)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = run_sweep(table, task, out / "multitrip.csv", validate=validate, workers=workers,
                        executor=executor, scheduler=scheduler, desc="multitrip")
    rates = check_rate(quick)
    with open_output(out / "multitrip_checks.csv", newline="") as fh:
        rates.to_csv(fh, index=False)
    cross = cross_frame(results)
    with open_output(out / "multitrip_cross.csv", newline="") as fh:
        cross.to_csv(fh, index=False)
    _report(results, rates, cross, out / "multitrip.md")
    _plot(results, out / "multitrip_makespan.png")
    return {"csv": str(out / "multitrip.csv"), "report": str(out / "multitrip.md"), "cases": len(results),
            "min_checks_per_s": float(rates["checks_per_s"].min()),
            "relaxed_energy_violations": int(results["relaxed_energy_violations"].sum()),
            "pyvrp_energy_violations": (int(results["pyvrp_energy_violations"].sum())
                                        if "pyvrp_energy_violations" in results and pyvrp_available() else None)}


def _extend(parser) -> None:
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per solver run (default 60, quick 10)")


def _extra(args) -> dict:
    return {"data": args.data, "time_limit_s": args.time_limit}


def main(argv=None) -> int:
    return benchmark_main(run, "Multi-trip drone delivery under each energy model", "benchmarks/out/multitrip", argv,
                          _extend, _extra)


if __name__ == "__main__":
    sys.exit(main())
