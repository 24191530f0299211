"""Sortie feasibility checks per second for ``r3`` and ``mfstsp-nonlinear``.

A realistic mix: 100 customers scattered over a square, each with a parcel; a
sortie i → j₁ → j₂ → k launches at i with both parcels, delivers at j₁ and j₂
(60 s on the ground each) and hovers 0–120 s at k before landing — three legs
of take-off, cruise and landing, twelve segments.  The batch of sorties is one
:class:`~energy.profile.FlightProfile`; the benchmark times
``model.is_feasible(profile, battery)`` and ``model.max_duration_s(profile,
battery)`` on it, directly and through :class:`energy.cache.CachedModel`.

Run ``truckdrone benchmark energy-checks [--quick] [--out DIR]``: checks per CPU-second
(numpy uses one core here) in ``energy_checks.csv`` and ``energy_checks.md``;
:func:`measure` returns the figures.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.energy import get_model, preset
from truckdrone.energy.cache import CachedModel
from truckdrone.energy.profile import FlightProfile, SegmentKind
from truckdrone.instances.atomic import open_output, write_text_atomic

CASES = (("r3", "zhang-small", 3_000.0), ("mfstsp-nonlinear", "matternet-m2", 6_000.0))
"""(model, drone preset, side of the square service area [m]) of each case."""

N_CUSTOMERS = 100
SERVICE_S = 60.0
MAX_HOVER_S = 120.0


def sortie_batch(drone, n_sorties: int, side_m: float, seed: int = 0) -> FlightProfile:
    """A batch of ``n_sorties`` three-leg sorties i → j₁ → j₂ → k for ``drone``.

    Customers lie uniformly in a ``side_m`` × ``side_m`` square; parcels weigh
    between 5 % and 50 % of the drone's payload capacity (its nominal payload
    when the capacity is unbounded), rounded to 10 g as a parcel catalogue is.
    """
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, side_m, size=(N_CUSTOMERS, 2))
    cap = drone.max_payload_kg if np.isfinite(drone.max_payload_kg) else drone.payload_kg
    parcels = np.round(rng.uniform(0.05, 0.5, N_CUSTOMERS) * cap, 2)
    stops = np.stack([rng.choice(N_CUSTOMERS, size=4, replace=False) for _ in range(min(n_sorties, 4096))])
    stops = stops[rng.integers(0, len(stops), n_sorties)]
    legs = np.linalg.norm(xy[stops[:, 1:]] - xy[stops[:, :-1]], axis=-1)          # (n, 3)
    p1, p2 = parcels[stops[:, 1]], parcels[stops[:, 2]]
    on_board = np.stack([p1 + p2, p2, np.zeros(n_sorties)], axis=1)              # (n, 3)
    hover_s = rng.uniform(0.0, MAX_HOVER_S, n_sorties)

    alt, up, down, v = drone.cruise_altitude_m, drone.takeoff_speed_m_s, drone.landing_speed_m_s, drone.cruise_speed_m_s
    kinds, durations, ground, vertical, payload = [], [], [], [], []

    def add(kind, duration, gs, vs, load):
        kinds.append(np.full(n_sorties, int(kind), np.int8))
        durations.append(np.broadcast_to(duration, (n_sorties,)))
        ground.append(np.full(n_sorties, gs))
        vertical.append(np.full(n_sorties, vs))
        payload.append(np.broadcast_to(load, (n_sorties,)))

    for leg in range(3):
        add(SegmentKind.CLIMB, alt / up, 0.0, up, on_board[:, leg])
        add(SegmentKind.CRUISE, legs[:, leg] / v, v, 0.0, on_board[:, leg])
        if leg == 2:
            add(SegmentKind.HOVER, hover_s, 0.0, 0.0, on_board[:, leg])
        add(SegmentKind.DESCENT, alt / down, 0.0, -down, on_board[:, leg])
        if leg < 2:
            add(SegmentKind.SERVICE, SERVICE_S, 0.0, 0.0, 0.0)
    return FlightProfile(kind=np.stack(kinds, 1), duration_s=np.stack(durations, 1).astype(float),
                         ground_speed_m_s=np.stack(ground, 1), vertical_speed_m_s=np.stack(vertical, 1),
                         payload_kg=np.stack(payload, 1).astype(float))


def _rate(fn, n: int, repeats: int) -> float:
    """Best-of-``repeats`` checks per CPU-second of this process (``n`` checks per call of ``fn``).

    numpy runs these loops on one thread, so CPU time is the time of one core;
    unlike wall time it does not count the time other processes hold the core.
    """
    fn()
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return n / max(best, 1e-9)


def measure(quick: bool = False) -> dict:
    """Time feasibility checks for every case of :data:`CASES`.

    Returns
    -------
    dict
        ``{"n_sorties", "segments_per_sortie", "cases": [{"model", "drone",
        "feasible_share", "same_answers", "max_abs_diff_w", "distinct_states",
        "direct_checks_per_s", "cached_checks_per_s", "cached_max_duration_per_s"}]}``.
        The direct model is timed, and compared with the cached one, on the
        first tenth of the sorties.
    """
    n = 100_000 if quick else 1_000_000
    repeats = 2 if quick else 3
    cases = []
    for model_name, preset_name, side in CASES:
        p = preset(preset_name)
        model = get_model(model_name, p.drone, p.environment)
        cached = CachedModel(model)
        batch = sortie_batch(p.drone, n, side)
        small = FlightProfile(**{k: getattr(batch, k)[: n // 10] for k in FlightProfile.__dataclass_fields__})
        direct_ok = model.is_feasible(small, p.battery)
        cached_ok = cached.is_feasible(small, p.battery)
        diff = np.max(np.abs(model.segment_power_w(small) - cached.segment_power_w(small)))
        cases.append({
            "model": model_name,
            "drone": preset_name,
            "feasible_share": float(np.mean(cached.is_feasible(batch, p.battery))),
            "same_answers": bool(np.array_equal(direct_ok, cached_ok)),
            "max_abs_diff_w": float(diff),
            "distinct_states": len(cached._memo),
            "direct_checks_per_s": _rate(lambda: model.is_feasible(small, p.battery), n // 10, repeats),
            "cached_checks_per_s": _rate(lambda: cached.is_feasible(batch, p.battery), n, repeats),
            "cached_max_duration_per_s": _rate(lambda: cached.max_duration_s(batch, p.battery), n, repeats),
        })
    return {"n_sorties": n, "segments_per_sortie": int(batch.kind.shape[-1]), "cases": cases}


def run(out_dir="benchmarks/out/energy-checks", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None) -> dict:
    """Measure (:func:`measure`), write ``energy_checks.csv`` and ``energy_checks.md``; returns the summary.

    One process whatever ``workers``, ``executor`` and ``scheduler`` say:
    the figures are rates of one core.
    """
    result = measure(quick)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    frame = pd.DataFrame(result["cases"])
    with open_output(out / "energy_checks.csv", newline="") as fh:
        frame.to_csv(fh, index=False)
    lines = ["# Sortie feasibility checks per CPU-second",
             "",
             f"{result['n_sorties']:,} sorties i → j1 → j2 → k, {result['segments_per_sortie']} segments each, one core.",
             "",
             "| model | drone | feasible | direct checks/s | cached checks/s | cached max_duration/s | states | max abs dP [W] | same answers |",
             "|---|---|---|---|---|---|---|---|---|"]
    for c in result["cases"]:
        lines.append(f"| {c['model']} | {c['drone']} | {c['feasible_share']:.0%} | {c['direct_checks_per_s']:,.0f} | "
                     f"{c['cached_checks_per_s']:,.0f} | {c['cached_max_duration_per_s']:,.0f} | {c['distinct_states']} | "
                     f"{c['max_abs_diff_w']:.1e} | {c['same_answers']} |")
    write_text_atomic(out / "energy_checks.md", "\n".join(lines) + "\n")
    summary = {"csv": str(out / "energy_checks.csv"), "report": str(out / "energy_checks.md"),
               "n_sorties": result["n_sorties"]}
    for c in result["cases"]:
        summary[f"{c['model']}_cached_checks_per_s"] = round(c["cached_checks_per_s"])
    return summary


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/energy-checks", argv)


if __name__ == "__main__":
    sys.exit(main())
