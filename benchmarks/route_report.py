"""Summary, markdown report and plots of the model-routes benchmark (:mod:`benchmarks.model_routes`)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.instances.atomic import open_output, write_text_atomic

KEY = ["problem", "vehicles", "n_uavs", "planner"]
"""Columns that identify one planning situation (plans under different models are compared within it)."""


def edit_distance(a, b) -> int:
    """Levenshtein distance between two sequences (insertions, deletions, substitutions)."""
    prev = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        cur = [i]
        for j, y in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (x != y)))
        prev = cur
    return prev[-1]


def _servers(solution_json: str) -> tuple[list[int], dict[int, str]]:
    """Truck customers in tour order and the server ("truck" or "drone") of each customer."""
    d = json.loads(solution_json)
    tour = d["route"][1:-1]
    server = {c: "truck" for c in tour}
    for _, _, customers, _ in d["sorties"]:
        for c in customers:
            server[c] = "drone"
    return tour, server


def route_difference(solution_json: str, reference_json: str) -> tuple[float, int]:
    """(share of customers whose server changed, edit distance of the truck tours) against a reference plan."""
    tour, server = _servers(solution_json)
    ref_tour, ref_server = _servers(reference_json)
    customers = sorted(ref_server)
    changed = sum(server.get(c) != ref_server[c] for c in customers)
    return changed / len(customers) if customers else 0.0, edit_distance(tour, ref_tour)


def _ordered(models, frame_models):
    seen = [m for m in dict.fromkeys(models) if m in set(frame_models)]
    return seen + sorted(set(frame_models) - set(seen))


def summarise(frame: pd.DataFrame, reference: str, order=None) -> dict:
    """Per-plan table, per-planning-model summary and the feasibility matrices.

    Returns
    -------
    dict
        ``plans`` (one row per plan: own and reference-model evaluation,
        route difference), ``by_plan`` (means per planning model),
        ``sorties_matrix`` (share of sorties over their endurance, planning
        model × evaluation model), ``plans_matrix`` (share of plans feasible).
    """
    frame = frame[frame["solution"].fillna("") != ""].copy()
    frame["feasible"] = frame["feasible"].astype(str).str.lower().eq("true")
    order = _ordered(order or [], list(frame["plan_model"].unique()) + list(frame["eval_model"].unique()))
    own = frame[frame["eval_model"] == frame["plan_model"]].set_index(KEY + ["plan_model"])
    ref = frame[frame["eval_model"] == reference].set_index(KEY + ["plan_model"])
    ref_plans = own.xs(reference, level="plan_model") if reference in own.index.get_level_values(-1) else None
    rows = []
    for idx, r in own.iterrows():
        key = idx[:-1]
        row = dict(zip(KEY + ["plan_model"], idx))
        row.update({"n_customers": r["n_customers"], "n_sorties": r["n_sorties"],
                    "n_drone_customers": r["n_drone_customers"], "makespan_s": r["makespan_s"],
                    "energy_per_delivery_own_j": r["energy_per_drone_delivery_j"]})
        if idx in ref.index:
            q = ref.loc[idx]
            row.update({"feasible_ref": bool(q["feasible"]), "sorties_over_ref": q["sorties_over_endurance"],
                        "makespan_ref_s": q["makespan_s"], "energy_per_delivery_ref_j": q["energy_per_drone_delivery_j"],
                        "drone_energy_ref_j": q["drone_energy_j"], "cruise_energy_ref_j": q["cruise_energy_j"],
                        "hover_energy_ref_j": q["hover_energy_j"]})
        if ref_plans is not None and key in ref_plans.index:
            base = ref_plans.loc[key]
            share, dist = route_difference(r["solution"], base["solution"])
            row.update({"server_changed_share": share, "truck_edit_distance": dist,
                        "makespan_vs_ref_plan": r["makespan_s"] / base["makespan_s"]})
        rows.append(row)
    plans = pd.DataFrame(rows)
    groups = plans.groupby("plan_model", sort=False)
    by_plan = pd.DataFrame({
        "plans": groups.size(),
        "makespan_s": groups["makespan_s"].mean(),
        "makespan_vs_ref_plan": groups["makespan_vs_ref_plan"].mean() if "makespan_vs_ref_plan" in plans else np.nan,
        "drone_customers": groups["n_drone_customers"].mean(),
        "drone_share": groups["n_drone_customers"].sum() / groups["n_customers"].sum(),
        "plans_infeasible_ref": 1.0 - groups["feasible_ref"].mean(),
        "sorties_infeasible_ref": groups["sorties_over_ref"].sum() / groups["n_sorties"].sum().clip(lower=1),
        "energy_per_delivery_own_kj": groups["energy_per_delivery_own_j"].mean() / 1000,
        "energy_per_delivery_ref_kj": groups["energy_per_delivery_ref_j"].mean() / 1000,
        "non_cruise_share_ref": 1.0 - groups["cruise_energy_ref_j"].sum() / groups["drone_energy_ref_j"].sum(),
        "hover_share_ref": groups["hover_energy_ref_j"].sum() / groups["drone_energy_ref_j"].sum(),
        "server_changed_share": groups["server_changed_share"].mean() if "server_changed_share" in plans else np.nan,
        "truck_edit_distance": groups["truck_edit_distance"].mean() if "truck_edit_distance" in plans else np.nan,
    }).reindex([m for m in order if m in set(plans["plan_model"])]).reset_index(names="plan_model")
    situation = plans.groupby(["plan_model", "vehicles", "n_uavs"], sort=False)
    by_situation = pd.DataFrame({
        "makespan_vs_ref_plan": situation["makespan_vs_ref_plan"].mean() if "makespan_vs_ref_plan" in plans else np.nan,
        "drone_share": situation["n_drone_customers"].sum() / situation["n_customers"].sum(),
        "sorties_infeasible_ref": situation["sorties_over_ref"].sum() / situation["n_sorties"].sum().clip(lower=1),
    }).reset_index()
    g = frame.groupby(["plan_model", "eval_model"])
    sorties = (g["sorties_over_endurance"].sum() / g["n_sorties"].sum().clip(lower=1)).unstack()
    feasible = g["feasible"].mean().unstack()
    rows_order = [m for m in order if m in sorties.index]
    cols_order = [m for m in order if m in sorties.columns]
    return {"plans": plans, "by_plan": by_plan, "by_situation": by_situation, "sorties_matrix": sorties.reindex(index=rows_order, columns=cols_order),
            "plans_matrix": feasible.reindex(index=rows_order, columns=cols_order)}


def _md(frame: pd.DataFrame, fmt: dict | None = None, index: bool = False) -> str:
    fmt = fmt or {}
    frame = frame.reset_index() if index else frame
    cols = list(frame.columns)
    lines = ["| " + " | ".join(map(str, cols)) + " |", "|" + "---|" * len(cols)]
    for _, r in frame.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            if isinstance(v, (float, np.floating)):
                cells.append("" if np.isnan(v) else (fmt.get(c, "{:.3g}").format(v)))
            else:
                cells.append(str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _by_situation(frame: pd.DataFrame, order: list) -> str:
    """Pivot: planning model x (vehicle file, drones) of makespan ratio, drone share, sorties over endurance."""
    parts = []
    for col, label, f in (("makespan_vs_ref_plan", "makespan / reference plan's", "{:.3f}"),
                          ("drone_share", "share of customers served by drone", "{:.1%}"),
                          ("sorties_infeasible_ref", "share of sorties over endurance under the reference", "{:.1%}")):
        pivot = frame.pivot_table(index="plan_model", columns=["vehicles", "n_uavs"], values=col, aggfunc="mean")
        pivot = pivot.reindex([m for m in order if m in pivot.index])
        pivot.columns = [f"{v}, {k} drone{'s' if k > 1 else ''}" for v, k in pivot.columns]
        parts += [f"{label}:", "", _md(pivot.rename_axis("planned under"), {c: f for c in pivot.columns}, index=True), ""]
    return "\n".join(parts)


def write_report(summary: dict, path: Path, reference: str) -> Path:
    """``model_routes.md``: summary per planning model and both feasibility matrices."""
    by_plan = summary["by_plan"]
    pct = "{:.1%}"
    fmt = {"makespan_s": "{:.1f}", "makespan_vs_ref_plan": "{:.3f}", "drone_customers": "{:.2f}",
           "drone_share": pct, "plans_infeasible_ref": pct, "sorties_infeasible_ref": pct,
           "energy_per_delivery_own_kj": "{:.1f}", "energy_per_delivery_ref_kj": "{:.1f}",
           "non_cruise_share_ref": pct, "hover_share_ref": pct, "server_changed_share": pct,
           "truck_edit_distance": "{:.2f}"}
    plans = summary["plans"]
    situations = plans[KEY].drop_duplicates()
    text = [
        "# How the energy model changes the routes",
        "",
        f"{len(situations)} planning situations (problem x vehicle file x drone count x planner), "
        f"{len(plans)} plans. Reference model: `{reference}`.",
        "",
        "## Per planning model",
        "",
        "makespan: planned, under the planning model; makespan_vs_ref_plan: over the makespan of the plan made",
        f"under `{reference}` for the same situation; *_ref: the same decisions evaluated under `{reference}`;",
        "non_cruise_share_ref: drone energy spent in take-off, landing and hovering while waiting;",
        "server_changed_share: customers whose server (truck or drone) differs from the reference plan;",
        "truck_edit_distance: insertions, deletions and substitutions between the two truck tours.",
        "",
        _md(by_plan, fmt),
        "",
        "## By vehicle file and drone count",
        "",
        _by_situation(summary["by_situation"], order=list(by_plan["plan_model"])),
        "",
        "## Feasibility matrix: share of sorties over their endurance",
        "",
        "Rows: model the plan was made under; columns: model it is evaluated under.",
        "",
        _md(summary["sorties_matrix"].rename_axis("planned under \\ evaluated under"), {c: pct for c in
            summary["sorties_matrix"].columns}, index=True),
        "",
        "## Share of plans feasible",
        "",
        _md(summary["plans_matrix"].rename_axis("planned under \\ evaluated under"), {c: pct for c in
            summary["plans_matrix"].columns}, index=True),
        "",
    ]
    path = Path(path)
    write_text_atomic(path, "\n".join(text))
    return path


def plot_all(summary: dict, out_dir: Path, reference: str) -> list[Path]:
    """Feasibility heatmap, makespan and drone share per planning model, energy per delivery."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    paths = []
    m = summary["sorties_matrix"]
    fig, ax = plt.subplots(figsize=(0.9 * len(m.columns) + 3.0, 0.5 * len(m.index) + 2.2), constrained_layout=True)
    im = ax.imshow(m.to_numpy(dtype=float), cmap="Reds", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(m.columns)), m.columns, rotation=40, ha="right")
    ax.set_yticks(range(len(m.index)), m.index)
    for i in range(len(m.index)):
        for j in range(len(m.columns)):
            v = m.iat[i, j]
            if np.isfinite(v):
                ax.text(j, i, f"{v:.0%}", ha="center", va="center", fontsize=8, color="white" if v > 0.5 else "black")
    ax.set(xlabel="evaluated under", ylabel="planned under", title="share of sorties over their endurance")
    fig.colorbar(im, ax=ax, shrink=0.8)
    paths.append(out_dir / "feasibility_matrix.png")
    with open_output(paths[-1], binary=True) as fh:
        fig.savefig(fh, dpi=110, format="png")
    plt.close(fig)

    b = summary["by_plan"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    x = np.arange(len(b))
    axes[0].bar(x, b["makespan_vs_ref_plan"], color="tab:blue")
    axes[0].axhline(1.0, color="k", lw=0.8)
    axes[0].set(title=f"planned makespan / makespan planned under {reference}", ylabel="ratio")
    axes[1].bar(x, b["drone_share"], color="tab:green")
    axes[1].set(title="share of customers served by drone", ylabel="share")
    axes[2].bar(x, b["sorties_infeasible_ref"], color="tab:red")
    axes[2].set(title=f"sorties over endurance under {reference}", ylabel="share")
    for ax in axes:
        ax.set_xticks(x, b["plan_model"], rotation=40, ha="right")
        ax.grid(alpha=0.3, axis="y")
    paths.append(out_dir / "makespan_drone_share.png")
    with open_output(paths[-1], binary=True) as fh:
        fig.savefig(fh, dpi=110, format="png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
    w = 0.38
    ax.bar(x - w / 2, b["energy_per_delivery_own_kj"], w, label="under the planning model")
    ax.bar(x + w / 2, b["energy_per_delivery_ref_kj"], w, label=f"under {reference}")
    ax.set_xticks(x, b["plan_model"], rotation=40, ha="right")
    ax.set(ylabel="drone energy per drone delivery [kJ]", title="energy per delivery (limit models: none of their own)")
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    paths.append(out_dir / "energy_per_delivery.png")
    with open_output(paths[-1], binary=True) as fh:
        fig.savefig(fh, dpi=110, format="png")
    plt.close(fig)
    return paths
