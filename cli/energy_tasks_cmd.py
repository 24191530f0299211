"""``truckdrone energy tasks``: a set of delivery tasks on one battery (Baek et al. 2018).

Reads ``task, payload_g, distance_m`` rows, flies them in the given, best or
worst order on an ideal (energy-counting) or SoC-aware (LiPo equivalent
circuit) battery, choosing each task's speed greedily, and prints per task the
speed, energy and SoC before/after (``docs/cli.md`` §"energy").
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.cli.model_args import build_model
from truckdrone.energy.errors import InputError, SpecError
from truckdrone.energy.lipo import LipoBattery, baek2018_pack
from truckdrone.energy.specs import Battery
from truckdrone.energy.tasks import TaskPlanner
from truckdrone.instances.tasks_csv import read_tasks_csv

CELL_NOMINAL_V = 3.7
"""Nominal LiPo cell voltage [V], converting the preset's energy [J] to a capacity [Ah]."""


def add_tasks_parser(esub) -> None:
    """Register ``energy tasks`` on the ``energy`` sub-parsers ``esub``."""
    q = esub.add_parser("tasks", help="a task set on one battery: speeds, SoC and order (Baek et al. 2018)")
    q.add_argument("--drone", required=True, help="preset name (truckdrone energy drones), e.g. ar-drone-2")
    q.add_argument("--battery", choices=("ideal", "soc-aware"), default="soc-aware",
                   help="ideal: energy counting; soc-aware: LiPo equivalent circuit (default)")
    q.add_argument("--tasks", required=True, metavar="FILE.csv", help="columns task, payload_g, distance_m")
    q.add_argument("--order", default="given",
                   help="given, best, worst, or task names separated by commas (default given)")
    q.add_argument("--model", default="baek", help="energy model (default baek)")
    q.add_argument("--speed-rule", choices=("battery", "energy"), default=None,
                   help="least SoC drop (default for soc-aware) or least energy (default for ideal)")
    q.add_argument("--min-speed", type=float, default=1.0, help="slowest candidate speed [m/s] (default 1)")
    q.add_argument("--max-speed", type=float, default=11.0, help="fastest candidate speed [m/s] (default 11)")
    q.add_argument("--speed-step", type=float, default=1.0, help="speed grid step [m/s] (default 1, the paper's)")
    q.add_argument("--initial-soc", type=float, default=1.0, help="SoC before the first task (default 1)")
    q.add_argument("--capacity-ah", type=float, default=None,
                   help="pack capacity [Ah] (default: the preset's energy at 3.7 V per cell)")
    q.add_argument("--cells", type=int, default=3, help="LiPo cells in series (default 3)")
    q.add_argument("--peukert", type=float, default=1.05, help="soc-aware: Peukert exponent (default 1.05)")
    q.add_argument("--r-scale", type=float, default=0.3, help="soc-aware: resistance scale (default 0.3)")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_tasks)


def _speeds(args) -> np.ndarray:
    if not (args.min_speed > 0 and args.max_speed >= args.min_speed and args.speed_step > 0):
        raise SpecError("speed", "need 0 < --min-speed <= --max-speed and --speed-step > 0")
    count = math.floor((args.max_speed - args.min_speed) / args.speed_step) + 1
    if count > MAX_SPEEDS:
        raise SpecError("speed-step", f"{args.speed_step} m/s gives {count:.3g} speeds from {args.min_speed} to "
                        f"{args.max_speed} m/s; at most {MAX_SPEEDS} (each is flown for every task)")
    return np.arange(args.min_speed, args.max_speed + 1e-9, args.speed_step)


MAX_SPEEDS = 1000
"""Most speeds on the grid of ``--min-speed``, ``--max-speed`` and ``--speed-step`` (the paper's has 11)."""


def _battery(args, preset_battery: Battery):
    if args.cells < 1:
        raise SpecError("cells", f"must be a positive integer, got {args.cells}")
    nominal_v = args.cells * CELL_NOMINAL_V
    capacity_ah = args.capacity_ah
    if capacity_ah is None:
        capacity_ah = preset_battery.capacity_j / (nominal_v * 3600.0)
    if not capacity_ah > 0:
        raise SpecError("capacity_ah", f"must be positive, got {capacity_ah}")
    if args.battery == "ideal":
        if args.capacity_ah is None:
            return preset_battery
        return Battery(capacity_j=nominal_v * capacity_ah * 3600.0)
    pack = baek2018_pack(capacity_ah=capacity_ah, peukert_exponent=args.peukert, r_scale=args.r_scale)
    return LipoBattery(pack.with_(n_series=args.cells, cutoff_v=3.0 * args.cells))


def cmd_tasks(args):
    model, p = build_model(args.model, args.drone)
    if model.kind == "limit":
        raise InputError(f"model {args.model!r} has no power curve; energy tasks needs one (e.g. baek)")
    tasks = read_tasks_csv(args.tasks)
    for t in tasks:
        if t.payload_kg > p.drone.max_payload_kg:
            raise SpecError("payload_g", f"{args.tasks}: task {t.name}: {t.payload_kg * 1000:g} g exceeds the "
                            f"capacity of {p.name} ({p.drone.max_payload_kg * 1000:g} g)")
    battery = _battery(args, p.battery)
    rule = args.speed_rule or ("energy" if args.battery == "ideal" else "battery")
    planner = TaskPlanner(model, battery, tasks, speeds_m_s=_speeds(args), speed_rule=rule,
                          initial_soc=args.initial_soc)
    if args.order == "given":
        order = None
    elif args.order in ("best", "worst"):
        order = planner.best_order(worst=args.order == "worst")
    else:
        order = [name.strip() for name in args.order.split(",") if name.strip()]
    result = planner.fly(order)
    doc = {"drone": p.name, "model": model.name, "battery": args.battery, "speed_rule": rule,
           "order_rule": args.order if args.order in ("given", "best", "worst") else "explicit",
           **result.to_dict()}
    lines = [f"{'task':<8} {'speed m/s':>9} {'energy Wh':>9} {'SoC before':>10} {'SoC after':>9}"]
    for r in result.runs:
        lines.append(f"{r.task:<8} {r.speed_m_s:>9.2f} {r.energy_wh:>9.3f} {r.soc_before:>10.4f} {r.soc_after:>9.4f}")
    status = f"exhausted during {result.exhausted_during}" if result.exhausted else "all tasks completed"
    lines.append(f"order {'-'.join(result.order)}: final SoC {result.final_soc:.4f}, {status}")
    doc["_text"] = "\n".join(lines)
    return doc
