"""The energy-model atlas: Zhang et al. (2020) Figs 4–11 for every model and both drones.

For the small and the large drone of Zhang et al.'s common setting (presets
``zhang-small``, ``zhang-large``: Tables C.1–C.2) and every registered model
that has a power curve, the round-trip energy per metre E_pm (loaded out,
empty back) and the eq. (17) range are computed

* against payload at 10 m/s (0–0.5 kg small, 0–7 kg large; Figs 4–5, 8–9),
* against airspeed at the nominal payload (0.5 kg, 7 kg), 1–25 m/s (Figs 6–7, 10–11;
  the ``tseng`` regression only on 1–5 m/s, its range of validity, as in the paper).

Outputs in ``out_dir``: ``atlas.csv`` (one row per model, drone, curve and grid
point), ``fig04_epm_payload_small.png`` … ``fig11_range_airspeed_large.png``
(the paper's models solid, the other models dashed), the same eight with the
suffix ``_as_computed`` for the parameters the paper's curves were computed with
(large rotor disc 0.14644 m² instead of the stated 0.027 m², κ = 1.15 in R3;
docs/energy-fidelity.md), and ``atlas.md`` with our numbers beside every value
the paper quotes (:mod:`benchmarks.zhang_quotes`).

Models that cannot describe a drone are listed with the reason (e.g.
``mfstsp-linear`` is defined only for Murray & Raj's cruise speeds; the limit
models have no power curve).  Run ``truckdrone benchmark energy-atlas`` or
``python -m truckdrone.benchmarks.energy_atlas``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.benchmarks.zhang_quotes import LARGE, PAPER_MODELS, SMALL, as_computed, quote_rows
from truckdrone.energy import get_model, model_names, preset
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic
from truckdrone.energy.registry import model_class

DRONES = (SMALL, LARGE)
VARIANTS = ("stated", "computed")
"""Tables C.1-C.2 as stated, and with the parameters the paper's curves were computed with
(:func:`benchmarks.zhang_quotes.as_computed`)."""
CRUISE_M_S = 10.0
"""The airspeed of the payload figures (Zhang §4.2) [m/s]."""

NOMINAL_PAYLOAD_KG = {SMALL: 0.5, LARGE: 7.0}
TSENG_MAX_SPEED_M_S = 5.0
"""Upper end of the airspeeds the LR regression was fitted on (Zhang §4.2.1) [m/s]."""

FIGURES = {
    # figure: (drone, x axis, quantity)
    4: (SMALL, "payload", "epm"), 5: (SMALL, "payload", "range"), 6: (SMALL, "airspeed", "epm"),
    7: (SMALL, "airspeed", "range"), 8: (LARGE, "payload", "epm"), 9: (LARGE, "payload", "range"),
    10: (LARGE, "airspeed", "epm"), 11: (LARGE, "airspeed", "range"),
}


def grids(drone: str, quick: bool) -> tuple[np.ndarray, np.ndarray]:
    """Payload [kg] and airspeed [m/s] grids of one drone."""
    top = NOMINAL_PAYLOAD_KG[drone]
    n_payload, step = (11, 1.0) if quick else (51, 0.25)
    return np.linspace(0.0, top, n_payload), np.round(np.arange(1.0, 25.0 + 1e-9, step), 4)


def atlas_models(drone: str) -> tuple[list[str], dict[str, str]]:
    """Models with a power curve for ``drone`` and, for the others, why not."""
    p = preset(drone)
    usable, skipped = [], {}
    for name in model_names():
        if model_class(name).kind == "limit":
            skipped[name] = "limit model: no power curve"
            continue
        try:
            model = get_model(name, p.drone, p.environment)
        except InputError as exc:
            skipped[name] = str(exc)
            continue
        value = float(model.epm_round_trip_j_per_m(NOMINAL_PAYLOAD_KG[drone], CRUISE_M_S))
        if not math.isfinite(value):
            skipped[name] = f"no finite E_pm at {NOMINAL_PAYLOAD_KG[drone]} kg and {CRUISE_M_S} m/s"
            continue
        usable.append(name)
    return usable, skipped


def cases(quick: bool = False) -> pd.DataFrame:
    """One case per (drone, model)."""
    rows = []
    for variant in VARIANTS:
        for drone in DRONES:
            for name in atlas_models(drone)[0]:
                rows.append({"case_id": f"{variant}/{drone}/{name}", "variant": variant, "drone": drone,
                             "model": name, "quick": quick})
    return pd.DataFrame(rows)


def task(params: dict) -> list[dict]:
    """E_pm and range of one model on both grids of one drone."""
    drone = params["drone"]
    p = preset(drone)
    spec = as_computed(drone, params["model"], p.drone) if params["variant"] == "computed" else p.drone
    model = get_model(params["model"], spec, p.environment)
    payloads, speeds = grids(drone, bool(params["quick"]))
    if params["model"] == "tseng":
        speeds = speeds[speeds <= TSENG_MAX_SPEED_M_S + 1e-9]
    nominal = NOMINAL_PAYLOAD_KG[drone]
    rows = []
    for curve, xs, pay, spd in (("payload", payloads, payloads, CRUISE_M_S), ("airspeed", speeds, nominal, speeds)):
        e_loaded = np.broadcast_to(model.epm_j_per_m(pay, spd), xs.shape)
        e_empty = np.broadcast_to(model.epm_j_per_m(0.0, spd), xs.shape)
        rng = np.broadcast_to(model.range_m(p.battery, pay, spd), xs.shape)
        for x, el, ee, r in zip(xs, e_loaded, e_empty, rng):
            rows.append({"curve": curve, "x": float(x), "payload_kg": float(x) if curve == "payload" else nominal,
                         "airspeed_m_s": CRUISE_M_S if curve == "payload" else float(x),
                         "epm_loaded_j_per_m": float(el), "epm_empty_j_per_m": float(ee),
                         "epm_j_per_m": 0.5 * float(el + ee), "range_km": float(r) / 1000.0,
                         "usable_battery_j": p.battery.usable_j})
    return rows


def validate(params: dict, rows: list[dict]) -> None:
    """Every point: finite positive E_pm, and eq. (17): range × (E_loaded + E_empty) = usable energy."""
    for r in rows:
        if not (r["epm_j_per_m"] > 0 and math.isfinite(r["epm_j_per_m"])):
            raise ValueError(f"{params['case_id']}: E_pm {r['epm_j_per_m']} at {r['curve']} = {r['x']}")
        energy = r["range_km"] * 1000.0 * (r["epm_loaded_j_per_m"] + r["epm_empty_j_per_m"])
        if abs(energy - r["usable_battery_j"]) > 1e-9 * r["usable_battery_j"]:
            raise ValueError(f"{params['case_id']}: range and E_pm disagree with eq. (17) at {r['curve']} = {r['x']}")


def plot_figures(frame: pd.DataFrame, out_dir: Path) -> list[Path]:
    """One PNG per figure 4–11."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    for variant, (fig_no, (drone, curve, quantity)) in ((v, f) for v in VARIANTS for f in FIGURES.items()):
        sub = frame[(frame["variant"] == variant) & (frame["drone"] == drone) & (frame["curve"] == curve)]
        fig, ax = plt.subplots(figsize=(7, 4.6), constrained_layout=True)
        for name, g in sub.groupby("model", sort=True):
            paper = name in PAPER_MODELS[drone]
            y = g["epm_j_per_m"] if quantity == "epm" else g["range_km"]
            ax.plot(g["x"], y, "-" if paper else "--", lw=2.0 if paper else 1.1, label=name + ("" if paper else " *"))
        size = "small" if drone == SMALL else "large"
        xlabel = "payload [kg]" if curve == "payload" else "airspeed [m/s]"
        ylabel = "E_pm, loaded out / empty back [J/m]" if quantity == "epm" else "range, eq. (17) [km]"
        at = f"at {CRUISE_M_S:g} m/s" if curve == "payload" else f"with {NOMINAL_PAYLOAD_KG[drone]:g} kg"
        note = "" if variant == "stated" else " (as computed)"
        ax.set(xlabel=xlabel, ylabel=ylabel, title=f"Fig. {fig_no}{note}: {size} drone ({drone}), {at}")
        if quantity == "epm" and sub["epm_j_per_m"].max() > 20 * sub["epm_j_per_m"].min():
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=2, title="* not in the paper's figure", title_fontsize=7)
        suffix = "" if variant == "stated" else "_as_computed"
        path = out_dir / f"fig{fig_no:02d}_{quantity}_{curve}_{size}{suffix}.png"
        with open_output(path, binary=True) as fh:
            fig.savefig(fh, dpi=110, format="png")
        plt.close(fig)
        paths.append(path)
    return paths


def _markdown_table(rows: list[dict], columns: list[str]) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        lines.append("| " + " | ".join("" if r[c] is None else str(r[c]) for c in columns) + " |")
    return "\n".join(lines)


def report(frame: pd.DataFrame, skipped: dict, out_dir: Path) -> tuple[Path, list[dict]]:
    """``atlas.md``: our numbers beside the paper's quotes, nominal-point table, skipped models."""
    models_by_drone, computed, batteries = {}, {}, {}
    for drone in DRONES:
        p = preset(drone)
        batteries[drone] = p.battery
        names = PAPER_MODELS[drone] + ("tseng",)
        models_by_drone[drone] = {n: get_model(n, p.drone, p.environment) for n in names}
        computed[drone] = {n: get_model(n, as_computed(drone, n, p.drone), p.environment) for n in names}
    quotes = quote_rows(models_by_drone, batteries, computed)
    nominal = []
    stated = frame[(frame["variant"] == "stated") & (frame["curve"] == "payload")]
    for (drone, name), g in stated.groupby(["drone", "model"]):
        top = g.iloc[-1]
        bottom = g.iloc[0]
        nominal.append({"drone": drone, "model": name, "paper model": "yes" if name in PAPER_MODELS[drone] else "",
                        "E_pm 0 kg": f"{bottom['epm_j_per_m']:.2f}", "E_pm nominal": f"{top['epm_j_per_m']:.2f}",
                        "range 0 kg [km]": f"{bottom['range_km']:.3f}", "range nominal [km]": f"{top['range_km']:.3f}"})
    text = [
        "# Energy-model atlas (Zhang et al. 2020, Figs 4-11)",
        "",
        "Common setting of Zhang et al. (2020) Tables C.1-C.2 (presets `zhang-small`, `zhang-large`); E_pm is the",
        "mean of the loaded and the empty E_pm (empty return), range by eq. (17). Payload figures at 10 m/s;",
        "airspeed figures at 0.5 kg (small) and 7 kg (large). The paper's LD, RH, R2, R3, LR are `ld`, `rh`,",
        "`r2`, `r3`, `tseng`. Ratio = ours / paper (midpoints for ranges of values). `ours`: Tables C.1-C.2",
        "as stated (the presets, and the figures here). `ours*`: the parameters the paper's curves were",
        "computed with, as found in docs/energy-fidelity.md: the large drone's rotor disc of 0.14644 m2",
        "(a 17-inch rotor, implied by Table C.2's kappa2 and kappa3; the table states 0.027 m2) and",
        "kappa = 1.15 in R3 (Kirschstein's value; Table C.2 states 1).",
        "",
        "## Our numbers beside the paper's",
        "",
        _markdown_table(quotes, ["figure", "drone", "model", "quantity", "paper", "ours", "ratio", "ours*", "ratio*"]),
        "",
        "## Every model at 10 m/s",
        "",
        _markdown_table(nominal, ["drone", "model", "paper model", "E_pm 0 kg", "E_pm nominal",
                                  "range 0 kg [km]", "range nominal [km]"]),
        "",
        "## Models not drawn",
        "",
    ]
    text += [f"- `{name}` on {drone}: {why}" for drone, reasons in skipped.items() for name, why in reasons.items()]
    path = out_dir / "atlas.md"
    write_text_atomic(path, "\n".join(text) + "\n")
    return path, quotes


def run(out_dir, quick: bool = False, workers: int = 1, executor: str = "local", scheduler: str | None = None,
        progress: bool = True, **kw) -> dict:
    """Compute the atlas, draw Figs 4–11 and write the comparison table.

    Returns
    -------
    dict
        ``csv``, ``report``, ``figures`` (paths), ``cases``, ``quotes_compared`` and, as
        "k/n", the quotes with a ratio in [0.9, 1.1]: ``small_within_10_percent``,
        ``large_within_10_percent`` (as stated) and ``as_computed_within_10_percent`` (``ours*``).
    """
    if kw:
        raise InputError(f"energy-atlas: unknown option(s) {', '.join(sorted(kw))}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = cases(quick)
    frame = run_sweep(table, task, out_dir / "atlas.csv", validate=validate, workers=workers, executor=executor,
                      scheduler=scheduler, progress=progress, desc="energy-atlas")
    figures = plot_figures(frame, out_dir)
    skipped = {d: atlas_models(d)[1] for d in DRONES}
    md, quotes = report(frame, skipped, out_dir)
    ratios = {d: [q["ratio"] for q in quotes if q["ratio"] is not None and q["drone"] == d] for d in DRONES}
    computed_ratios = [q["ratio*"] for q in quotes if q["ratio*"] is not None]
    return {"csv": str(out_dir / "atlas.csv"), "report": str(md), "figures": [str(p) for p in figures],
            "cases": len(table), "quotes_compared": sum(map(len, ratios.values())),
            "small_within_10_percent": f"{sum(0.9 <= r <= 1.1 for r in ratios[SMALL])}/{len(ratios[SMALL])}",
            "large_within_10_percent": f"{sum(0.9 <= r <= 1.1 for r in ratios[LARGE])}/{len(ratios[LARGE])}",
            "as_computed_within_10_percent": f"{sum(0.9 <= r <= 1.1 for r in computed_ratios)}/{len(computed_ratios)}"}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/energy-atlas", argv)


if __name__ == "__main__":
    raise SystemExit(main())
