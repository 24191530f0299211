"""Multi-trip plans made under one energy model, re-evaluated under the others.

A plan of :mod:`benchmarks.multitrip` (same customers, same fleet) is checked
by :func:`routing.multitrip.evaluate.evaluate` on the same instance rebuilt
under each other model of its case family: :data:`GENERATED_FAMILY` for
generated instances, :data:`CHENG_FAMILY` for Cheng et al.'s Set A and
:data:`MFSTSP_FAMILY` for Murray & Raj's folders.  A model that cannot be
built for the instance's drone (its :class:`energy.errors.InputError`) is
skipped and the reason recorded.
"""

from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np
import pandas as pd

from truckdrone.energy.errors import InputError

GENERATED_FAMILY = ("rh", "linear", "ld", "r3", "liu", "mfstsp-nonlinear", "tseng", "fixed-range")
"""Evaluation models of generated instances (the models they are solved under)."""

CHENG_FAMILY = ("rh", "linear", "mfstsp-nonlinear", "mfstsp-linear", "ld", "r3")
"""Evaluation models of Cheng Set A instances."""

MFSTSP_FAMILY = ("mfstsp-nonlinear", "mfstsp-linear")
"""Evaluation models of Murray & Raj folders."""

COLUMNS = ("source", "instance", "plan_energy", "eval_energy", "feasible", "n_trips", "trips_infeasible", "energy_j", "skipped")


def family(source: str) -> tuple[str, ...]:
    """Evaluation models of a case source (``generated``, ``cheng`` or ``mfstsp``)."""
    return {"generated": GENERATED_FAMILY, "cheng": CHENG_FAMILY}.get(source, MFSTSP_FAMILY)


def cross_evaluate(params: dict, solution, load: Callable[[dict], object]) -> list[dict]:
    """Evaluate ``solution`` on the case's instance rebuilt under every model of its family.

    Parameters
    ----------
    params : dict
        Case parameters (``source``, ``energy`` and what ``load`` needs).
    solution : routing.multitrip.solution.MultiTripSolution or None
        The plan made under ``params["energy"]``.
    load : callable
        ``load(params) -> MultiTripProblem``.

    Returns
    -------
    list of dict
        One record per evaluation model: ``eval_energy``, ``feasible``, ``n_trips``,
        ``trips_infeasible`` (trips beyond the battery), ``energy_j`` [J] (NaN for
        limit models), ``skipped`` (why the model was not evaluated, else empty).
    """
    from truckdrone.routing.multitrip.evaluate import evaluate
    out = []
    for model in family(params["source"]):
        rec = {"eval_energy": model, "feasible": None, "n_trips": 0, "trips_infeasible": 0,
               "energy_j": float("nan"), "skipped": ""}
        if solution is None:
            rec["skipped"] = "no plan"
        else:
            try:
                problem = load({**params, "energy": model})
            except InputError as exc:
                rec["skipped"] = str(exc)
            else:
                ev = evaluate(problem, solution)
                rec.update(feasible=bool(ev.feasible), n_trips=len(ev.trips),
                           trips_infeasible=int(sum(not t.energy_ok for t in ev.trips)), energy_j=float(ev.energy_j))
        out.append(rec)
    return out


def cross_frame(results: pd.DataFrame) -> pd.DataFrame:
    """Long table (one row per plan and evaluation model) from the ``cross`` JSON column of the results."""
    rows = []
    for res in results.itertuples(index=False):
        text = getattr(res, "cross", None)
        if not isinstance(text, str) or not text:
            continue
        for rec in json.loads(text):
            rows.append({"source": res.source, "instance": res.instance, "plan_energy": res.energy, **rec})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def matrix(cross: pd.DataFrame) -> pd.DataFrame:
    """Share of trips infeasible, planning models (rows) × evaluation models (columns), over all instances.

    Trips of every plan of a planning model are pooled; a cell is NaN when no plan
    of that row could be evaluated under that column's model.
    """
    done = cross[cross["skipped"].fillna("") == ""]
    sums = done.groupby(["plan_energy", "eval_energy"])[["trips_infeasible", "n_trips"]].sum()
    share = (sums["trips_infeasible"] / sums["n_trips"].replace(0, np.nan)).unstack("eval_energy")
    rows = list(dict.fromkeys(cross["plan_energy"]))
    cols = list(dict.fromkeys(cross["eval_energy"]))
    return share.reindex(index=rows, columns=cols)


def report_lines(cross: pd.DataFrame) -> list[str]:
    """Markdown section: one feasibility matrix per case source family, and the skipped models."""
    lines = ["## Plans re-evaluated under every other model", "",
             "Share of trips beyond the battery when the plan made under the row's model is evaluated "
             "(`routing.multitrip.evaluate`) on the same instance under the column's model; trips of all "
             "instances of a family pooled. Plans infeasible under the column's model (any rule) in brackets "
             "as infeasible/evaluated. `-`: not evaluated.", ""]
    if cross.empty:
        return lines + ["No cross-evaluation recorded.", ""]
    names = {"generated": "Generated instances", "cheng": "Cheng Set A", "mfstsp": "Murray & Raj folders"}
    for source, frame in cross.groupby("source", sort=False):
        share = matrix(frame)
        plans = frame[frame["skipped"].fillna("") == ""]
        bad = plans.groupby(["plan_energy", "eval_energy"])["feasible"].agg(lambda s: f"{int((~s.astype(bool)).sum())}/{len(s)}")
        head = "| plan \\ eval | " + " | ".join(share.columns) + " |"
        body = [head, "|" + "---|" * (len(share.columns) + 1)]
        for plan, row in share.iterrows():
            cells = [("-" if np.isnan(v) else f"{v:.2f} ({bad.get((plan, col), '')})") for col, v in row.items()]
            body.append(f"| {plan} | " + " | ".join(cells) + " |")
        lines += [f"### {names.get(source, source)}", "", *body, ""]
    skipped = cross[cross["skipped"].fillna("") != ""].drop_duplicates(["instance", "eval_energy"])
    for rec in skipped.itertuples(index=False):
        lines.append(f"- {rec.instance}: `{rec.eval_energy}` not evaluated: {rec.skipped}")
    return lines + [""]

