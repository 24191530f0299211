"""Speed and accuracy of the SoC-aware battery, and the Baek et al. (2018) reproduction by pack variant.

Run ``truckdrone benchmark battery-speed [--quick]``.  Writes ``battery_speed.md`` (and prints on stderr),
in order:

1. calls/s of the fast integrator (one task profile per call, and batched),
   of the dt = 1 s reference, and of the table look-up;
2. accuracy of the fast integrator against the reference over random task
   profiles (SoC difference in points, cut-off time difference in s);
3. build time of the table T[w, d, v, SoC] on the paper's grid (4 × 10 × 11 × 10)
   and look-up error against direct simulation at off-grid SoC;
4. for each pack variant of docs/battery.md §4, the Set A / Set B ranks of the
   paper's orders over all 720 orders and Table 3 battery-aware against energy
   summing (docs/battery.md quotes this output).
"""

from __future__ import annotations

import contextlib
import io
import sys
import time
from pathlib import Path

import numpy as np

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.energy import get_model, preset
from truckdrone.energy.lipo import LipoBattery, baek2018_pack
from truckdrone.energy.specs import Battery
from truckdrone.energy.task_table import PAPER_SPEEDS_M_S, SocTable, task_profile
from truckdrone.energy.tasks import TaskPlanner, heaviest_longest_first
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.instances.tasks_csv import EXAMPLES, read_tasks_csv


def _rate(fn, min_time_s: float = 0.5) -> float:
    """Calls per second of ``fn()``, timed over at least ``min_time_s``."""
    fn()
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < min_time_s:
        fn()
        n += 1
    return n / (time.perf_counter() - start)


def random_tasks(model, n: int, seed: int = 0):
    """Random task profiles (payload 0–0.4 kg, 100–1000 m, 3–11 m/s) and starting SoCs."""
    rng = np.random.default_rng(seed)
    w, d, v = rng.uniform(0, 0.4, n), rng.uniform(100, 1000, n), rng.uniform(3, 11, n)
    v = np.minimum(v, 0.98 * model.max_airspeed_m_s(w))
    powers, durations = task_profile(model, w, d, v)
    return powers, durations, rng.uniform(0.15, 1.0, n)


def speed_report(model, quick: bool) -> None:
    fast, ref = LipoBattery(scheme="fast"), LipoBattery(scheme="reference")
    powers, durations, soc = random_tasks(model, 200 if quick else 1000)
    one_p, one_d = powers[0], durations[0]
    print("## 1. Speed")
    print(f"fast integrator, one task per call      : {_rate(lambda: fast.discharge(one_p, one_d)):10.0f} calls/s")
    batch = _rate(lambda: fast.discharge(powers, durations, soc=soc), 1.0) * len(soc)
    print(f"fast integrator, {len(soc)} tasks per call : {batch:10.0f} tasks/s")
    print(f"reference (dt = 1 s), one task per call : {_rate(lambda: ref.discharge(one_p, one_d)):10.0f} calls/s")

    print("\n## 2. Fast against reference (dt = 1 s)")
    f = fast.discharge(powers, durations, soc=soc)
    r = ref.discharge(powers, durations, soc=soc)
    both = f.feasible & r.feasible
    diff = np.abs(f.soc[both] - r.soc[both]) * 100
    cut = ~f.feasible & ~r.feasible
    print(f"profiles: {len(soc)}, feasible in both: {both.sum()}, infeasible in both: {cut.sum()}, "
          f"disagreeing: {(f.feasible != r.feasible).sum()}")
    print(f"SoC difference [points]: max {diff.max():.4f}, mean {diff.mean():.4f}")
    if cut.any():
        dt = np.abs(f.cutoff_time_s[cut] - r.cutoff_time_s[cut])
        print(f"cut-off time difference [s]: max {dt.max():.2f}, mean {dt.mean():.2f}")


def table_report(model) -> None:
    print("\n## 3. Table T[w, d, v, SoC]")
    battery = LipoBattery()
    payloads, distances = np.arange(0.1, 0.41, 0.1), np.arange(100.0, 1001.0, 100.0)
    start = time.perf_counter()
    table = SocTable.build(model, battery, payloads, distances, PAPER_SPEEDS_M_S, np.linspace(0.1, 1.0, 10))
    print(f"paper's grid 4 x 10 x 11 x 10 = 4400 runs: {time.perf_counter() - start:.2f} s "
          f"(the paper: about 10 minutes)")
    start = time.perf_counter()
    fine = SocTable.build(model, battery, payloads, distances, PAPER_SPEEDS_M_S, np.linspace(0.0, 1.0, 101))
    print(f"4 x 10 x 11 x 101 = 44 440 runs: {time.perf_counter() - start:.2f} s")
    rng = np.random.default_rng(1)
    w, d, s = rng.choice(payloads, 300), rng.choice(distances, 300), rng.uniform(0.3, 1.0, 300)
    print(f"look-up, one task: {_rate(lambda: fine.lookup(w[0], d[0], s[0])):10.0f} calls/s; "
          f"300 per call: {_rate(lambda: fine.lookup(w, d, s)) * 300:10.0f} look-ups/s")
    powers, durations = task_profile(model, w[:, None], d[:, None], PAPER_SPEEDS_M_S[None, :])
    flyable = np.isfinite(powers).all(axis=-1)
    run = battery.discharge(np.where(flyable[..., None], powers, 0.0), durations, soc=s[:, None])
    direct = np.where(run.feasible & flyable, s[:, None] - run.soc, np.inf)
    for name, tab in (("10-level SoC grid", table), ("101-level SoC grid", fine)):
        looked = tab.lookup(w, d, s)
        ok = np.isfinite(looked) & np.isfinite(direct)
        err = np.abs(looked[ok] - direct[ok]) * 100
        print(f"{name}: ΔSoC error vs direct [points]: max {err.max():.4f}, mean {err.mean():.4f}")


VARIANTS = [
    ("paper's 5 Ah, CRM R", dict(capacity_ah=5.0, r_scale=1.0, peukert_exponent=1.0)),
    ("5 Ah, CRM R, Peukert 1.05", dict(capacity_ah=5.0, r_scale=1.0, peukert_exponent=1.05)),
    ("5 Ah, R x 0.3", dict(capacity_ah=5.0, peukert_exponent=1.0)),
    ("2.583 Ah, CRM R (r_scale 1)", dict(r_scale=1.0, peukert_exponent=1.0)),
    ("2.583 Ah, R x 0.3", dict(peukert_exponent=1.0)),
    ("2.583 Ah, R x 0.3, Peukert 1.05 (default)", dict()),
]


def reproduction_report(model, ideal) -> None:
    print("\n## 4. Baek et al. (2018) §5.2 by pack variant (paper's procedure, 1-11 m/s, 201 SoC levels)")
    sets = {k: read_tasks_csv(EXAMPLES / f) for k, f in
            (("A", "baek_set_a.csv"), ("B", "baek_set_b.csv"), ("3", "baek_table3.csv"))}
    table3 = sets["3"]
    hlf = "".join(table3[i].name for i in heaviest_longest_first(table3))
    traditional = TaskPlanner(model, ideal, table3, speed_rule="energy").fly(hlf)
    print(f"Table 3 order {hlf}; energy summing leaves {traditional.final_soc * 100:.2f} % "
          f"(capacity {ideal.capacity_j / 3600 / 11.1:.3f} Ah at 11.1 V)")
    header = ("| pack | Set A best (SoC %) | rank FEBDCA | rank mirror | best - worst [pt] | failing orders "
              "| Set B best | rank DBCAEF | rank mirror | Table 3 battery-aware | Table 3 energy summing |")
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for label, kw in VARIANTS:
        battery = LipoBattery(baek2018_pack(**kw))
        row = [label]
        for key, paper in (("A", "FEBDCA"), ("B", "DBCAEF")):
            p = TaskPlanner(model, battery, sets[key], soc_grid=np.linspace(0, 1, 201))
            orders, completed, soc = p.rank_orders()
            best = "".join(p.tasks[i].name for i in orders[0])
            cells = [f"{best} ({soc[0] * 100:.2f})", str(p.rank_of(paper, orders)),
                     str(p.rank_of(paper[::-1], orders))]
            if key == "A":
                full = completed == 6
                spread = (soc[full].max() - soc[full].min()) * 100 if full.any() else float("nan")
                cells += [f"{spread:.3f}", str(int((~full).sum()))]
            row += cells
        flown = TaskPlanner(model, battery, table3).fly(hlf)
        row.append(f"fails in {flown.exhausted_during} (SoC {flown.runs[-1].soc_before * 100:.1f} % before it)"
                   if flown.exhausted else f"{flown.final_soc * 100:.2f} %")
        summed = Battery(capacity_j=battery.pack.nominal_energy_j)
        row.append(f"{TaskPlanner(model, summed, table3, speed_rule='energy').fly(hlf).final_soc * 100:.2f} %")
        print("| " + " | ".join(row) + " |")


class _Tee(io.TextIOBase):
    """Text written to the report and echoed on stderr as progress."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def write(self, text: str) -> int:
        self.parts.append(text)
        sys.stderr.write(text)
        return len(text)


def run(out_dir="benchmarks/out/battery-speed", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None) -> dict:
    """Measure and write ``battery_speed.md`` into ``out_dir``; returns the summary.

    One process whatever ``workers``, ``executor`` and ``scheduler`` say:
    the figures are rates of this process.
    """
    p = preset("ar-drone-2")
    model = get_model("baek", p.drone, p.environment)
    tee = _Tee()
    with contextlib.redirect_stdout(tee):
        speed_report(model, quick)
        table_report(model)
        if not quick:
            reproduction_report(model, p.battery)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "battery_speed.md", "# Battery: speed and accuracy\n\n" + "".join(tee.parts))
    return {"report": str(out / "battery_speed.md"), "quick": quick}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/battery-speed", argv)


if __name__ == "__main__":
    sys.exit(main())
