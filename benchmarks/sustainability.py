"""Figliozzi (2018), *Modeling the Sustainability of Small UAV Technologies*: the tables, recomputed.

Every number comes from :mod:`energy.sustainability` (written from the
report); the paper's printed values are beside ours, with the ratio.  One
case per table:

* ``table3`` — MD4-3000 and diesel-van energy per km, empty-weight fractions;
* ``rho1`` — §6.2 ρ₁ and its decomposition; §7.3 ρ₁ against electric vehicles;
* ``table5`` — one-to-one ratios (emission rows with the factor as printed, and ours in consistent units);
* ``breakeven`` — Tables 4, 6 and 7 (customers n* at which a ground tour beats one-to-one UAV trips);
* ``table8``, ``table9`` — vehicle-phase CO₂e and per delivery;
* ``cpfh`` — Tables 1–2, cost per flying hour;
* ``models`` — the MD4-3000's energy per km from our ``ld`` energy model with η_r = 0.73
  (Figliozzi's eq. 5 through :mod:`energy`, preset ``md4-3000``), and ρ₁ with it.  The preset has
  no rotor or drag data, so the component models are not run on it.

Outputs: ``sustainability.csv`` and ``sustainability.md``.  Where the paper
cannot be reproduced from its inputs, ``docs/sustainability.md`` explains it.
Run ``truckdrone benchmark sustainability`` or ``python -m truckdrone.benchmarks.sustainability``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.energy.sustainability import (DIESEL_VAN, DIESEL_VAN_PHASE, E_TRICYCLE, E_TRUCK, E_VAN, FIGLIOZZI_FACTORS,
                                   FIGLIOZZI_FACTORS_AS_PRINTED, MD4_3000, TABLE4_SCENARIOS, TABLE9_RANGE_KM,
                                   TABLE9_UTILIZATION, TRICYCLE_PHASE, CPFHAssumptions, breakeven_table,
                                   cost_per_flying_hour, kg_co2e_per_km, one_to_one, per_delivery,
                                   uav_vehicle_phase, uav_wh_per_km_from_model)

TABLES = ("table3", "rho1", "table5", "breakeven", "table8", "table9", "cpfh", "models")

# Published values (Figliozzi 2018); the tests in tests/energy/test_sustainability_paper.py check them with tolerances.
TABLE4 = [[1340, 362, 173], [785, 224, 113], [413, 131, 72], [219, 83, 50], [127, 58, 37]]
TABLE6 = [[214, 26], [137, 20], [85, 15], [58, 12], [42, 10]]
TABLE7 = [2.1, 1.9, 1.7, 1.6, 1.5]
TABLE1 = {"drone": 5.57, "battery": 4.06, "energy": 0.15, "staff": 5.21, "total": 14.98}
TABLE2 = {"drone": 5.57, "battery": 4.06, "energy": 0.15, "staff": 57.87, "total": 67.64}
MODELS = ("ld",)


def _row(quantity: str, paper, ours: float, unit: str = "") -> dict:
    ratio = ours / paper if paper not in (None, 0) and math.isfinite(ours) else math.nan
    return {"quantity": quantity, "unit": unit, "paper": math.nan if paper is None else float(paper),
            "ours": float(ours), "ratio": ratio}


def _table3() -> list[dict]:
    return [_row("MD4-3000 energy", 21.6, MD4_3000.wh_per_km, "Wh/km"),
            _row("diesel van energy", 1016, DIESEL_VAN.energy_wh_per_km, "Wh/km"),
            _row("MD4-3000 empty-weight fraction c_m", 0.67, MD4_3000.empty_weight_fraction),
            _row("diesel van empty-weight fraction c_m", 0.53, DIESEL_VAN.empty_weight_fraction)]


def _rho1() -> list[dict]:
    r = one_to_one(MD4_3000, DIESEL_VAN)
    rows = [_row("rho_1 van / UAV (§6.2)", 47, r.rho_energy), _row("mass term 2/(1+c_m)", 1.2, r.mass_term),
            _row("energy term", 39, r.energy_term)]
    for vehicle, paper in ((E_TRUCK, 35), (E_VAN, 9.5), (E_TRICYCLE, 1.4)):
        rows.append(_row(f"rho_1 {vehicle.name} / UAV (§7.3)", paper, one_to_one(MD4_3000, vehicle).rho_energy))
    return rows


def _table5() -> list[dict]:
    consistent = one_to_one(MD4_3000, DIESEL_VAN).ratios
    printed = one_to_one(MD4_3000, DIESEL_VAN, FIGLIOZZI_FACTORS_AS_PRINTED).ratios
    paper = {"energy_per_km": 47, "emissions_per_wh": 22.5, "emissions_per_km": 1056, "payload": 378,
             "energy_per_km_kg": 0.12, "emissions_per_km_kg": 2.8}
    rows = [_row(f"{k} (factor as printed)", paper[k], printed[k]) for k in paper]
    rows += [_row(f"{k} (consistent units)", None, consistent[k]) for k in ("emissions_per_wh", "emissions_per_km",
                                                                             "emissions_per_km_kg")]
    return rows


def _breakeven() -> list[dict]:
    d_bar, area = (np.array(v) for v in zip(*TABLE4_SCENARIOS))
    rows = []
    columns = [("Table 4 diesel van, UAV 10.8 Wh/km", DIESEL_VAN.energy_wh_per_km / 10.8, [r[0] for r in TABLE4]),
               ("Table 4 diesel van, UAV 21.6 Wh/km", DIESEL_VAN.energy_wh_per_km / 21.6, [r[1] for r in TABLE4]),
               ("Table 4 diesel van, UAV 32.4 Wh/km", DIESEL_VAN.energy_wh_per_km / 32.4, [r[2] for r in TABLE4]),
               ("Table 6 e-truck", E_TRUCK.energy_wh_per_km / MD4_3000.wh_per_km, [r[0] for r in TABLE6]),
               ("Table 6 e-van", E_VAN.energy_wh_per_km / MD4_3000.wh_per_km, [r[1] for r in TABLE6]),
               ("Table 7 e-tricycle", E_TRICYCLE.energy_wh_per_km / MD4_3000.wh_per_km, TABLE7)]
    for label, rho, paper in columns:
        ours = breakeven_table([rho], d_bar, area)[:, 0]
        for (d, a), p, o in zip(TABLE4_SCENARIOS, paper, ours):
            rows.append(_row(f"{label}: n* at d = {d:g} km, A = {a:g} km2", p, o, "customers"))
    return rows


def _table8() -> list[dict]:
    p = uav_vehicle_phase(MD4_3000)
    return [_row("UAV battery phase", 435, p.battery_kg_co2e, "kg CO2e"),
            _row("UAV vehicle phase", 56, p.vehicle_kg_co2e, "kg CO2e"),
            _row("UAV per kg tare", 48.6, p.kg_co2e_per_kg_tare, "kg CO2e/kg"),
            _row("UAV per kg payload", 69.2, p.kg_co2e_per_kg_payload, "kg CO2e/kg"),
            _row("van per kg tare", 4.6, DIESEL_VAN_PHASE.kg_co2e_per_kg_tare, "kg CO2e/kg"),
            _row("van per kg payload", 5.3, DIESEL_VAN_PHASE.kg_co2e_per_kg_payload, "kg CO2e/kg"),
            _row("tricycle per kg payload", 2.6, TRICYCLE_PHASE.kg_co2e_per_kg_payload, "kg CO2e/kg")]


def _table9() -> list[dict]:
    rows = []
    phases = {"md4-3000": uav_vehicle_phase(MD4_3000), "e-tricycle": TRICYCLE_PHASE, "diesel-van": DIESEL_VAN_PHASE}
    energy = {"md4-3000": MD4_3000.wh_per_km, "e-tricycle": E_TRICYCLE.energy_wh_per_km,
              "diesel-van": DIESEL_VAN.energy_wh_per_km}
    paper = {"md4-3000": (0.16, 13.0, 52), "e-tricycle": (0.02, 1.2, 2.5), "diesel-van": (0.03, 0.002, 0.0)}
    for name, phase in phases.items():
        factors = FIGLIOZZI_FACTORS_AS_PRINTED if name == "diesel-van" else FIGLIOZZI_FACTORS
        per_km = float(kg_co2e_per_km(energy[name], factors.kg_co2e_per_kwh(
            "diesel" if name == "diesel-van" else "electric")))
        d = per_delivery(phase, TABLE9_UTILIZATION[name], per_km, TABLE9_RANGE_KM[name])
        rows += [_row(f"{name} CO2e per delivery", paper[name][0], d.kg_co2e_per_delivery, "kg"),
                 _row(f"{name} equivalent distance", paper[name][1], d.equivalent_km, "km"),
                 _row(f"{name} share of range", paper[name][2] or None, d.equivalent_percent_of_range, "%")]
    return rows


def _cpfh() -> list[dict]:
    rows = []
    for label, per_staff, paper in (("Table 1", 10, TABLE1), ("Table 2", 0.9, TABLE2)):
        c = cost_per_flying_hour(CPFHAssumptions(uavs_per_staff=per_staff))
        for item, value in {**c.items, "total": c.total_usd_per_hour}.items():
            rows.append(_row(f"{label} ({per_staff:g} UAVs per staff) {item}", paper.get(item), value, "USD/h"))
    return rows


def _models() -> list[dict]:
    p = preset("md4-3000")
    rows = []
    for name in MODELS:
        model = get_model(name, p.drone, p.environment, recharging_efficiency=0.73)
        wh = uav_wh_per_km_from_model(model)
        rows.append(_row(f"MD4-3000 energy under {name} (charger side, eta_r = 0.73)",
                         21.6 if name == "ld" else None, wh, "Wh/km"))
        rows.append(_row(f"rho_1 van / UAV under {name}", 47 if name == "ld" else None,
                         DIESEL_VAN.energy_wh_per_km / wh))
    return rows


_TASKS = {"table3": _table3, "rho1": _rho1, "table5": _table5, "breakeven": _breakeven, "table8": _table8,
          "table9": _table9, "cpfh": _cpfh, "models": _models}


def task(params: dict) -> list[dict]:
    """The rows of one table."""
    return _TASKS[params["table"]]()


def validate(params: dict, rows: list[dict]) -> None:
    """Every value finite and non-negative; the ratio consistent with the two values."""
    for r in rows:
        if not (math.isfinite(r["ours"]) and r["ours"] >= 0):
            raise ValueError(f"{params['table']}: {r['quantity']} = {r['ours']}")
        if math.isfinite(r["ratio"]) and abs(r["ratio"] * r["paper"] - r["ours"]) > 1e-9 * max(1.0, abs(r["ours"])):
            raise ValueError(f"{params['table']}: ratio of {r['quantity']} inconsistent")


def run(out_dir, quick: bool = False, workers: int = 1, executor: str = "local", scheduler: str | None = None,
        progress: bool = True, **kw) -> dict:
    """Recompute every table; ``quick`` changes nothing (the whole benchmark takes a second)."""
    if kw:
        raise InputError(f"sustainability: unknown option(s) {', '.join(sorted(kw))}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame({"case_id": list(TABLES), "table": list(TABLES)})
    frame = run_sweep(table, task, out_dir / "sustainability.csv", validate=validate, workers=workers,
                      executor=executor, scheduler=scheduler, progress=progress, desc="sustainability")
    lines = ["# Figliozzi (2018) recomputed", "", "ratio = ours / paper; blank paper: a value the report does not print.",
             ""]
    for name, g in frame.groupby("table", sort=False):
        lines += [f"## {name}", "", "| quantity | unit | paper | ours | ratio |", "|---|---|---|---|---|"]
        for _, r in g.iterrows():
            paper = "" if pd.isna(r["paper"]) else f"{r['paper']:.4g}"
            ratio = "" if pd.isna(r["ratio"]) else f"{r['ratio']:.3f}"
            unit = "" if pd.isna(r["unit"]) else r["unit"]
            lines.append(f"| {r['quantity']} | {unit} | {paper} | {r['ours']:.4g} | {ratio} |")
        lines.append("")
    md = out_dir / "sustainability.md"
    write_text_atomic(md, "\n".join(lines))
    compared = frame["ratio"].dropna()
    return {"csv": str(out_dir / "sustainability.csv"), "report": str(md), "values": len(frame),
            "compared": len(compared), "within_1_percent": int(((compared - 1).abs() <= 0.01).sum()),
            "within_10_percent": int(((compared - 1).abs() <= 0.10).sum())}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/sustainability", argv)


if __name__ == "__main__":
    raise SystemExit(main())
