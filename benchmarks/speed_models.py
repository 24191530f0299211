"""How the energy model changes the chosen speeds: the speed counterpart of ``model-routes``.

On Raj & Murray's (2020) mFSTSP-VDS problems, for each energy model with a
power curve (:data:`STUDY_MODELS`, every one bound to the same drone of their
vehicle file), each speed policy is planned (:func:`routing.solve.solve`);
then every ``variable`` plan is judged under every other model twice: at its
own speeds (is it still feasible?) and with its route and sorties kept but the
speeds chosen again by that model (what makespan and energy?).  Every leg of
every ``variable`` plan is kept with its payload, length and chosen speed.

Writes ``speed_models.csv`` (one row per plan), ``speed_legs.csv`` (one row per
leg), ``speed_cross.csv`` (plan model × judging model) and ``speed_models.md``
into ``--out``, with two plots: chosen speed against payload and leg length
per model, and makespan per policy and model.

    python -m truckdrone.benchmarks.speed_models --quick
    python -m truckdrone.benchmarks.speed_models --data DIR --size 25 --problems 2 --vehicles 103
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import replace
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.data import add_data_argument, require
from truckdrone.benchmarks.index import write_index
from truckdrone.benchmarks.mfstsp_archive import problems_by_size
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic

STUDY_MODELS = ("mfstsp-nonlinear", "r3", "r2", "rh", "ld", "liu", "baek")
"""Energy models with a power curve, in the order of the tables."""

POLICIES = ("maximum", "maximum-range", "variable")


def _plan_rows(folder: Path, vehicle: int, uavs: int, models, time_limit_s: float, seed: int):
    from truckdrone.instances.mfstsp_vds import read_problem
    from truckdrone.routing.evaluate import evaluate
    from truckdrone.routing.solve import solve
    from truckdrone.routing.stop import MaxRuntime

    plans, legs, cross = [], [], []
    variable = {}
    problems = {m: read_problem(folder, vehicle, uavs, speeds="variable", energy=m) for m in models}
    for m in models:
        for policy in POLICIES:
            problem = problems[m].with_speed_policy(policy)
            res = solve(problem, stop=MaxRuntime(time_limit_s), seed=seed)
            print(f"speed-models: {folder.name} {vehicle}/{uavs} {m} {policy}: {res.objective_s:.2f} s "
                  f"({res.status})", file=sys.stderr, flush=True)
            ev = res.evaluation
            sorties = ev.schedule.sorties if ev is not None and ev.schedule is not None else ()
            plans.append({"problem": folder.name, "vehicle": vehicle, "uavs": uavs, "model": m, "policy": policy,
                          "makespan_s": res.objective_s, "feasible": bool(ev is not None and ev.feasible),
                          "drone_customers": len(sorties), "energy_j": ev.energy_j if ev is not None else math.nan,
                          "hover_s": sum(t.hover_s for t in sorties)})
            if policy != "variable" or res.solution is None:
                continue
            variable[m] = res.solution
            dtype = problem.uavs[0].type
            for t in sorties:
                s = t.sortie
                for leg, (a, b) in enumerate(zip(s.stops, s.stops[1:])):
                    legs.append({"problem": folder.name, "vehicle": vehicle, "uavs": uavs, "model": m,
                                 "leg": "loaded" if leg < len(s.customers) else "empty",
                                 "payload_kg": float(problem.parcel_kg[s.customers[0]]) if leg == 0 else 0.0,
                                 "length_m": float(dtype.distance_m[a, b]), "speed_m_s": t.speeds_m_s[leg],
                                 "hover_s": t.hover_s})
    for a, solution in variable.items():
        free = replace(solution, sorties=tuple(s.with_speeds(None) for s in solution.sorties))
        for b in models:
            fixed = evaluate(problems[b], solution)
            again = evaluate(problems[b], free)
            cross.append({"problem": folder.name, "vehicle": vehicle, "uavs": uavs, "plan_model": a, "judge_model": b,
                          "feasible_at_its_speeds": fixed.feasible,
                          "infeasible_sorties_at_its_speeds": sum("energy" in v or "endurance" in v
                                                                  for v in fixed.violations),
                          "feasible_speeds_chosen_again": again.feasible,
                          "makespan_speeds_chosen_again_s": again.makespan_s,
                          "energy_speeds_chosen_again_j": again.energy_j})
    return plans, legs, cross


def run(size: int = 25, vehicles=(103,), uavs=(2,), models=STUDY_MODELS, time_limit_s: float = 10.0,
        max_problems: int = 1, out: Path | None = None, quick: bool = False, data=None, seed: int = 0) -> dict:
    """Run the study; returns the three tables and writes them (and the plots) to ``out``."""
    for m in models:
        if m not in STUDY_MODELS:
            raise InputError(f"--models: {m!r} is not a model with a power curve of this study "
                             f"({', '.join(STUDY_MODELS)})")
    folder = require("mfstsp_vds", data, quick)
    by_size = problems_by_size(folder / "Problems")
    if quick:
        size, time_limit_s, max_problems = min(by_size), 1.0, 1
    if size not in by_size:
        raise InputError(f"{folder / 'Problems'}: no problem with {size} customers")
    plans, legs, cross = [], [], []
    for f in by_size[size][:max_problems]:
        for v in vehicles:
            for k in uavs:
                p, l, c = _plan_rows(f, v, k, models, time_limit_s, seed)
                plans += p
                legs += l
                cross += c
    tables = {"plans": pd.DataFrame(plans), "legs": pd.DataFrame(legs), "cross": pd.DataFrame(cross)}
    if out is not None:
        write(tables, Path(out))
    return tables


def write(tables: dict, out: Path) -> None:
    """CSV tables, plots and ``speed_models.md``."""
    out.mkdir(parents=True, exist_ok=True)
    for name, file in (("plans", "speed_models.csv"), ("legs", "speed_legs.csv"), ("cross", "speed_cross.csv")):
        with open_output(out / file, newline="") as fh:
            tables[name].to_csv(fh, index=False)
    plans, legs, cross = tables["plans"], tables["legs"], tables["cross"]
    lines = ["# Chosen speeds under each energy model", ""]
    if not plans.empty:
        ms = plans.pivot_table(index="model", columns="policy", values="makespan_s", aggfunc="mean")
        ms = ms.reindex(index=[m for m in STUDY_MODELS if m in ms.index], columns=list(POLICIES))
        drones = plans.pivot_table(index="model", columns="policy", values="drone_customers", aggfunc="mean")
        lines += ["Mean makespan [s] per model and policy (drone customers in brackets):", "",
                  "| model | " + " | ".join(POLICIES) + " |", "|---|" + "---|" * len(POLICIES)]
        for m in ms.index:
            lines.append(f"| {m} | " + " | ".join(f"{ms.loc[m, p]:.1f} ({drones.loc[m, p]:.1f})" for p in POLICIES)
                         + " |")
    if not legs.empty:
        g = legs.groupby(["model", "leg"]).speed_m_s.agg(["count", "mean", "min", "max"]).reset_index()
        lines += ["", "Chosen speeds of the `variable` plans [m/s]:", "", "| model | leg | legs | mean | min | max |",
                  "|---|---|---|---|---|---|"]
        for r in g.itertuples():
            lines.append(f"| {r.model} | {r.leg} | {r.count} | {r.mean:.2f} | {r.min:.2f} | {r.max:.2f} |")
    if not cross.empty:
        feas = cross.pivot_table(index="plan_model", columns="judge_model", values="feasible_at_its_speeds",
                                 aggfunc="mean")
        lines += ["", "Share of `variable` plans (rows) still feasible at their own speeds under another model "
                      "(columns):", "", "| plan \\ judge | " + " | ".join(feas.columns) + " |",
                  "|---|" + "---|" * len(feas.columns)]
        for a in feas.index:
            lines.append(f"| {a} | " + " | ".join(f"{feas.loc[a, b]:.2f}" for b in feas.columns) + " |")
    write_text_atomic(out / "speed_models.md", "\n".join(lines) + "\n")
    _plots(plans, legs, out)


def _plots(plans: pd.DataFrame, legs: pd.DataFrame, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not legs.empty:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for m, g in legs.groupby("model", sort=False):
            loaded = g[g.leg == "loaded"]
            axes[0].scatter(loaded.payload_kg, loaded.speed_m_s, s=12, label=m, alpha=0.7)
            axes[1].scatter(g.length_m / 1000.0, g.speed_m_s, s=12, label=m, alpha=0.7)
        axes[0].set(xlabel="parcel on the loaded leg [kg]", ylabel="chosen speed [m/s]", title="speed vs payload")
        axes[1].set(xlabel="leg length [km]", ylabel="chosen speed [m/s]", title="speed vs leg length (both legs)")
        axes[1].legend(fontsize=7)
        fig.tight_layout()
        with open_output(out / "speed_vs_payload_and_length.png", "wb") as fh:
            fig.savefig(fh, dpi=110)
        plt.close(fig)
    if not plans.empty:
        ms = plans.pivot_table(index="model", columns="policy", values="makespan_s", aggfunc="mean")
        ms = ms.reindex(index=[m for m in STUDY_MODELS if m in ms.index], columns=list(POLICIES))
        fig, ax = plt.subplots(figsize=(8, 4))
        ms.plot.bar(ax=ax)
        ax.set(ylabel="mean makespan [s]", title="makespan per speed policy and energy model")
        fig.tight_layout()
        with open_output(out / "makespan_per_policy_and_model.png", "wb") as fh:
            fig.savefig(fh, dpi=110)
        plt.close(fig)


def _ints(text: str) -> list[int]:
    return [int(x) for x in text.split(",") if x.strip()]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=f"python -m {__spec__.name}", description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the smallest problem, 1-s runs")
    ap.add_argument("--size", type=int, default=25, help="customers of the problems studied")
    ap.add_argument("--problems", type=int, default=1)
    ap.add_argument("--vehicles", type=_ints, default=[103])
    ap.add_argument("--uavs", type=_ints, default=[2])
    ap.add_argument("--models", type=lambda s: [x.strip() for x in s.split(",") if x.strip()],
                    default=list(STUDY_MODELS))
    ap.add_argument("--time-limit", type=float, default=10.0, help="search time per plan [s]")
    ap.add_argument("--seed", type=int, default=0)
    add_data_argument(ap)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/speed-models"))
    args = ap.parse_args(argv)
    try:
        tables = run(args.size, args.vehicles, args.uavs, args.models, args.time_limit, args.problems, args.out,
                     args.quick, args.data, args.seed)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print((args.out / "speed_models.md").read_text())
    write_index(args.out, {"plans": len(tables["plans"]), "report": str(args.out / "speed_models.md")},
                ap.description)
    return 0


if __name__ == "__main__":
    sys.exit(main())
